#pragma once
// The ground (issue 14; docs/ground.md): Cheeseman-Bennett ground effect on each rotor's thrust and a
// ground plane z_W = ground_z the drone cannot fall through, a penalty contact at the centre of mass.
// Both are off by default (rotor_radius = 0, ground_stiffness = 0: the papers' free flight); the
// rigid-body models (NewtonEuler, NewtonEulerQuaternion) switch each on at construction when its
// parameter is non-zero, so the papers' models cost nothing more.
//
// Ground effect, Cheeseman & Bennett (1955), a rotor of radius R at height h above the ground:
//   T_IGE / T_OGE = 1 / (1 - (R / (4 h))^2)
// (the method of images on a uniform inflow). It diverges at h = R/4 and was validated down to
// about h = R/2 (gain 4/3); below that the gain is held at 4/3 (the validity limit). h_i is hub i's
// height, z - ground_z + (R_WB l r_i)_z: a tilted drone near the ground gets a righting moment. The
// rotors' drag torque b w^2 is left unchanged (the formula is for thrust at equal power per disc).
//
// Contact, a spring-damper on the penetration d = ground_z - z > 0 of the centre of mass:
//   N = max(0, k_g d - c_g v_z)                      normal force [N], along +z_W, never pulling
//   F_t = -mu N v_t / sqrt(|v_t|^2 + v_s^2)          friction [N], v_t = (v_x, v_y), v_s = kGroundSlipSpeed
// (Coulomb friction regularised below the slip speed v_s: smooth, so every integrator and the
// AutoDiff Jacobians handle it). A point contact: no moment, so a landed drone does not tip over. The
// contact is stiff: RK4 needs dt well below 2 / sqrt(k_g / m) (docs/ground.md has the numbers).
#include <cmath>
#include <cstddef>

#include "../params.hpp"
#include "../rotors.hpp"
#include "../scalar.hpp"
#include "rigid_body.hpp"

namespace quadcopter {

/// The regularisation speed of the contact's Coulomb friction [m/s]: below it the friction is viscous.
inline constexpr double kGroundSlipSpeed = 0.01;

/// True when p switches ground effect on (rotor_radius > 0 in some lane).
template <class Scalar>
bool has_ground_effect(const Params<Scalar>& p) noexcept {
  return !is_zero(p.rotor_radius);
}
/// True when p puts a ground plane (ground_stiffness > 0 in some lane).
template <class Scalar>
bool has_ground_contact(const Params<Scalar>& p) noexcept {
  return !is_zero(p.ground_stiffness);
}

/// Cheeseman-Bennett's thrust gain at height h [m] for rotor radius R [m], held at 4/3 for h < R/2.
template <class Scalar>
Scalar ground_effect_gain(const Scalar& R, const ScalarArg<Scalar>& h) noexcept {
  const Scalar h_min = Scalar(0.5) * R;
  const Scalar h_eff = if_less(Scalar(h), h_min, h_min, Scalar(h));
  const Scalar r = R / (Scalar(4) * h_eff);
  return Scalar(1) / (Scalar(1) - r * r);
}

/// The rotor wrench (rotors.hpp's law) in ground effect: f_i = gain_i k w_i^2 with gain_i the
/// Cheeseman-Bennett gain at hub i's height. `z` is the centre of mass's height [m] and (zx, zy, zz)
/// the third row of R_WB (the world z components of x_B, y_B, z_B).
template <class Scalar, class Derived>
Wrench<Scalar> rotor_wrench_in_ground_effect(const Params<Scalar>& p, const Eigen::MatrixBase<Derived>& omega,
                                              const ScalarArg<Scalar>& z, const ScalarArg<Scalar>& zx,
                                              const ScalarArg<Scalar>& zy, const ScalarArg<Scalar>& zz) noexcept {
  Scalar t[4], q[4];  // gain_i w_i^2 (thrust), w_i^2 (drag torque)
  for (int i = 0; i < 4; ++i) {
    const auto j = static_cast<std::size_t>(i);
    const Scalar h = z - p.ground_z + p.l * (zx * p.rx[j] + zy * p.ry[j] + zz * p.rz[j]);
    q[i] = Scalar(omega[i]) * Scalar(omega[i]);
    t[i] = ground_effect_gain(p.rotor_radius, h) * q[i];
  }
  return rotor_wrench_of_squares(p, t, q);
}

/// The contact's acceleration [m/s^2], world frame, at centre-of-mass height z and velocity v_W.
template <class Scalar>
Triple<Scalar> ground_contact_acceleration(const Params<Scalar>& p, const ScalarArg<Scalar>& z,
                                           const ScalarArg<Scalar>& vx, const ScalarArg<Scalar>& vy,
                                           const ScalarArg<Scalar>& vz) noexcept {
  using std::sqrt;
  const Scalar zero(0), d = p.ground_z - z;
  const Scalar push = p.ground_stiffness * d - p.ground_damping * vz;
  const Scalar N = if_less(zero, d, if_less(zero, push, push, zero), zero);  // in contact and pushing
  const Scalar vs = Scalar(kGroundSlipSpeed);
  const Scalar mu_N_per_v = p.ground_friction * N / sqrt(vx * vx + vy * vy + vs * vs);
  return {-mu_N_per_v * vx / p.m, -mu_N_per_v * vy / p.m, N / p.m};
}

}  // namespace quadcopter
