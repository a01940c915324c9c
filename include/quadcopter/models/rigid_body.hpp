#pragma once
// The rigid-body laws every quadrotor model with world-frame velocity and body rates shares,
// written once: NewtonEuler (Euler-angle attitude) and NewtonEulerQuaternion (quaternion attitude)
// both call them (through the skeleton they share, rigid_body_model.hpp), so their forces and
// torques cannot drift apart. Derivation and tests: docs/quaternion.md.
//   v_W_dot = -g e3 + (T/m) z_B^W - (1/m) diag(Ax, Ay, Az) (v_W - wind_W)      eq. (10), (21)
//   I w_B_dot = tau_B - w_B x (I w_B) - w_B x h_B,  h_B = I_M sum_i s_i w_i e3  eq. (11), E2
// z_B^W = R_WB e3 is the body z axis in world coordinates (the thrust direction): each model
// computes it from its own attitude coordinates. The drag acts on the airspeed (wind_W: the
// constant wind of Params; 0 in the papers). I is the full inertia tensor (Ixy, Ixz, Iyz; 0 in
// the papers, where the diagonal form below is used unchanged).
#include "../params.hpp"
#include "../scalar.hpp"
#include "../state.hpp"

namespace quadcopter {

namespace rigid_body_detail {
// Not deduced: the scalar comes from Params alone, so AutoDiff expressions convert to it.
template <class T>
struct same {
  using type = T;
};
}  // namespace rigid_body_detail
template <class T>
using ScalarArg = typename rigid_body_detail::same<T>::type;

/// Three scalars by value: plain locals for the optimiser (an Eigen Vector3 return cost NewtonEuler
/// register spills, measured in its disassembly).
template <class Scalar>
struct Triple {
  Scalar x, y, z;
};

/// The linear drag of eq. (21) along one world axis [N]: A_i (v_i - wind_i), on the airspeed. The
/// one definition of the law: the models' translational_acceleration, the SE(3) law and the
/// trajectory inversions (which compensate it) all call it or linear_drag_W.
template <class Scalar>
QUADCOPTER_ALWAYS_INLINE Scalar linear_drag(const Scalar& A, const ScalarArg<Scalar>& v, const ScalarArg<Scalar>& wind) noexcept {
  return A * (v - wind);
}
/// The linear drag force [N] at world-frame velocity v_W (world frame; it acts as -linear_drag_W).
template <class Scalar>
Vector3<Scalar> linear_drag_W(const Params<Scalar>& p, const Vector3<Scalar>& v_W) noexcept {
  return Vector3<Scalar>(linear_drag(p.Ax, v_W[0], p.wind_x), linear_drag(p.Ay, v_W[1], p.wind_y),
                         linear_drag(p.Az, v_W[2], p.wind_z));
}

/// Linear acceleration in the world frame [m/s^2]: thrust T [N] along z_B^W (a unit vector,
/// world frame), gravity along -z_W, linear drag on the airspeed v_W - wind_W (linear_drag).
/// Written component by component in NewtonEuler's historical operation order (bit-identical).
/// `wind_W` is the wind velocity [m/s], world frame: the constant one of Params, or what a
/// time-varying wind gives at this instant (WithWind, models/with_wind.hpp).
template <class Scalar>
QUADCOPTER_ALWAYS_INLINE Triple<Scalar> translational_acceleration(const Params<Scalar>& p, const ScalarArg<Scalar>& thrust,
                                           const ScalarArg<Scalar>& zBx_W, const ScalarArg<Scalar>& zBy_W,
                                           const ScalarArg<Scalar>& zBz_W, const ScalarArg<Scalar>& vx_W,
                                           const ScalarArg<Scalar>& vy_W, const ScalarArg<Scalar>& vz_W,
                                           const Vector3<Scalar>& wind_W) noexcept {
  const Scalar Tm = thrust / p.m;
  return {Tm * zBx_W - linear_drag(p.Ax, vx_W, wind_W[0]) / p.m, Tm * zBy_W - linear_drag(p.Ay, vy_W, wind_W[1]) / p.m,
          Tm * zBz_W - p.g - linear_drag(p.Az, vz_W, wind_W[2]) / p.m};
}
/// The same in the constant wind of the parameters (wind_x, wind_y, wind_z).
template <class Scalar>
QUADCOPTER_ALWAYS_INLINE Triple<Scalar> translational_acceleration(const Params<Scalar>& p, const ScalarArg<Scalar>& thrust,
                                           const ScalarArg<Scalar>& zBx_W, const ScalarArg<Scalar>& zBy_W,
                                           const ScalarArg<Scalar>& zBz_W, const ScalarArg<Scalar>& vx_W,
                                           const ScalarArg<Scalar>& vy_W, const ScalarArg<Scalar>& vz_W) noexcept {
  return translational_acceleration(p, thrust, zBx_W, zBy_W, zBz_W, vx_W, vy_W, vz_W,
                                    Vector3<Scalar>(p.wind_x, p.wind_y, p.wind_z));
}

/// True when the inertia tensor has a non-zero product of inertia (in any batch lane).
template <class Scalar>
bool has_inertia_products(const Params<Scalar>& p) noexcept {
  return !(is_zero(p.Ixy) && is_zero(p.Ixz) && is_zero(p.Iyz));
}

/// Euler's equation in the body frame with the rotors' gyroscopic term, solved for w_B_dot
/// [rad/s^2]: w_B x h_B = h (q, -p, 0) with h = I_M spin_sum, spin_sum = sum_i s_i w_i [rad/s]
/// (rotor_spin_sum; the sign follows rotors.hpp's spins, errata E2). `full` selects the full
/// tensor (has_inertia_products, decided once by the model); else the diagonal form, in the
/// papers' operation order.
template <class Scalar>
QUADCOPTER_ALWAYS_INLINE Triple<Scalar> body_rate_derivative(const Params<Scalar>& p, const ScalarArg<Scalar>& p_B,
                                     const ScalarArg<Scalar>& q_B, const ScalarArg<Scalar>& r_B,
                                     const Vector3<Scalar>& tau_B, const ScalarArg<Scalar>& spin_sum,
                                     bool full = false) noexcept {
  const Scalar h = p.I_M * spin_sum;
  if (!full)
    return {((p.Iyy - p.Izz) * q_B * r_B - h * q_B + tau_B[0]) / p.Ixx,
            ((p.Izz - p.Ixx) * p_B * r_B + h * p_B + tau_B[1]) / p.Iyy,
            ((p.Ixx - p.Iyy) * p_B * q_B + tau_B[2]) / p.Izz};
  // I w_B (symmetric I), then the right-hand side tau - w x (I w) - w x (h e3).
  const Scalar A = p.Ixx, B = p.Iyy, C = p.Izz, D = p.Ixy, E = p.Ixz, F = p.Iyz;
  const Scalar Lx = A * p_B + D * q_B + E * r_B, Ly = D * p_B + B * q_B + F * r_B, Lz = E * p_B + F * q_B + C * r_B;
  const Scalar bx = tau_B[0] - (q_B * Lz - r_B * Ly) - h * q_B;
  const Scalar by = tau_B[1] - (r_B * Lx - p_B * Lz) + h * p_B;
  const Scalar bz = tau_B[2] - (p_B * Ly - q_B * Lx);
  // I^{-1} b by the adjugate of the symmetric tensor (positive definite: Params::validate).
  const Scalar c11 = B * C - F * F, c12 = E * F - C * D, c13 = D * F - B * E;
  const Scalar c22 = A * C - E * E, c23 = D * E - A * F, c33 = A * B - D * D;
  const Scalar inv_det = Scalar(1) / (A * c11 + D * c12 + E * c13);
  return {(c11 * bx + c12 * by + c13 * bz) * inv_det, (c12 * bx + c22 * by + c23 * bz) * inv_det,
          (c13 * bx + c23 * by + c33 * bz) * inv_det};
}

}  // namespace quadcopter
