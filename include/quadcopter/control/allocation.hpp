#pragma once
// Control allocation: rotor speeds for a requested thrust and body torques, within the rotor
// limits 0 <= w_i <= omega_max. Luukkonen (2011) section 5.2 notes that eq. (24) "can be infeasible
// with certain torques" and that "a method to calculate the best feasible torques" is needed; this
// is that method.
//
// In squared speeds s = w^2 the map is affine: s = M^-1 (T, tau_phi, tau_theta, tau_psi) (eq. 24,
// squared_rotor_speeds), and the box 0 <= s_i <= omega_max^2 is convex, so priorities can be met
// exactly, in closed form, without iteration:
//   1. thrust, clipped to [0, 4 k omega_max^2] (all rotors equal: always feasible);
//   2. roll and pitch torques together, scaled by the largest beta in [0, 1] that stays feasible
//      (their direction is kept, so the tilt axis is right even when its magnitude is not);
//   3. yaw torque, scaled by the largest alpha in [0, 1] feasible on top of 1 and 2.
// Yaw is therefore always the first command to be given up. Each scale is the minimum over the
// four rotors of the ratio at which that rotor hits a bound.
#include <algorithm>
#include <cmath>
#include <limits>

#include "../params.hpp"
#include "../rotors.hpp"

namespace quadcopter {

/// Bit flags of the commands that could not be met in full.
enum Saturation : unsigned {
  kSaturatedNone = 0,
  kSaturatedThrust = 1u << 0,
  kSaturatedRoll = 1u << 1,
  kSaturatedPitch = 1u << 2,
  kSaturatedYaw = 1u << 3,
};

struct Allocation {
  RotorSpeeds<double> omega = RotorSpeeds<double>::Zero();  ///< rotor speeds [rad/s], in [0, omega_max]
  double thrust = 0.0;                                      ///< thrust delivered [N]
  Vector3<double> tau_B = Vector3<double>::Zero();          ///< torques delivered [N m]
  double tilt_scale = 1.0;  ///< fraction of the requested roll/pitch torque delivered
  double yaw_scale = 1.0;   ///< fraction of the requested yaw torque delivered
  unsigned saturated = kSaturatedNone;  ///< Saturation flags
  bool feasible() const noexcept { return saturated == kSaturatedNone; }
};

namespace detail {
/// Largest t in [0, 1] with lo <= s0 + t ds <= hi elementwise, given s0 within the bounds.
inline double feasible_fraction(const RotorSpeeds<double>& s0, const RotorSpeeds<double>& ds, double hi) noexcept {
  double t = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (ds[i] < 0.0) t = std::min(t, s0[i] / -ds[i]);
    else if (ds[i] > 0.0 && std::isfinite(hi)) t = std::min(t, (hi - s0[i]) / ds[i]);
  }
  return std::max(t, 0.0);
}
}  // namespace detail

/// Best feasible rotor speeds for thrust T [N] and body torques tau_B [N m] (see the file comment).
/// Non-finite requests give zero speeds with every flag set.
inline Allocation allocate(const Params<double>& p, double thrust, const Vector3<double>& tau_B) noexcept {
  Allocation out;
  if (!std::isfinite(thrust) || !tau_B.allFinite()) {
    out.saturated = kSaturatedThrust | kSaturatedRoll | kSaturatedPitch | kSaturatedYaw;
    out.tilt_scale = out.yaw_scale = 0.0;
    return out;
  }
  const double smax = p.omega_max * p.omega_max;  // inf when unbounded
  const double T_max = 4.0 * p.k * smax;
  double T = thrust;
  if (T < 0.0 || T > T_max) {
    T = std::clamp(T, 0.0, T_max);
    out.saturated |= kSaturatedThrust;
  }
  const Vector3<double> zero = Vector3<double>::Zero();
  const RotorSpeeds<double> s_T = squared_rotor_speeds(p, T, zero);
  const RotorSpeeds<double> ds_tilt = squared_rotor_speeds(p, 0.0, Vector3<double>(tau_B[0], tau_B[1], 0.0));
  const RotorSpeeds<double> ds_yaw = squared_rotor_speeds(p, 0.0, Vector3<double>(0.0, 0.0, tau_B[2]));
  const double beta = detail::feasible_fraction(s_T, ds_tilt, smax);
  const RotorSpeeds<double> s_tilt = s_T + beta * ds_tilt;
  const double alpha = detail::feasible_fraction(s_tilt, ds_yaw, smax);
  RotorSpeeds<double> s = s_tilt + alpha * ds_yaw;
  if (beta < 1.0) {
    if (tau_B[0] != 0.0) out.saturated |= kSaturatedRoll;
    if (tau_B[1] != 0.0) out.saturated |= kSaturatedPitch;
  }
  if (alpha < 1.0 && tau_B[2] != 0.0) out.saturated |= kSaturatedYaw;
  out.tilt_scale = beta;
  out.yaw_scale = alpha;
  for (int i = 0; i < 4; ++i) out.omega[i] = std::sqrt(std::clamp(s[i], 0.0, smax));  // rounding only
  const Wrench<double> w = rotor_wrench(p, out.omega);
  out.thrust = w.thrust;
  out.tau_B = w.tau_B;
  return out;
}

}  // namespace quadcopter
