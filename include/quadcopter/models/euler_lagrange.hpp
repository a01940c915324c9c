#pragma once
// Euler-Lagrange quadrotor model, Luukkonen (2011) section 2.2, on the state
//   x = [ xi_W (3) | xi_dot_W (3) | eta (3) | eta_dot (3) ]   (eta = ZYX Euler angles, eq. 3)
// Translation as in NewtonEuler (eq. 15 = eq. 10, with the drag of eq. 21). Rotation, eq. (20):
//   eta_ddot = J^{-1} ( W_eta^T tau_B - W_eta^T (w_B x h_B) - C(eta, eta_dot) eta_dot ),
//   J = W_eta^T I W_eta (eq. 16), C of eq. (19), w_B = W_eta eta_dot.
// The generalised torques are W_eta^T tau_B, not tau_B as printed in eq. (18)/(20): the virtual work
// of tau_B is tau_B . (W_eta d eta). With tau_B the two forms disagree off level attitude
// (docs/errata.md, E8). The rotor gyroscopic torque -w_B x h_B enters the same way, so both
// forms describe the same motion.
#include <array>
#include "../params.hpp"
#include "../rotation.hpp"
#include "../rotors.hpp"
#include "../scalar.hpp"
#include "../state.hpp"
#include "aerodynamics.hpp"
#include "rigid_body.hpp"

#include <Eigen/LU>

namespace quadcopter {

template <class Scalar_>
class EulerLagrange {
 public:
  using Scalar = Scalar_;
  using State = StateVector<Scalar>;
  using Input = RotorSpeeds<Scalar>;
  static constexpr int kStates = kStateSize;
  static constexpr int kInputs = kInputSize;
  // Not p, q, r: the last three states are the Euler angles' rates, not body rates (sensors and
  // controllers that read body rates must not take them for ones).
  static constexpr std::array<const char*, kStates> kStateNames = {
      "x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "phi_dot", "theta_dot", "psi_dot"};

  /// Validates the parameters; refuses products of inertia and aerodynamics (std::invalid_argument).
  explicit EulerLagrange(const Params<Scalar>& params = Params<Scalar>{}) : p_(params) {
    p_.validate();
    require_papers_physics(p_, "EulerLagrange", false, false);
  }

  const Params<Scalar>& params() const noexcept { return p_; }

  template <class T>
  EulerLagrange<T> cast() const {
    return EulerLagrange<T>(p_.template cast<T>());
  }

  /// J(eta) = W_eta^T I W_eta, eq. (16).
  Matrix3<Scalar> inertia_matrix(const EulerTrig<Scalar>& c) const noexcept {
    Matrix3<Scalar> J;
    const Scalar cross = (p_.Iyy - p_.Izz) * c.cphi * c.sphi * c.cth;
    J << p_.Ixx, Scalar(0), -p_.Ixx * c.sth,
        Scalar(0), p_.Iyy * c.cphi * c.cphi + p_.Izz * c.sphi * c.sphi, cross,
        -p_.Ixx * c.sth, cross,
        p_.Ixx * c.sth * c.sth + p_.Iyy * c.sphi * c.sphi * c.cth * c.cth + p_.Izz * c.cphi * c.cphi * c.cth * c.cth;
    return J;
  }

  /// Coriolis matrix C(eta, eta_dot) of eq. (19), as printed (its product C eta_dot is verified
  /// against dJ/dt eta_dot - 1/2 d/d eta (eta_dot^T J eta_dot) in the tests).
  template <class D>
  Matrix3<Scalar> coriolis_matrix(const EulerTrig<Scalar>& c, const Eigen::MatrixBase<D>& eta_dot) const noexcept {
    const Scalar pd = eta_dot[0], td = eta_dot[1], sd = eta_dot[2];
    const Scalar sp = c.sphi, cp = c.cphi, st = c.sth, ct = c.cth;
    const Scalar Ixx = p_.Ixx, Iyy = p_.Iyy, Izz = p_.Izz;
    const Scalar sp2 = sp * sp, cp2 = cp * cp;
    Matrix3<Scalar> C;
    C(0, 0) = Scalar(0);
    C(0, 1) = (Iyy - Izz) * (td * cp * sp + sd * sp2 * ct) + (Izz - Iyy) * sd * cp2 * ct - Ixx * sd * ct;
    C(0, 2) = (Izz - Iyy) * sd * cp * sp * ct * ct;
    C(1, 0) = (Izz - Iyy) * (td * cp * sp + sd * sp2 * ct) + (Iyy - Izz) * sd * cp2 * ct + Ixx * sd * ct;
    C(1, 1) = (Izz - Iyy) * pd * cp * sp;
    C(1, 2) = -Ixx * sd * st * ct + Iyy * sd * sp2 * st * ct + Izz * sd * cp2 * st * ct;
    C(2, 0) = (Iyy - Izz) * sd * ct * ct * sp * cp - Ixx * td * ct;
    C(2, 1) = (Izz - Iyy) * (td * cp * sp * st + pd * sp2 * ct) + (Iyy - Izz) * pd * cp2 * ct +
              Ixx * sd * st * ct - Iyy * sd * sp2 * st * ct - Izz * sd * cp2 * st * ct;
    C(2, 2) = (Iyy - Izz) * pd * cp * sp * ct * ct - Iyy * td * sp2 * ct * st - Izz * td * cp2 * ct * st +
              Ixx * td * ct * st;
    return C;
  }

  template <class DX, class DU>
  State derivative(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& omega) const noexcept {
    const Wrench<Scalar> u = rotor_wrench(p_, omega);
    const EulerTrig<Scalar> c(x.template segment<3>(idx::euler));
    const Vector3<Scalar> eta_dot = x.template segment<3>(idx::body_rates);
    const Scalar vx = x[idx::vx], vy = x[idx::vy], vz = x[idx::vz];
    State xd;
    xd.template head<3>() = x.template segment<3>(idx::velocity);
    // eq. (15) = (10) with the drag of (21): NewtonEuler's law (rigid_body.hpp).
    const auto a_W = translational_acceleration(p_, u.thrust, c.cpsi * c.sth * c.cphi + c.spsi * c.sphi,
                                                c.spsi * c.sth * c.cphi - c.cpsi * c.sphi, c.cth * c.cphi, vx, vy, vz);
    xd[idx::vx] = a_W.x;
    xd[idx::vy] = a_W.y;
    xd[idx::vz] = a_W.z;
    xd.template segment<3>(idx::euler) = eta_dot;

    // Body rates only for the gyroscopic torque: w_B = W_eta eta_dot (eq. 4).
    Matrix3<Scalar> W;
    W << Scalar(1), Scalar(0), -c.sth, Scalar(0), c.cphi, c.cth * c.sphi, Scalar(0), -c.sphi, c.cth * c.cphi;
    const Vector3<Scalar> w_B = W * eta_dot;
    const Scalar h = p_.I_M * rotor_spin_sum(p_, omega);
    const Vector3<Scalar> gyro(-h * w_B[1], h * w_B[0], Scalar(0));  // -(w_B x h e3)
    const Vector3<Scalar> generalised = W.transpose() * (u.tau_B + gyro) - coriolis_matrix(c, eta_dot) * eta_dot;
    // det J = Ixx Iyy Izz cos^2(theta): invertible away from the singularity. The fixed-size 3x3
    // inverse is a cofactor formula, branch-free and valid for every scalar type (AutoDiff too).
    xd.template segment<3>(idx::body_rates) = inertia_matrix(c).inverse() * generalised;
    return xd;
  }

  static double singularity_measure(const State& x) noexcept {
    using std::cos;
    return cos(value_of(x[idx::theta]));
  }
  static constexpr const char* kSingularityName = "pitch reached the ZYX Euler singularity (theta = +-90 deg)";

  Input hover_input() const { return Input::Constant(hover_speed(p_)); }

 private:
  Params<Scalar> p_;
};

}  // namespace quadcopter

namespace quadcopter {

/// Newton-Euler state (body rates) -> Euler-Lagrange state (Euler-angle rates): eta_dot = W^-1 w_B.
template <class Derived>
StateVector<typename Derived::Scalar> to_euler_lagrange_state(const Eigen::MatrixBase<Derived>& x) {
  StateVector<typename Derived::Scalar> y = x;
  y.template segment<3>(idx::body_rates) =
      body_to_euler_rates(x.template segment<3>(idx::euler).eval()) * x.template segment<3>(idx::body_rates);
  return y;
}

/// Euler-Lagrange state -> Newton-Euler state: w_B = W eta_dot.
template <class Derived>
StateVector<typename Derived::Scalar> to_newton_euler_state(const Eigen::MatrixBase<Derived>& x) {
  StateVector<typename Derived::Scalar> y = x;
  y.template segment<3>(idx::body_rates) =
      euler_rates_to_body(x.template segment<3>(idx::euler).eval()) * x.template segment<3>(idx::body_rates);
  return y;
}

}  // namespace quadcopter
