#pragma once
// Attitude kinematics for ZYX (yaw-pitch-roll) Euler angles, Luukkonen (2011) eq. (3), (4), (12).
// R_WB maps body-frame vectors to the world frame: v_W = R_WB v_B, R_WB = Rz(psi) Ry(theta) Rx(phi).
#include <cmath>

#include "scalar.hpp"
#include "state.hpp"

namespace quadcopter {

/// Sines and cosines of the three Euler angles, computed once per evaluation, each pair by one
/// sin_cos (scalar.hpp): one joint evaluation per angle where the scalar has one (batch lanes).
template <class Scalar>
struct EulerTrig {
  Scalar sphi, cphi, sth, cth, spsi, cpsi;
  template <class Derived>
  explicit EulerTrig(const Eigen::MatrixBase<Derived>& eta) noexcept {
    sin_cos(Scalar(eta[0]), sphi, cphi);
    sin_cos(Scalar(eta[1]), sth, cth);
    sin_cos(Scalar(eta[2]), spsi, cpsi);
  }
};

/// R_WB(eta), eq. (3) (checked: equals Rz(psi) Ry(theta) Rx(phi)).
template <class Scalar>
Matrix3<Scalar> rotation_WB(const EulerTrig<Scalar>& c) noexcept {
  Matrix3<Scalar> R;
  R << c.cpsi * c.cth, c.cpsi * c.sth * c.sphi - c.spsi * c.cphi, c.cpsi * c.sth * c.cphi + c.spsi * c.sphi,
      c.spsi * c.cth, c.spsi * c.sth * c.sphi + c.cpsi * c.cphi, c.spsi * c.sth * c.cphi - c.cpsi * c.sphi,
      -c.sth, c.cth * c.sphi, c.cth * c.cphi;
  return R;
}
template <class Derived>
Matrix3<typename Derived::Scalar> rotation_WB(const Eigen::MatrixBase<Derived>& eta) noexcept {
  return rotation_WB(EulerTrig<typename Derived::Scalar>(eta));
}

/// W_eta, eq. (4): body rates from Euler-angle rates, w_B = W_eta * eta_dot.
template <class Derived>
Matrix3<typename Derived::Scalar> euler_rates_to_body(const Eigen::MatrixBase<Derived>& eta) noexcept {
  using Scalar = typename Derived::Scalar;
  const EulerTrig<Scalar> c(eta);
  Matrix3<Scalar> W;
  W << Scalar(1), Scalar(0), -c.sth,
      Scalar(0), c.cphi, c.cth * c.sphi,
      Scalar(0), -c.sphi, c.cth * c.cphi;
  return W;
}

/// W_eta^{-1}, eq. (4): Euler-angle rates from body rates, eta_dot = W_eta^{-1} w_B.
/// Singular at cos(theta) = 0 (theta = +-90 deg); see is_euler_singular().
template <class Scalar>
Matrix3<Scalar> body_to_euler_rates(const EulerTrig<Scalar>& c) noexcept {
  const Scalar tth = c.sth / c.cth;
  Matrix3<Scalar> Wi;
  Wi << Scalar(1), c.sphi * tth, c.cphi * tth,
      Scalar(0), c.cphi, -c.sphi,
      Scalar(0), c.sphi / c.cth, c.cphi / c.cth;
  return Wi;
}
template <class Derived>
Matrix3<typename Derived::Scalar> body_to_euler_rates(const Eigen::MatrixBase<Derived>& eta) noexcept {
  return body_to_euler_rates(EulerTrig<typename Derived::Scalar>(eta));
}

/// d/dt W_eta^{-1}, eq. (12) as corrected in docs/errata.md (E3, E4): entry (1,3) is
/// -phidot S_phi T_theta + thetadot C_phi / C_theta^2 and entry (3,2) has thetadot, not phidot.
template <class D1, class D2>
Matrix3<typename D1::Scalar> body_to_euler_rates_dot(const Eigen::MatrixBase<D1>& eta,
                                                     const Eigen::MatrixBase<D2>& eta_dot) noexcept {
  using Scalar = typename D1::Scalar;
  const EulerTrig<Scalar> c(eta);
  const Scalar pd = eta_dot[0], td = eta_dot[1];
  const Scalar tth = c.sth / c.cth, c2 = c.cth * c.cth;
  Matrix3<Scalar> D;
  D << Scalar(0), pd * c.cphi * tth + td * c.sphi / c2, -pd * c.sphi * tth + td * c.cphi / c2,
      Scalar(0), -pd * c.sphi, -pd * c.cphi,
      Scalar(0), pd * c.cphi / c.cth + td * c.sphi * tth / c.cth, -pd * c.sphi / c.cth + td * c.cphi * tth / c.cth;
  return D;
}

/// d/dt W_eta (euler_rates_to_body): w_B_dot = W eta_ddot + W_dot eta_dot.
template <class D1, class D2>
Matrix3<typename D1::Scalar> euler_rates_to_body_dot(const Eigen::MatrixBase<D1>& eta,
                                                     const Eigen::MatrixBase<D2>& eta_dot) noexcept {
  using Scalar = typename D1::Scalar;
  const EulerTrig<Scalar> c(eta);
  const Scalar pd = eta_dot[0], td = eta_dot[1];
  Matrix3<Scalar> D;
  D << Scalar(0), Scalar(0), -c.cth * td,
      Scalar(0), -c.sphi * pd, -c.sth * c.sphi * td + c.cth * c.cphi * pd,
      Scalar(0), -c.cphi * pd, -c.sth * c.cphi * td - c.cth * c.sphi * pd;
  return D;
}

/// Closest |cos(theta)| accepted at the API boundary before the ZYX angles are declared singular.
inline constexpr double kEulerSingularityCos = 1e-6;

/// True where the ZYX parameterisation breaks down (theta = +-90 deg, eq. (4)).
inline bool is_euler_singular(double theta) noexcept {
  return !(std::abs(std::cos(theta)) > kEulerSingularityCos);
}

}  // namespace quadcopter
