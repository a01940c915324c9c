#include "compiled_once.hpp"  // lqr() and the scenarios' simulations compiled once; before the registry
#include <quadcopter/sim/scenarios.hpp>
#include "test_support.hpp"

using namespace qct;
using quadcopter::idx::phi;
using quadcopter::idx::psi;
using quadcopter::idx::theta;
using quadcopter::idx::z;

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
  CHECK(at(0.5)[z] == Approx(0.10).margin(0.005));
  // "after 0.5 seconds in roll motion the roll angle phi had increased approx. 25 degrees"
  CHECK((at(1.0)[phi] - at(0.5)[phi]) * deg == Approx(25.0).margin(1.0));
  // "... the quadcopter accelerated in the direction of the negative y-axis"
  CHECK(at(1.0)[quadcopter::idx::vy] < -0.1);
  // "the pitch angle theta had increased approximately 22 degrees" and x accelerates positively
  CHECK((at(1.5)[theta] - at(1.0)[theta]) * deg == Approx(22.0).margin(1.0));
  CHECK(at(1.5)[quadcopter::idx::vx] > 0.1);
  // "the yaw angle psi increases approximately 10 degrees"
  CHECK((at(2.0)[psi] - at(1.5)[psi]) * deg == Approx(10.0).margin(1.0));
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
