#pragma once
// Control allocation: rotor speeds for a requested thrust and body torques, within the rotor
// limits 0 <= w_i <= omega_max. Luukkonen (2011) section 5.2 notes that eq. (24) "can be infeasible
// with certain torques" and that "a method to calculate the best feasible torques" is needed; this
// is that method, and the ONE saturation policy of every thrust-and-torque control law (the PD of
// eq. 23, the trajectory inversion, the integrated PD), on the single-drone and the batch path.
//
// In squared speeds s = w^2 the map is affine: s = M^-1 (T, tau_phi, tau_theta, tau_psi) (eq. 24,
// squared_rotor_speeds), and the box 0 <= s_i <= omega_max^2 is convex, so priorities can be met
// exactly, in closed form, without iteration:
//   1. thrust, clipped to [0, 4 k omega_max^2] (all rotors equal in a layout symmetric about the
//      centre of mass, so always feasible; in an asymmetric one the final clamp limits the rotor
//      that the thrust alone would push past omega_max);
//   2. roll and pitch torques together, scaled by the largest beta in [0, 1] that stays feasible
//      (their direction is kept, so the tilt axis is right even when its magnitude is not);
//   3. yaw torque, scaled by the largest alpha in [0, 1] feasible on top of 1 and 2.
// Yaw is therefore always the first command to be given up. Each scale is the minimum over the
// four rotors of the ratio at which that rotor hits a bound.
//
// allocate_speeds<Scalar> is branch-free (if_less selects, scalar.hpp), so it runs unchanged on
// double, float, AutoDiff and the batch engine's lanes; allocate() adds, for double, the
// saturation flags and the wrench actually delivered.
#include <algorithm>
#include <cmath>
#include <limits>

#include "../params.hpp"
#include "../rotors.hpp"
#include "../scalar.hpp"

namespace quadcopter {

/// Bit flags of the commands that could not be met in full.
enum Saturation : unsigned {
  kSaturatedNone = 0,
  kSaturatedThrust = 1u << 0,
  kSaturatedRoll = 1u << 1,
  kSaturatedPitch = 1u << 2,
  kSaturatedYaw = 1u << 3,
};

/// A thrust [N] along +z_B and body torques [N m] requested by a control law.
template <class Scalar>
struct ThrustTorques {
  Scalar thrust;
  Vector3<Scalar> tau_B;
};

/// What allocate_speeds computes: the rotor speeds and the scales it applied.
template <class Scalar>
struct AllocatedSpeeds {
  RotorSpeeds<Scalar> omega;  ///< rotor speeds [rad/s], in [0, omega_max]; 0 for a non-finite request
  Scalar thrust;              ///< the thrust after clipping [N]
  Scalar tilt_scale;          ///< beta: fraction of the roll/pitch torque kept
  Scalar yaw_scale;           ///< alpha: fraction of the yaw torque kept
};

namespace detail {
/// Largest t in [0, 1] with 0 <= s0 + t ds <= hi elementwise, given s0 within the bounds.
/// Rotor i bounds t by s0_i / -ds_i when ds_i < 0 and by (hi - s0_i) / ds_i when ds_i > 0 (+inf
/// when hi is); the quotient of the other case is computed and discarded (select, not branch).
template <class Scalar>
Scalar feasible_fraction(const RotorSpeeds<Scalar>& s0, const RotorSpeeds<Scalar>& ds, const Scalar& hi) noexcept {
  const Scalar zero(0), one(1);
  Scalar t = one;
  for (int i = 0; i < 4; ++i) {
    const Scalar d = ds[i];
    const Scalar down = s0[i] / -d, up = (hi - s0[i]) / d;
    const Scalar r = if_less(d, zero, down, if_less(zero, d, up, one));
    t = if_less(r, t, r, t);
  }
  return if_less(t, zero, zero, t);
}
}  // namespace detail

/// Best feasible rotor speeds for thrust T [N] and body torques tau_B [N m] (see the file comment).
/// A non-finite request gives zero speeds and zero scales.
template <class Scalar>
AllocatedSpeeds<Scalar> allocate_speeds(const Params<Scalar>& p, const Scalar& thrust,
                                        const Vector3<Scalar>& tau_B) noexcept {
  using std::sqrt;
  const Scalar zero(0);
  const Scalar smax = p.omega_max * p.omega_max;  // inf when unbounded
  AllocatedSpeeds<Scalar> out;
  out.thrust = clamp_to(thrust, zero, Scalar(Scalar(4) * p.k * smax));
  const Eigen::Matrix<Scalar, 4, 4> Minv = mixer_inverse(p);  // one inverse for the three parts
  const RotorSpeeds<Scalar> s_T = Minv.col(0) * out.thrust;
  const RotorSpeeds<Scalar> ds_tilt = Minv.col(1) * tau_B[0] + Minv.col(2) * tau_B[1];
  const RotorSpeeds<Scalar> ds_yaw = Minv.col(3) * tau_B[2];
  const Scalar beta = detail::feasible_fraction(s_T, ds_tilt, smax);
  const RotorSpeeds<Scalar> s_tilt = s_T + beta * ds_tilt;
  const Scalar alpha = detail::feasible_fraction(s_tilt, ds_yaw, smax);
  // 0 when every input is finite, NaN otherwise: the probe of the non-finite request.
  const Scalar probe = (thrust - thrust) + (tau_B[0] - tau_B[0]) + (tau_B[1] - tau_B[1]) + (tau_B[2] - tau_B[2]);
  const Scalar one(1);
  const Scalar finite = if_less(Scalar(probe * probe), one, one, zero);
  for (int i = 0; i < 4; ++i)  // the clamp only removes rounding
    out.omega[i] = if_less(zero, finite, Scalar(sqrt(clamp_to(Scalar(s_tilt[i] + alpha * ds_yaw[i]), zero, smax))), zero);
  out.tilt_scale = if_less(zero, finite, beta, zero);
  out.yaw_scale = if_less(zero, finite, alpha, zero);
  return out;
}

/// The allocation of a double request with what was delivered and which commands saturated.
struct Allocation {
  RotorSpeeds<double> omega = RotorSpeeds<double>::Zero();  ///< rotor speeds [rad/s], in [0, omega_max]
  double thrust = 0.0;                                      ///< thrust delivered [N]
  Vector3<double> tau_B = Vector3<double>::Zero();          ///< torques delivered [N m]
  double tilt_scale = 1.0;  ///< fraction of the requested roll/pitch torque delivered
  double yaw_scale = 1.0;   ///< fraction of the requested yaw torque delivered
  unsigned saturated = kSaturatedNone;  ///< Saturation flags
  bool feasible() const noexcept { return saturated == kSaturatedNone; }
};

/// allocate_speeds for double, with the saturation flags and the delivered wrench.
/// Non-finite requests give zero speeds with every flag set.
inline Allocation allocate(const Params<double>& p, double thrust, const Vector3<double>& tau_B) noexcept {
  const AllocatedSpeeds<double> a = allocate_speeds(p, thrust, tau_B);
  Allocation out;
  out.omega = a.omega;
  out.tilt_scale = a.tilt_scale;
  out.yaw_scale = a.yaw_scale;
  if (!std::isfinite(thrust) || !tau_B.allFinite()) {
    out.saturated = kSaturatedThrust | kSaturatedRoll | kSaturatedPitch | kSaturatedYaw;
    return out;
  }
  if (a.thrust != thrust) out.saturated |= kSaturatedThrust;
  if (a.tilt_scale < 1.0) {
    if (tau_B[0] != 0.0) out.saturated |= kSaturatedRoll;
    if (tau_B[1] != 0.0) out.saturated |= kSaturatedPitch;
  }
  if (a.yaw_scale < 1.0 && tau_B[2] != 0.0) out.saturated |= kSaturatedYaw;
  const Wrench<double> w = rotor_wrench(p, out.omega);
  out.thrust = w.thrust;
  out.tau_B = w.tau_B;
  return out;
}

/// Overload for a ThrustTorques request.
inline Allocation allocate(const Params<double>& p, const ThrustTorques<double>& request) noexcept {
  return allocate(p, request.thrust, request.tau_B);
}

}  // namespace quadcopter
