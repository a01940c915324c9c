// rk4_step<double> and NewtonEuler<double>::derivative against the hand-written baseline
// (../baseline.hpp), built against the installed package with this project's Release flags.
// Each figure is a dependent chain of 1000 evaluations (each output the next input), timed by
// steady_clock; the two codes alternate and each keeps its best of ROUNDS x REPEATS chains (other
// processes only add time). Prints ns per evaluation and the ratios; exits 1 if the two codes'
// trajectories differ (they must agree bit for bit on x86-64 without FMA contraction).
//   rk4_consumer [rounds]        (default 30)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <quadcopter/quadcopter.hpp>

#include "baseline.hpp"

namespace {

using State = quadcopter::StateVector<double>;
using Input = quadcopter::RotorSpeeds<double>;
using Model = quadcopter::NewtonEuler<double>;

constexpr int kChain = 1000;   // evaluations per chain
constexpr int kRepeats = 10;   // chains per round and code
constexpr double kH = 1e-3;    // step [s]
constexpr double kEps = 1e-3;  // derivative chains: x <- x0 + eps f(x, u) [s]

// Out of line, so that each chain is compiled once, as a user's own loop would be.
__attribute__((noinline)) State rk4_chain(const Model& m, const State& x0, const Input& u) {
  State x = x0;
  for (int n = 0; n < kChain; ++n) x = quadcopter::rk4_step(m, x, u, kH);
  return x;
}
__attribute__((noinline)) State rk4_chain_baseline(const State& x0, const Input& u) {
  State x = x0;
  for (int n = 0; n < kChain; ++n) quadcopter_baseline::baseline_rk4_step(x.data(), u.data(), kH, x.data());
  return x;
}
__attribute__((noinline)) State derivative_chain(const Model& m, const State& x0, const Input& u) {
  State x = x0;
  for (int n = 0; n < kChain; ++n) x = x0 + kEps * m.derivative(x, u);
  return x;
}
__attribute__((noinline)) State derivative_chain_baseline(const State& x0, const Input& u) {
  State x = x0, xd;
  for (int n = 0; n < kChain; ++n) {
    quadcopter_baseline::baseline_derivative(x.data(), u.data(), xd.data());
    x = x0 + kEps * xd;
  }
  return x;
}

template <class F>
double best_ns(const F& chain, double best) {
  for (int r = 0; r < kRepeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const State x = chain();
    const auto t1 = std::chrono::steady_clock::now();
    if (!x.allFinite()) std::abort();
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() / kChain);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 30;
  const Model model;  // Luukkonen (2011) Table 1, the baseline's constants
  State x0;
  x0 << 0.3, -0.2, 1.5, 0.4, -0.7, 0.2, 0.15, -0.25, 0.6, 0.8, -0.5, 1.2;  // generic, far from theta = 90 deg
  const double wh = quadcopter::hover_speed(model.params());
  const Input u(wh * 1.002, wh * 0.999, wh * 1.001, wh * 0.997);

  if (rk4_chain(model, x0, u) != rk4_chain_baseline(x0, u) ||
      derivative_chain(model, x0, u) != derivative_chain_baseline(x0, u)) {
    std::fprintf(stderr, "rk4_consumer: the templated and hand-written codes differ\n");
    return 1;
  }
  double rk4 = 1e300, rk4_base = 1e300, der = 1e300, der_base = 1e300;
  for (int r = 0; r < rounds; ++r) {
    rk4 = best_ns([&] { return rk4_chain(model, x0, u); }, rk4);
    rk4_base = best_ns([&] { return rk4_chain_baseline(x0, u); }, rk4_base);
    der = best_ns([&] { return derivative_chain(model, x0, u); }, der);
    der_base = best_ns([&] { return derivative_chain_baseline(x0, u); }, der_base);
  }
  std::printf("rk4_step<double>            %7.1f ns   hand-written %7.1f ns   ratio %.3f\n", rk4, rk4_base,
              rk4 / rk4_base);
  std::printf("NewtonEuler<double>::derivative %5.1f ns   hand-written %7.1f ns   ratio %.3f\n", der, der_base,
              der / der_base);
  return 0;
}
