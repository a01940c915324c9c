#pragma once
// Tang & Phelps (2017) quadrotor model, section 1, eq. (1)-(11), kept faithful to the paper:
//   x = [ p_W (3) | v_W (3) | (phi, theta, psi) 3-1-3 Euler angles | w_B (3) body rates ]
//   m p_ddot = -m g e3 + R T_b - k_d v,   T_b = k sum_i Omega_i^2 e3                eq. (1), (9)
//   eta_dot = C^{-1} w_B, with C the *ZYX* rate matrix the paper prints in 1.2       eq. (10)
//   I w_dot = tau_b - w x I w                                                        eq. (2), (11)
//   tau_b = ( l k (O1^2 - O3^2), l k (O2^2 - O4^2), b (O1^2 - O2^2 + O3^2 - O4^2) )  section 1.4
// R is the paper's 3-1-3 matrix, R_WB = Rz(psi) Rx(theta) Rz(phi) (the Appendix B code; the printed
// matrix drops a term of R[1][0]). Using the ZYX rate matrix with 3-1-3 angles is inconsistent, as is
// calling phi "roll about x"; both are kept because they are the paper's model, and recorded in
// docs/errata.md (TP1-TP8). The drag coefficient k_d is Params::Ax (= Ay = Az by default); no rotor
// inertia term. Rotor layout: 1 at +y_B, 3 at -y_B, 2 at -x_B, 4 at +x_B.
#include <array>
#include "../params.hpp"
#include "../rotation.hpp"
#include "../rotors.hpp"
#include "../scalar.hpp"
#include "../state.hpp"
#include "aerodynamics.hpp"

namespace quadcopter {

template <class Scalar_>
class TangPhelps {
 public:
  using Scalar = Scalar_;
  using State = StateVector<Scalar>;
  using Input = RotorSpeeds<Scalar>;  // Omega_1..Omega_4 [rad/s]; the paper's input is u_i = Omega_i^2
  static constexpr int kStates = kStateSize;
  static constexpr int kInputs = kInputSize;
  static constexpr std::array<const char*, kStates> kStateNames = ::quadcopter::kStateNames;

  /// Validates the parameters; refuses what the paper's model lacks (std::invalid_argument): a
  /// rotor layout of Params other than the default (the paper's layout is fixed, section 1.4),
  /// products of inertia, aerodynamics and wind.
  explicit TangPhelps(const Params<Scalar>& params = Params<Scalar>{}) : p_(params) {
    p_.validate();
    require_papers_physics(p_, "TangPhelps", true, true);
  }

  const Params<Scalar>& params() const noexcept { return p_; }

  template <class T>
  TangPhelps<T> cast() const {
    return TangPhelps<T>(p_.template cast<T>());
  }

  /// The paper's 3-1-3 rotation R_WB = Rz(psi) Rx(theta) Rz(phi) (section 1.2, Appendix B).
  template <class D>
  static Matrix3<Scalar> rotation(const Eigen::MatrixBase<D>& eta) noexcept {
    const EulerTrig<Scalar> c(eta);
    Matrix3<Scalar> R;
    R << c.cphi * c.cpsi - c.cth * c.sphi * c.spsi, -c.cpsi * c.sphi - c.cphi * c.cth * c.spsi, c.sth * c.spsi,
        c.cth * c.cpsi * c.sphi + c.cphi * c.spsi, c.cphi * c.cth * c.cpsi - c.sphi * c.spsi, -c.cpsi * c.sth,
        c.sphi * c.sth, c.cphi * c.sth, c.cth;
    return R;
  }

  /// Body torques of section 1.4 from rotor speeds.
  template <class D>
  Vector3<Scalar> torques(const Eigen::MatrixBase<D>& omega) const noexcept {
    const Scalar u1 = omega[0] * omega[0], u2 = omega[1] * omega[1];
    const Scalar u3 = omega[2] * omega[2], u4 = omega[3] * omega[3];
    const Scalar lk = p_.l * p_.k;
    return Vector3<Scalar>(lk * (u1 - u3), lk * (u2 - u4), p_.b * (u1 - u2 + u3 - u4));
  }

  template <class DX, class DU>
  State derivative(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& omega) const noexcept {
    const EulerTrig<Scalar> c(x.template segment<3>(idx::euler));
    const Scalar wx = x[idx::p], wy = x[idx::q], wz = x[idx::r];
    const Scalar thrust = p_.k * omega.squaredNorm();
    const Vector3<Scalar> tau = torques(omega);
    State xd;
    xd.template head<3>() = x.template segment<3>(idx::velocity);  // eq. (8)
    // eq. (1): third column of the 3-1-3 R is (S_theta S_psi, -C_psi S_theta, C_theta).
    const Scalar Tm = thrust / p_.m;
    xd[idx::vx] = Tm * c.sth * c.spsi - p_.Ax * x[idx::vx] / p_.m;
    xd[idx::vy] = -Tm * c.sth * c.cpsi - p_.Ay * x[idx::vy] / p_.m;
    xd[idx::vz] = Tm * c.cth - p_.g - p_.Az * x[idx::vz] / p_.m;
    // eq. (10), simplified: C^{-1} is W_eta^{-1} of ZYX angles.
    const Scalar s = c.sphi * wy + c.cphi * wz;
    xd[idx::phi] = wx + s * c.sth / c.cth;
    xd[idx::theta] = c.cphi * wy - c.sphi * wz;
    xd[idx::psi] = s / c.cth;
    // eq. (11)
    xd[idx::p] = ((p_.Iyy - p_.Izz) * wy * wz + tau[0]) / p_.Ixx;
    xd[idx::q] = ((p_.Izz - p_.Ixx) * wx * wz + tau[1]) / p_.Iyy;
    xd[idx::r] = ((p_.Ixx - p_.Iyy) * wx * wy + tau[2]) / p_.Izz;
    return xd;
  }

  /// The paper's rate matrix C^{-1} is singular at cos(theta) = 0.
  static double singularity_measure(const State& x) noexcept {
    using std::cos;
    return cos(value_of(x[idx::theta]));
  }
  static constexpr const char* kSingularityName =
      "theta reached +-90 deg, where the paper's rate matrix C of eq. (10) is singular";

  /// Hover: every rotor at sqrt(m g / 4 k); u_i* = m g / 4 k.
  Input hover_input() const { return Input::Constant(hover_speed(p_)); }

 private:
  Params<Scalar> p_;
};

}  // namespace quadcopter

namespace quadcopter {

/// The linearisation Tang & Phelps use, with inputs u_i = Omega_i^2, kept verbatim as data
/// (docs/errata.md compares it with the exact Jacobian). `appendix = true` (default) gives the
/// matrices of the Appendix A code that produced their results, where A(6,7) = -2.45; section 2.1
/// prints -2.4525 there. Everything else is the same in both.
struct TangPhelpsPrintedLinearization {
  Eigen::Matrix<double, 12, 12> A;
  Eigen::Matrix<double, 12, 4> B;
  Eigen::Matrix<double, 12, 1> x0;  ///< initial condition of Appendix A: y = 1, psi = pi/4
};

inline TangPhelpsPrintedLinearization tang_phelps_printed_linearization(bool appendix = true) {
  TangPhelpsPrintedLinearization p;
  p.A.setZero();
  p.A(0, 3) = p.A(1, 4) = p.A(2, 5) = 1.0;
  p.A(3, 3) = p.A(4, 4) = p.A(5, 5) = -0.5342;
  p.A(4, 7) = -9.81;
  p.A(5, 6) = appendix ? -2.45 : -2.4525;
  p.A(6, 9) = p.A(7, 10) = p.A(8, 11) = 1.0;
  const double a = 0.0637, b = 0.14, c = 0.529;
  p.B.setZero();
  p.B(3, 0) = a;
  p.B.row(5).setConstant(a);
  p.B.row(9) << b, 0, -b, 0;
  p.B.row(10) << 0, b, 0, -b;
  p.B.row(11) << c, -c, c, -c;
  p.x0.setZero();
  p.x0[1] = 1.0;
  p.x0[8] = 3.14159265358979323846 / 4;
  return p;
}

}  // namespace quadcopter
