#pragma once
// The hand-written baseline of the single-drone benchmarks: the equations of
// NewtonEuler<double>::derivative (models/newton_euler.hpp, rotors.hpp, rotation.hpp) and RK4 on
// raw double arrays, with the default Params (Luukkonen 2011, Table 1) as constexpr. Operation
// order follows the headers, so the results agree bit for bit on x86-64 without FMA contraction
// (checked by bench_core.cpp's [baseline] tests and by consumer/rk4_consumer.cpp at every run).
// Shared by bench_core.cpp (in the build tree) and consumer/ (against the installed package).
#include <cmath>

namespace quadcopter_baseline {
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

}  // namespace quadcopter_baseline
