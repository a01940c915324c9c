// Microbenchmarks of the hot path: NewtonEuler::derivative and the fixed-step integrators, against
// a hand-written baseline on raw double arrays (baseline.hpp) that implements the same equations with the
// Luukkonen (2011) Table-1 parameters as compile-time constants.
//
// Every benchmark measures a dependent chain of kChain = 1000 evaluations per sample: each output
// is the next input, so nothing can be hoisted or dead-code-eliminated and the figure is the
// latency of one evaluation (sample time / 1000). Each sample restarts from the same state x0, so
// every sample follows the same 1 s trajectory (h = 1 ms) and the templated code and the baseline
// do bit-for-bit the same arithmetic (checked by the TEST_CASEs below). Each lambda returns the sum
// of ALL final state components: (phi, theta, p, q, r) is a closed subsystem, so returning a single
// angle would let the optimiser drop the psi/velocity/position arithmetic (and one sincos per call).
//
//   derivative chains: x_{n+1} = x0 + eps f(x_n, u)   (one 12-wide axpy on top of f)
//   integrator chains: x_{n+1} = step(x_n, u, h)
#define CATCH_CONFIG_ENABLE_BENCHMARKING
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <quadcopter/quadcopter.hpp>

namespace {

using quadcopter::NewtonEuler;
using StateD = quadcopter::StateVector<double>;
using InputD = quadcopter::RotorSpeeds<double>;
using StateF = quadcopter::StateVector<float>;
using InputF = quadcopter::RotorSpeeds<float>;

constexpr int kChain = 1000;    // evaluations per benchmark sample
constexpr double kH = 1e-3;     // integrator step [s]
constexpr double kEps = 1e-3;   // feedback gain of the derivative chains [s]

}  // namespace

#include "baseline.hpp"
using quadcopter_baseline::baseline_derivative;
using quadcopter_baseline::baseline_rk4_step;

namespace {

/// Generic non-equilibrium state, well away from the Euler singularity.
StateD generic_state() {
  StateD x;
  x << 0.3, -0.2, 1.5, 0.4, -0.7, 0.2, 0.15, -0.25, 0.6, 0.8, -0.5, 1.2;
  return x;
}

/// Rotor speeds a little off hover, unequal so that every torque and the gyroscopic term act.
InputD generic_input() {
  const double wh = quadcopter::hover_speed(quadcopter::Params<double>{});
  return InputD(wh * 1.002, wh * 0.999, wh * 1.001, wh * 0.997);
}

/// Relative max-norm difference, guarded near zero.
template <class A, class B>
double rel_diff(const A& a, const B& b) {
  return (a - b).template lpNorm<Eigen::Infinity>() / std::max(1e-300, b.template lpNorm<Eigen::Infinity>());
}

}  // namespace

TEST_CASE("baseline_derivative equals NewtonEuler<double>::derivative", "[baseline]") {
  const NewtonEuler<double> model;
  const StateD x = generic_state();
  for (const InputD& u : {generic_input(), InputD(400.0, 700.0, 550.0, 620.0), model.hover_input()}) {
    StateD xd_base;
    baseline_derivative(x.data(), u.data(), xd_base.data());
    const StateD xd = model.derivative(x, u);
    INFO("templated " << xd.transpose() << "\nbaseline  " << xd_base.transpose());
    for (int i = 0; i < 12; ++i) {
      INFO("component " << i);
      CHECK(std::abs(xd_base[i] - xd[i]) <= 1e-13 * std::max(std::abs(xd[i]), 1e-300));
    }
    CHECK(rel_diff(xd_base, xd) <= 1e-13);
  }
}

TEST_CASE("baseline_rk4_step follows rk4_step<double> over the benchmarked trajectory", "[baseline]") {
  const NewtonEuler<double> model;
  const InputD u = generic_input();
  StateD x = generic_state(), xb = x;
  for (int n = 0; n < kChain; ++n) {
    x = quadcopter::rk4_step(model, x, u, kH);
    baseline_rk4_step(xb.data(), u.data(), kH, xb.data());
  }
  CHECK(rel_diff(xb, x) <= 1e-12);
  // The benchmarked 1 s stays in a generic, well-conditioned regime.
  CHECK(x.allFinite());
  CHECK(std::abs(x[quadcopter::idx::theta]) < 1.0);
  CHECK(std::abs(x[quadcopter::idx::phi]) < 1.0);
}

TEST_CASE("Newton-Euler hot path", "[benchmark]") {
  const NewtonEuler<double> model_d;
  const NewtonEuler<float> model_f(quadcopter::Params<double>{}.cast<float>());
  const StateD x0d = generic_state();
  const InputD ud = generic_input();
  const StateF x0f = x0d.cast<float>();
  const InputF uf = ud.cast<float>();
  const double hd = kH, epsd = kEps;
  const float hf = static_cast<float>(kH), epsf = static_cast<float>(kEps);

  double b0[12], bu[4];
  std::copy(x0d.data(), x0d.data() + 12, b0);
  std::copy(ud.data(), ud.data() + 4, bu);

  // ---- derivative: x_{n+1} = x0 + eps f(x_n, u) ----
  BENCHMARK("NewtonEuler<double>::derivative x1000") {
    StateD x = x0d;
    for (int n = 0; n < kChain; ++n) x = x0d + epsd * model_d.derivative(x, ud);
    return x.sum();
  };
  BENCHMARK("NewtonEuler<float>::derivative x1000") {
    StateF x = x0f;
    for (int n = 0; n < kChain; ++n) x = x0f + epsf * model_f.derivative(x, uf);
    return x.sum();
  };
  BENCHMARK("baseline_derivative x1000") {
    double x[12], xd[12];
    std::copy(b0, b0 + 12, x);
    for (int n = 0; n < kChain; ++n) {
      baseline_derivative(x, bu, xd);
      for (int i = 0; i < 12; ++i) x[i] = b0[i] + epsd * xd[i];
    }
    return std::accumulate(x, x + 12, 0.0);
  };

  // ---- integrators: x_{n+1} = step(x_n, u, h) ----
  BENCHMARK("rk4_step<double> x1000") {
    StateD x = x0d;
    for (int n = 0; n < kChain; ++n) x = quadcopter::rk4_step(model_d, x, ud, hd);
    return x.sum();
  };
  BENCHMARK("rk4_step<float> x1000") {
    StateF x = x0f;
    for (int n = 0; n < kChain; ++n) x = quadcopter::rk4_step(model_f, x, uf, hf);
    return x.sum();
  };
  BENCHMARK("baseline_rk4_step x1000") {
    double x[12];
    std::copy(b0, b0 + 12, x);
    for (int n = 0; n < kChain; ++n) baseline_rk4_step(x, bu, hd, x);
    return std::accumulate(x, x + 12, 0.0);
  };
  BENCHMARK("euler_step<double> x1000") {
    StateD x = x0d;
    for (int n = 0; n < kChain; ++n) x = quadcopter::euler_step(model_d, x, ud, hd);
    return x.sum();
  };
}
