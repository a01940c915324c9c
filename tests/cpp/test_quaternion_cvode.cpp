// NewtonEulerQuaternion with the CVODE methods: the normalisation policy where the solver owns its
// state (the stabilising term k_n (1 - |q|^2) q keeps |q| near 1 between restarts; simulate projects
// what it records and what it restarts from), events, and agreement with NewtonEuler.
// docs/quaternion.md.
#include <algorithm>
#include <cmath>
#include <limits>

#include <quadcopter/cvode.hpp>

#include "quaternion_support.hpp"

using namespace qct;
using quadcopter::Method;
using quadcopter::SimulateOptions;
using quadcopter::Status;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

SimulateOptions cvode_options(Method m, double t_final, double dt) {
  SimulateOptions o;
  o.method = m;
  o.t_final = t_final;
  o.dt = dt;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  return o;
}

}  // namespace

TEST_CASE("quaternion CVODE: a flip with an event on qw, samples on the unit sphere", "[quaternion][cvode]") {
  // Pitch rate 2 pi rad/s from hover: q = (cos(pi t), 0, sin(pi t), 0); qw falls through 0 at
  // t = 0.5 s (theta = 90 deg, where NewtonEuler is singular), and the flip ends level at t = 1 s.
  const NewtonEulerQuaternion<double> nq;
  QState x0 = nq.hover_state();
  x0[qidx::q] = 2 * M_PI;
  const auto hover = quadcopter::constant_input(nq.hover_input());
  for (const Method m : {Method::cvode_bdf, Method::cvode_adams}) {
    SimulateOptions o = cvode_options(m, 1.0, 0.01);
    o.events.push_back(quadcopter::Event::crossing("qw = 0", qidx::qw, 0.0, -1, false, quadcopter::kQuaternionStateSize));
    const auto tr = quadcopter::simulate(nq, x0, hover, o);
    REQUIRE(tr.status == Status::success);
    REQUIRE(tr.events.size() == 1);
    CHECK(tr.events[0].t == Approx(0.5).margin(1e-7));
    CHECK(std::abs(tr.events[0].x[qidx::qy] - 1.0) < 1e-7);
    double worst = 0.0;
    for (Eigen::Index i = 0; i < tr.x.rows(); ++i) worst = std::max(worst, norm_error(QState(tr.x.row(i).transpose())));
    CHECK(worst <= 4 * kEps);  // every recorded sample is projected
    const QState last = tr.x.bottomRows(1).transpose();
    CHECK(std::abs(std::abs(last[qidx::qw]) - 1.0) < 1e-7);
    CHECK(std::abs(last[qidx::qy]) < 1e-7);
  }
}

TEST_CASE("quaternion CVODE: the solver's own |q| stays within 100 rtol of 1 over a 100 s tumble",
          "[quaternion][cvode][normalisation]") {
  // CVODE owns its state between restarts, so only the model's stabilising term acts on it:
  // d/dt (1 - |q|^2) = -2 k_n |q|^2 (1 - |q|^2) + (the integration error). Measured on the
  // integrator's state itself after every step of a torque-free tumble (no restarts): BDF and
  // Adams at rtol 1e-6 (the default) and 1e-9.
  const Params<double> p = tumble_params();
  const NewtonEulerQuaternion<double> model(p);
  const QState x0 = tumble_state();
  for (const auto method : {quadcopter::CvodeMethod::bdf, quadcopter::CvodeMethod::adams})
    for (const double rtol : {1e-6, 1e-9}) {
      quadcopter::CvodeSettings s;
      s.method = method;
      s.rtol = rtol;
      quadcopter::CvodeIntegrator<NewtonEulerQuaternion<double>> cv(
          model, s, Eigen::Matrix<double, 13, 1>::Constant(rtol * 1e-3), 0.0, x0, Input::Zero());
      cv.set_stop_time(100.0);
      cv.set_max_steps(1000000);
      double worst = 0.0;
      while (cv.t() < 100.0) {
        const int flag = cv.advance(100.0, true);
        REQUIRE((flag == CV_SUCCESS || flag == CV_TSTOP_RETURN));
        worst = std::max(worst, norm_error(cv.x()));
      }
      INFO("rtol " << rtol << ", worst | |q| - 1 | " << worst);
      CHECK(worst < 100 * rtol);  // measured (docs/quaternion.md): BDF 8.2 and 45 rtol, Adams 5.6 and 11 rtol
      const QState last = cv.x();
      CHECK(std::abs(rotational_energy(p, last) - rotational_energy(p, x0)) / rotational_energy(p, x0) < 1e3 * rtol);
    }
}

TEST_CASE("quaternion CVODE: the same motion as NewtonEuler away from the singularity", "[quaternion][cvode]") {
  const NewtonEuler<double> ne;
  const NewtonEulerQuaternion<double> nq;
  const State x0 = generic_state();
  const auto input = quadcopter::constant_input(Input(630, 605, 612, 640));
  for (const Method m : {Method::cvode_bdf, Method::cvode_adams}) {
    const SimulateOptions o = cvode_options(m, 1.5, 0.05);
    const auto te = quadcopter::simulate(ne, x0, input, o);
    const auto tq = quadcopter::simulate(nq, quadcopter::euler_to_quaternion_state(x0), input, o);
    REQUIRE(te.ok());
    REQUIRE(tq.ok());
    REQUIRE(te.x.rows() == tq.x.rows());
    const double worst = max_difference(te, tq);
    CHECK(worst < 1e-6);
  }
}
