#pragma once
// The 12-state layout shared by the Newton-Euler model (Luukkonen 2011, section 2):
//   x = [ xi_W (3) | v_W (3) | eta (3) | w_B (3) ]
//   xi_W  = (x, y, z)        position of the centre of mass, world frame W (z up) [m]
//   v_W   = (vx, vy, vz)     velocity, world frame [m/s]
//   eta   = (phi, theta, psi) ZYX Euler angles of R_WB, eq. (3) [rad]
//   w_B   = (p, q, r)        body angular rates, body frame B [rad/s]
#include <array>

#include <Eigen/Core>

namespace quadcopter {

template <class Scalar>
using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
template <class Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <class Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
template <class Scalar>
using StateVector = Eigen::Matrix<Scalar, 12, 1>;
/// Rotor speeds w_1..w_4 [rad/s].
template <class Scalar>
using RotorSpeeds = Eigen::Matrix<Scalar, 4, 1>;

/// What a linearisation's or controller's input vector holds: rotor speeds w_i [rad/s] or their
/// squares w_i^2 [rad^2/s^2] (Tang & Phelps' u_i = Omega_i^2).
enum class InputKind { rotor_speeds, squared_rotor_speeds };

/// Index of every state component: x[idx::theta] is the pitch angle.
namespace idx {
inline constexpr int x = 0, y = 1, z = 2;
inline constexpr int vx = 3, vy = 4, vz = 5;
inline constexpr int phi = 6, theta = 7, psi = 8;
inline constexpr int p = 9, q = 10, r = 11;
inline constexpr int position = 0, velocity = 3, euler = 6, body_rates = 9;
}  // namespace idx

inline constexpr int kStateSize = 12;
inline constexpr int kInputSize = 4;

/// Names of the state components in order (also quadcopter.STATE_NAMES in Python).
/// The 12-state models' kStateNames member (models/concept.hpp) is this array.
inline constexpr std::array<const char*, kStateSize> kStateNames = {"x",   "y",     "z",   "vx", "vy", "vz",
                                                                    "phi", "theta", "psi", "p",  "q",  "r"};

// Named segments: `position(x) = ...` works on any 12-vector expression.
template <class Derived>
auto position(Eigen::MatrixBase<Derived>& x) { return x.template segment<3>(idx::position); }
template <class Derived>
auto position(const Eigen::MatrixBase<Derived>& x) { return x.template segment<3>(idx::position); }
template <class Derived>
auto velocity(Eigen::MatrixBase<Derived>& x) { return x.template segment<3>(idx::velocity); }
template <class Derived>
auto velocity(const Eigen::MatrixBase<Derived>& x) { return x.template segment<3>(idx::velocity); }
template <class Derived>
auto euler_angles(Eigen::MatrixBase<Derived>& x) { return x.template segment<3>(idx::euler); }
template <class Derived>
auto euler_angles(const Eigen::MatrixBase<Derived>& x) { return x.template segment<3>(idx::euler); }
template <class Derived>
auto body_rates(Eigen::MatrixBase<Derived>& x) { return x.template segment<3>(idx::body_rates); }
template <class Derived>
auto body_rates(const Eigen::MatrixBase<Derived>& x) { return x.template segment<3>(idx::body_rates); }

}  // namespace quadcopter
