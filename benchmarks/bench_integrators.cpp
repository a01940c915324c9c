// Variable-step integrators on Luukkonen's section-3 scenario (2 s, eight 0.25 s phases, 201
// samples on a 0.01 s output grid), at rtol 1e-6 and 1e-10 (atol = 1e-3 rtol): one whole
// quadcopter::simulate() run per benchmark sample, set-up (and, for CVODE, the SUNDIALS objects)
// included. RK4 with a fixed step of the same accuracy class is the baseline.
//
// The TEST_CASE "accuracy and work" prints, per configuration, the max-norm error against a
// reference (RK4 in long double at 1e-4 s, an exact zero-order hold of the schedule), the error
// relative to rtol, and the solver counters; benchmarks/run.sh turns the BENCHMARK timings into a
// table with ratios.
#define CATCH_CONFIG_ENABLE_BENCHMARKING
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include <quadcopter/quadcopter.hpp>

namespace {

using quadcopter::Method;
using quadcopter::SimulateOptions;
using Model = quadcopter::NewtonEuler<double>;
using State = quadcopter::StateVector<double>;

struct Config {
  const char* label;
  Method method;
  double rtol;  // variable-step methods; fixed-step: dt below
  quadcopter::Jacobian jacobian = quadcopter::Jacobian::exact;
  double dt = 0.01;  // output interval (variable step) or the step (rk4)
};

std::vector<Config> configs() {
  std::vector<Config> c;
  for (double rtol : {1e-6, 1e-10}) {
    c.push_back({"rk45", Method::rk45, rtol});
    if (quadcopter::kHasCvode) {
      c.push_back({"cvode-bdf", Method::cvode_bdf, rtol});
      c.push_back({"cvode-bdf-fd", Method::cvode_bdf, rtol, quadcopter::Jacobian::finite_difference});
      c.push_back({"cvode-adams", Method::cvode_adams, rtol});
    }
  }
  // RK4 baselines: 1e-3 s reaches ~1e-6 on this scenario, 1e-4 s ~1e-10.
  c.push_back({"rk4", Method::rk4, 1e-6, quadcopter::Jacobian::exact, 1e-3});
  c.push_back({"rk4", Method::rk4, 1e-10, quadcopter::Jacobian::exact, 1e-4});
  return c;
}

SimulateOptions options(const Config& c) {
  SimulateOptions o;
  o.method = c.method;
  o.t_final = 2.0;
  o.dt = c.dt;
  o.record_every = c.method == Method::rk4 ? static_cast<int>(std::lround(0.01 / c.dt)) : 1;
  o.rtol = c.rtol;
  o.atol = 1e-3 * c.rtol;
  o.jacobian = c.jacobian;
  return o;
}

std::string name(const Config& c) {
  char buf[96];
  if (c.method == Method::rk4)
    std::snprintf(buf, sizeof buf, "section3 %s dt=%g", c.label, c.dt);
  else
    std::snprintf(buf, sizeof buf, "section3 %s rtol=%g", c.label, c.rtol);
  return buf;
}

const quadcopter::Trajectory<long double>& reference() {
  static const quadcopter::Trajectory<long double> ref = [] {
    const quadcopter::Params<double> p;
    const auto sched = quadcopter::luukkonen_open_loop_schedule(p);
    const quadcopter::NewtonEuler<long double> model(p.cast<long double>());
    SimulateOptions o;
    o.method = Method::rk4;
    o.t_final = 2.0;
    o.dt = 1e-4;
    o.record_every = 100;
    return quadcopter::simulate(model, quadcopter::StateVector<long double>::Zero().eval(),
                                [&](long double t, const auto&) {
                                  return quadcopter::RotorSpeeds<long double>(sched(double(t)).cast<long double>());
                                }, o);
  }();
  return ref;
}

}  // namespace

TEST_CASE("accuracy and work of the integrators on section 3", "[integrators]") {
  const quadcopter::Params<double> p;
  const Model model(p);
  const auto sched = quadcopter::luukkonen_open_loop_schedule(p);
  const auto& ref = reference();
  std::printf("\n%-34s %10s %8s %7s %7s %6s %6s %6s %7s\n", "configuration", "max error", "err/rtol", "steps",
              "rhs", "jac", "rej", "ncf", "reinit");
  for (const Config& c : configs()) {
    const auto tr = quadcopter::simulate(model, State::Zero().eval(), sched, options(c));
    REQUIRE(tr.ok());
    REQUIRE(tr.t.size() == ref.t.size());
    const double err = static_cast<double>((tr.x.cast<long double>() - ref.x).cwiseAbs().maxCoeff());
    const auto& s = tr.stats;
    std::printf("%-34s %10.3e %8.2f %7ld %7ld %6ld %6ld %6ld %7ld\n", name(c).c_str(), err, err / c.rtol, s.steps,
                s.rhs_evals, s.jac_evals, s.err_test_fails, s.nonlin_conv_fails, s.reinits);
    CHECK(err < 100 * c.rtol);
  }
}

TEST_CASE("time per section-3 run", "[integrators][bench]") {
  const quadcopter::Params<double> p;
  const Model model(p);
  const auto sched = quadcopter::luukkonen_open_loop_schedule(p);
  for (const Config& c : configs()) {
    const SimulateOptions o = options(c);
    BENCHMARK(name(c)) {
      const auto tr = quadcopter::simulate(model, State::Zero().eval(), sched, o);
      return tr.x(tr.x.rows() - 1, 2);
    };
  }
}
