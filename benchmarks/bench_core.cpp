// Microbenchmarks of the hot path: NewtonEuler::derivative and the fixed-step integrators, against
// a hand-written baseline on raw double arrays that implements the same equations with the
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

// ---------------------------------------------------------------------------------------------
// Hand-written baseline: the equations of NewtonEuler<double>::derivative (models/newton_euler.hpp,
// rotors.hpp, rotation.hpp) on raw doubles, with the default Params (Luukkonen 2011, Table 1) as
// constexpr. Operation order follows the header so that the results agree to rounding (in fact
// bit for bit on x86-64 without FMA contraction).
namespace lk {
constexpr double m = 0.468;       // [kg]
constexpr double g = 9.81;        // [m/s^2]
constexpr double l = 0.225;       // [m]
constexpr double k = 2.980e-6;    // [N s^2/rad^2]
constexpr double b = 1.140e-7;    // [N m s^2/rad^2]
constexpr double I_M = 3.357e-5;  // [kg m^2]
constexpr double Ixx = 4.856e-3;  // [kg m^2]
constexpr double Iyy = 4.856e-3;  // [kg m^2]
constexpr double Izz = 8.801e-3;  // [kg m^2]
constexpr double Ax = 0.25;       // [kg/s]
constexpr double Ay = 0.25;       // [kg/s]
constexpr double Az = 0.25;       // [kg/s]
}  // namespace lk

}  // namespace

// The templated model is inlined into rk4_step and into the benchmark loops by the compiler, so the
// baseline is forced inline too: the comparison is of the arithmetic, not of the call ABI. (Left
// out of line, GCC 12 does not inline it and the call -- arguments and k-stages through memory,
// every xmm register spilled around it -- costs ~10 ns per derivative, ~40 ns per RK4 step.)
#if defined(__GNUC__)
#define BASELINE_INLINE inline __attribute__((always_inline))
#else
#define BASELINE_INLINE inline
#endif

/// x_dot = f(x, w) for x = [x y z | vx vy vz | phi theta psi | p q r], w = rotor speeds [rad/s].
/// All inputs are read into locals before the first store, so xd may alias x.
BASELINE_INLINE void baseline_derivative(const double* x, const double* w, double* xd) {
  // Rotor map, eq. (6)-(8) with the corrected yaw sign (rotors.hpp).
  const double w1 = w[0] * w[0], w2 = w[1] * w[1], w3 = w[2] * w[2], w4 = w[3] * w[3];
  const double thrust = lk::k * (w1 + w2 + w3 + w4);
  constexpr double lk_ = lk::l * lk::k;
  const double tau_phi = lk_ * (w4 - w2);
  const double tau_theta = lk_ * (w3 - w1);
  const double tau_psi = lk::b * (w1 - w2 + w3 - w4);
  // sum_i s_i w_i with spins (-1, +1, -1, +1): rotors 1, 3 clockwise seen from above.
  const double spin_sum = -w[0] + w[1] - w[2] + w[3];

  const double vx = x[3], vy = x[4], vz = x[5];
  const double sphi = std::sin(x[6]), cphi = std::cos(x[6]);
  const double sth = std::sin(x[7]), cth = std::cos(x[7]);
  const double spsi = std::sin(x[8]), cpsi = std::cos(x[8]);
  const double p = x[9], q = x[10], r = x[11];

  xd[0] = vx;
  xd[1] = vy;
  xd[2] = vz;

  // eq. (10) + (21): third column of R_WB = Rz(psi) Ry(theta) Rx(phi), linear drag.
  const double Tm = thrust / lk::m;
  xd[3] = Tm * (cpsi * sth * cphi + spsi * sphi) - lk::Ax * vx / lk::m;
  xd[4] = Tm * (spsi * sth * cphi - cpsi * sphi) - lk::Ay * vy / lk::m;
  xd[5] = Tm * (cth * cphi) - lk::g - lk::Az * vz / lk::m;

  // eq. (4): eta_dot = W_eta^{-1} w_B.
  const double s = sphi * q + cphi * r;
  xd[6] = p + s * sth / cth;
  xd[7] = cphi * q - sphi * r;
  xd[8] = s / cth;

  // eq. (11) with h_B = I_M spin_sum e3: w_B x h_B = h (q, -p, 0).
  const double h = lk::I_M * spin_sum;
  xd[9] = ((lk::Iyy - lk::Izz) * q * r - h * q + tau_phi) / lk::Ixx;
  xd[10] = ((lk::Izz - lk::Ixx) * p * r + h * p + tau_theta) / lk::Iyy;
  xd[11] = ((lk::Ixx - lk::Iyy) * p * q + tau_psi) / lk::Izz;
}

/// Classical RK4 on double arrays with baseline_derivative, in the order of rk4_step
/// (integrate/fixed_step.hpp). `out` may alias `x`.
BASELINE_INLINE void baseline_rk4_step(const double* x, const double* w, double h, double* out) {
  double k1[12], k2[12], k3[12], k4[12], t[12];
  const double half = h / 2.0;
  baseline_derivative(x, w, k1);
  for (int i = 0; i < 12; ++i) t[i] = x[i] + half * k1[i];
  baseline_derivative(t, w, k2);
  for (int i = 0; i < 12; ++i) t[i] = x[i] + half * k2[i];
  baseline_derivative(t, w, k3);
  for (int i = 0; i < 12; ++i) t[i] = x[i] + h * k3[i];
  baseline_derivative(t, w, k4);
  const double h6 = h / 6.0;
  for (int i = 0; i < 12; ++i) out[i] = x[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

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
