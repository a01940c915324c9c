#pragma once
// The rigid-body laws every quadrotor model with world-frame velocity and body rates shares,
// written once: NewtonEuler (Euler-angle attitude) and NewtonEulerQuaternion (quaternion attitude)
// both call them, so their forces and torques cannot drift apart. Derivation and tests:
// docs/quaternion.md.
//   v_W_dot = -g e3 + (T/m) z_B^W - (1/m) diag(Ax, Ay, Az) v_W               eq. (10), (21)
//   I w_B_dot = tau_B - w_B x (I w_B) - w_B x h_B,  h_B = I_M sum_i s_i w_i e3  eq. (11), E2
// z_B^W = R_WB e3 is the body z axis in world coordinates (the thrust direction): each model
// computes it from its own attitude coordinates.
#include "../params.hpp"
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

/// Linear acceleration in the world frame [m/s^2]: thrust T [N] along z_B^W (a unit vector,
/// world frame), gravity along -z_W, linear drag on the world-frame velocity v_W.
/// Written component by component in NewtonEuler's historical operation order (bit-identical).
template <class Scalar>
Triple<Scalar> translational_acceleration(const Params<Scalar>& p, const ScalarArg<Scalar>& thrust,
                                           const ScalarArg<Scalar>& zBx_W, const ScalarArg<Scalar>& zBy_W,
                                           const ScalarArg<Scalar>& zBz_W, const ScalarArg<Scalar>& vx_W,
                                           const ScalarArg<Scalar>& vy_W, const ScalarArg<Scalar>& vz_W) noexcept {
  const Scalar Tm = thrust / p.m;
  return {Tm * zBx_W - p.Ax * vx_W / p.m, Tm * zBy_W - p.Ay * vy_W / p.m, Tm * zBz_W - p.g - p.Az * vz_W / p.m};
}

/// Euler's equation in the body frame with the rotors' gyroscopic term, solved for w_B_dot
/// [rad/s^2] (diagonal inertia): w_B x h_B = h (q, -p, 0) with h = I_M spin_sum, spin_sum =
/// sum_i s_i w_i [rad/s] (rotor_spin_sum; the sign follows rotors.hpp's spins, errata E2).
template <class Scalar>
Triple<Scalar> body_rate_derivative(const Params<Scalar>& p, const ScalarArg<Scalar>& p_B,
                                     const ScalarArg<Scalar>& q_B, const ScalarArg<Scalar>& r_B,
                                     const Vector3<Scalar>& tau_B, const ScalarArg<Scalar>& spin_sum) noexcept {
  const Scalar h = p.I_M * spin_sum;
  return {((p.Iyy - p.Izz) * q_B * r_B - h * q_B + tau_B[0]) / p.Ixx,
          ((p.Izz - p.Ixx) * p_B * r_B + h * p_B + tau_B[1]) / p.Iyy, ((p.Ixx - p.Iyy) * p_B * q_B + tau_B[2]) / p.Izz};
}

}  // namespace quadcopter
