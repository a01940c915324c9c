#include "compiled_once.hpp"  // lqr() and the scenarios' simulations compiled once; before the registry
#include <quadcopter/sim/scenarios.hpp>
#include "test_support.hpp"

using namespace qct;
namespace idx = quadcopter::idx;  // not using-declarations: a unity group would see them in its later sources

TEST_CASE("Luukkonen section 3: the open-loop manoeuvre reproduces the reported outcomes", "[scenarios]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  quadcopter::SimulateOptions opt;
  opt.t_final = 2.0;
  opt.dt = 1e-4;  // the paper's step
  const auto tr = quadcopter::simulate(model, State::Zero().eval(), quadcopter::luukkonen_open_loop_schedule(p), opt);
  REQUIRE(tr.ok());
  REQUIRE(tr.t.size() == 20001);
  auto at = [&](double t) { return State(tr.x.row(static_cast<Eigen::Index>(std::lround(t / opt.dt))).transpose()); };
  const double deg = 180.0 / M_PI;
  // "the quadcopter ascended 0.1 meters in the first 0.5 seconds"
  CHECK(at(0.5)[idx::z] == Approx(0.10).margin(0.005));
  // "after 0.5 seconds in roll motion the roll angle phi had increased approx. 25 degrees"
  CHECK((at(1.0)[idx::phi] - at(0.5)[idx::phi]) * deg == Approx(25.0).margin(1.0));
  // "... the quadcopter accelerated in the direction of the negative y-axis"
  CHECK(at(1.0)[quadcopter::idx::vy] < -0.1);
  // "the pitch angle theta had increased approximately 22 degrees" and x accelerates positively
  CHECK((at(1.5)[idx::theta] - at(1.0)[idx::theta]) * deg == Approx(22.0).margin(1.0));
  CHECK(at(1.5)[quadcopter::idx::vx] > 0.1);
  // "the yaw angle psi increases approximately 10 degrees"
  CHECK((at(2.0)[idx::psi] - at(1.5)[idx::psi]) * deg == Approx(10.0).margin(1.0));
  // "the deviations of the roll and pitch angles ... the quadcopter ... is descending"
  CHECK(at(2.0)[quadcopter::idx::vz] < 0.0);
  // The input recorded at every sample is the one the schedule commands then: the zero-order hold
  // switches on the 0.25 s breakpoints, not a step late (the step 1e-4 lands on them), and all eight
  // phases are flown. The last sample, at t_final, keeps the input of the last step (the schedule's
  // hover row starts only there). (This replaces a bound that was the schedule's own climb step.)
  const auto sched = quadcopter::luukkonen_open_loop_schedule(p);
  const Eigen::Index last = tr.t.size() - 1;
  int mismatches = 0, switches = 0;
  for (Eigen::Index k = 0; k < last; ++k) {
    mismatches += (tr.u.row(k).transpose() - sched(tr.t[k])).norm() != 0.0;
    switches += k > 0 && (tr.u.row(k) - tr.u.row(k - 1)).norm() != 0.0;
  }
  CHECK(mismatches == 0);
  CHECK(switches == 7);
  CHECK(tr.u.row(last) == tr.u.row(last - 1));
}

namespace {
// Integrates a jounce profile f four times (trapezoid on a fine grid) and returns the final
// (jerk, acceleration, velocity) after the accelerating part [0, 4b].
template <class F>
Eigen::Vector3d integrate_jounce(F f, double b) {
  const int n = 400000;
  const double h = 4 * b / n;
  double jerk = 0, acc = 0, vel = 0, f_prev = f(0.0);
  for (int i = 1; i <= n; ++i) {
    const double fi = f(i * h);
    const double jerk_new = jerk + 0.5 * h * (f_prev + fi);
    const double acc_new = acc + 0.5 * h * (jerk + jerk_new);
    vel += 0.5 * h * (acc + acc_new);
    jerk = jerk_new;
    acc = acc_new;
    f_prev = fi;
  }
  return {jerk, acc, vel};
}
}  // namespace

TEST_CASE("The jounce of eq. (28) as printed does not end at constant velocity (erratum E9)", "[errata]") {
  const double a = 1.0, b = 0.5;  // section 5.1's example
  auto printed = [&](double t) {
    if (t <= b) return a * std::sin(M_PI * t / b);
    if (t <= 3 * b) return -a * std::sin(M_PI * t / b - M_PI);
    return a * std::sin(M_PI * t / b - 3 * M_PI);
  };
  // Middle piece as a half sine of width 2b: -a sin(pi t / (2b) - pi/2).
  auto fixed = [&](double t) {
    if (t <= b) return a * std::sin(M_PI * t / b);
    if (t <= 3 * b) return -a * std::sin(M_PI * t / (2 * b) - M_PI / 2);
    return a * std::sin(M_PI * t / b - 3 * M_PI);
  };
  const Eigen::Vector3d p = integrate_jounce(printed, b), q = integrate_jounce(fixed, b);
  // Fixed: jerk and acceleration back to zero, a constant velocity reached (4 a b^3 / pi * ... > 0).
  CHECK(std::abs(q[0]) < 1e-9);
  CHECK(std::abs(q[1]) < 1e-9);
  CHECK(q[2] > 0.01);
  // Printed: the jerk is left at 4 a b / pi, so the acceleration keeps growing.
  CHECK(p[0] == Approx(4 * a * b / M_PI).epsilon(1e-6));
  CHECK(std::abs(p[1]) > 0.1);
}

namespace {
using QState = Eigen::Matrix<double, quadcopter::kQuaternionStateSize, 1>;
QState row(const quadcopter::QuaternionTrajectory& tr, Eigen::Index i) { return tr.x.row(i).transpose(); }
}  // namespace

TEST_CASE("se3-flip: a full 360 deg roll on the quaternion model, hover to hover", "[scenarios][se3][quaternion]") {
  const auto any = quadcopter::run_scenario_any("se3-flip");
  REQUIRE(std::holds_alternative<quadcopter::QuaternionTrajectory>(any));
  const auto& tr = std::get<quadcopter::QuaternionTrajectory>(any);
  REQUIRE(tr.status == quadcopter::Status::success);
  REQUIRE(tr.x.rows() == 5001);
  CHECK(tr.x.allFinite());
  // The roll turned: the unwrapped angle of y_B in the world y-z plane (0 level, 2 pi after one turn).
  double turned = 0.0, lowest_z_up = 1.0, worst_norm = 0.0, lowest_z = 2.0;
  double prev = 0.0;
  for (Eigen::Index i = 0; i < tr.x.rows(); ++i) {
    const QState x = row(tr, i);
    const quadcopter::Matrix3<double> R = quadcopter::attitude_of(x);
    const double a = std::atan2(R(2, 1), R(1, 1));
    double d = a - prev;
    d -= 2 * M_PI * std::round(d / (2 * M_PI));  // samples are 1 ms apart: steps well below pi
    turned += i > 0 ? d : 0.0;
    prev = a;
    lowest_z_up = std::min(lowest_z_up, R(2, 2));
    worst_norm = std::max(worst_norm, std::abs(x.segment<4>(6).norm() - 1.0));
    lowest_z = std::min(lowest_z, x[2]);
  }
  CHECK(turned == Approx(2 * M_PI).margin(1e-3));  // one full turn, forwards
  CHECK(lowest_z_up < -0.999);                      // upside down half way
  CHECK(worst_norm < 1e-12);                        // |q| = 1 kept
  CHECK(2.0 - lowest_z < 0.5);                      // altitude lost (measured 0.27 m)
  const QState xf = row(tr, tr.x.rows() - 1);
  CHECK((xf.head<3>() - Eigen::Vector3d(0, 0, 2)).norm() < 5e-4);  // back at the set point (measured 0.24 mm)
  CHECK(std::abs(std::abs(xf[6]) - 1.0) < 1e-6);                   // and level
  // Attitude mode tracks R_c(t) during the flip (measured 0.8 deg at most).
  const auto flip = quadcopter::se3_flip_reference(Params<double>{});
  double worst_att = 0.0;
  for (Eigen::Index i = 0; i < tr.x.rows(); ++i) {
    quadcopter::AttitudeCommand<double> cmd;
    if (!flip->attitude(tr.t[i], cmd)) continue;
    const double c = ((cmd.R_c.transpose() * quadcopter::attitude_of(row(tr, i))).trace() - 1.0) / 2.0;
    worst_att = std::max(worst_att, std::acos(std::min(1.0, std::max(-1.0, c))));
  }
  CHECK(worst_att * 180.0 / M_PI < 2.0);
}

TEST_CASE("se3-figure-eight: the lemniscate is tracked to a millimetre after one period", "[scenarios][se3][quaternion]") {
  const auto tr = std::get<quadcopter::QuaternionTrajectory>(quadcopter::run_scenario_any("se3-figure-eight"));
  REQUIRE(tr.status == quadcopter::Status::success);
  CHECK(tr.x.allFinite());
  const auto ref = quadcopter::se3_figure_eight_reference();
  double worst = 0.0, sum2 = 0.0, worst_norm = 0.0;
  int n = 0;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = -lo;
  for (Eigen::Index i = 0; i < tr.x.rows(); ++i) {
    if (tr.t[i] < 4.0) continue;
    const QState x = row(tr, i);
    const double e = (x.head<3>() - ref->at(tr.t[i]).pos).norm();
    worst = std::max(worst, e), sum2 += e * e, ++n;
    lo = lo.cwiseMin(x.head<2>()), hi = hi.cwiseMax(x.head<2>());
    worst_norm = std::max(worst_norm, std::abs(x.segment<4>(6).norm() - 1.0));
  }
  CHECK(worst_norm < 1e-12);
  CHECK(worst < 2e-3);                    // measured 0.92 mm
  CHECK(std::sqrt(sum2 / n) < 1.2e-3);    // measured 0.57 mm
  CHECK((hi - lo)[0] == Approx(3.0).epsilon(0.02));  // x = 1.5 sin(w t)
  CHECK((hi - lo)[1] == Approx(1.0).epsilon(0.02));  // y = 0.5 sin(2 w t)
  // The Python setup is the same flight: the registry's objects.
  const quadcopter::ScenarioSetup s = quadcopter::scenario_setup("se3-figure-eight");
  CHECK(s.x0.size() == 13);
  CHECK(std::holds_alternative<quadcopter::NewtonEulerQuaternion<double>>(s.model));
  CHECK(std::holds_alternative<quadcopter::Se3Controller>(s.input));
}
