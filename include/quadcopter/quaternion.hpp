#pragma once
// Unit quaternions for attitude: Hamilton convention, scalar first, q = (qw, qx, qy, qz), rotating
// body-frame vectors into the world frame: v_W = q (0, v_B) q* = R_WB(q) v_B. The ZYX Euler angles
// of rotation.hpp describe the same R_WB (R_WB = Rz(psi) Ry(theta) Rx(phi), eq. 3), so the two
// parametrisations convert into each other here. Derivations and tests: docs/quaternion.md.
#include <cmath>

#include <Eigen/Core>

#include "rotation.hpp"
#include "scalar.hpp"
#include "state.hpp"

namespace quadcopter {

template <class Scalar>
using Quaternion = Eigen::Matrix<Scalar, 4, 1>;  // (qw, qx, qy, qz), not Eigen::Quaternion (x, y, z, w order)

/// The Hamilton product a (x) b.
template <class DA, class DB>
Quaternion<typename DA::Scalar> quaternion_product(const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DB>& b) noexcept {
  using S = typename DA::Scalar;
  return Quaternion<S>(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
                       a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
                       a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
                       a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}

/// R_WB(q) for any non-zero q: the homogeneous form divided by |q|^2, so a q that drifted off the
/// unit sphere still gives an exact rotation (the direction of q is the attitude).
template <class Derived>
Matrix3<typename Derived::Scalar> quaternion_rotation_WB(const Eigen::MatrixBase<Derived>& q) noexcept {
  using S = typename Derived::Scalar;
  const S w = q[0], x = q[1], y = q[2], z = q[3];
  const S inv = S(1) / (w * w + x * x + y * y + z * z);
  const S two = S(2) * inv;
  Matrix3<S> R;
  R << (w * w + x * x - y * y - z * z) * inv, two * (x * y - w * z), two * (x * z + w * y),
      two * (x * y + w * z), (w * w - x * x + y * y - z * z) * inv, two * (y * z - w * x),
      two * (x * z - w * y), two * (y * z + w * x), (w * w - x * x - y * y + z * z) * inv;
  return R;
}

/// The unit quaternion of the ZYX Euler angles eta = (phi, theta, psi): qz(psi) (x) qy(theta) (x)
/// qx(phi), whose R_WB equals rotation_WB(eta).
template <class Derived>
Quaternion<typename Derived::Scalar> euler_to_quaternion(const Eigen::MatrixBase<Derived>& eta) noexcept {
  using S = typename Derived::Scalar;
  const Vector3<S> half = eta * S(0.5);
  const EulerTrig<S> c(half);  // sines and cosines of the half angles
  return Quaternion<S>(c.cphi * c.cth * c.cpsi + c.sphi * c.sth * c.spsi,
                       c.sphi * c.cth * c.cpsi - c.cphi * c.sth * c.spsi,
                       c.cphi * c.sth * c.cpsi + c.sphi * c.cth * c.spsi,
                       c.cphi * c.cth * c.spsi - c.sphi * c.sth * c.cpsi);
}

/// ZYX Euler angles (phi, psi in [-pi, pi], theta in [-pi/2, pi/2]) of R_WB(q), for any non-zero
/// q (q and -q give the same angles; |q| need not be 1: every formula is homogeneous).
/// theta = atan2(-R31, |(R32, R33)|) (= asin(-R31), well conditioned near +-90 deg). phi and psi
/// from their half sum and half difference, which euler_to_quaternion's product gives as
///   w - y = c- cos((phi + psi)/2),  x + z = c- sin((phi + psi)/2),  c- = cos(theta/2) - sin(theta/2)
///   w + y = c+ cos((phi - psi)/2),  x - z = c+ sin((phi - psi)/2),  c+ = cos(theta/2) + sin(theta/2)
/// (products of half-angle sines and cosines). At theta = +90 deg (c- = 0) only phi - psi is
/// defined and is still exact; at -90 deg (c+ = 0) phi + psi: R_WB is recovered at gimbal lock.
template <class Derived>
Vector3<typename Derived::Scalar> quaternion_to_euler(const Eigen::MatrixBase<Derived>& q) noexcept {
  using std::atan2;
  using std::sqrt;
  using S = typename Derived::Scalar;
  const S w = q[0], x = q[1], y = q[2], z = q[3];
  // |q|^2 R_WB entries.
  const S r32 = S(2) * (y * z + w * x), r33 = w * w - x * x - y * y + z * z;
  const S r31 = S(2) * (x * z - w * y);
  const S half_sum = atan2(x + z, w - y), half_diff = atan2(x - z, w + y);
  return Vector3<S>(wrap_angle(S(half_sum + half_diff)), atan2(-r31, sqrt(r32 * r32 + r33 * r33)),
                    wrap_angle(S(half_sum - half_diff)));
}

}  // namespace quadcopter
