#pragma once
// Newton-Euler quadrotor model, Luukkonen (2011) section 2.1 with the drag of section 2.3.
//   xi_dot  = v_W
//   v_W_dot = -g e3 + (T/m) R_WB e3 - (1/m) diag(Ax, Ay, Az) (v_W - wind_W) + R_WB f_aero / m   eq. (10), (21)
//   eta_dot = W_eta^{-1} w_B                                              eq. (4)
//   I w_B_dot = tau_B + tau_aero - w_B x (I w_B) - w_B x h_B,  h_B = I_M sum_i s_i w_i e3   eq. (11)
// with h_B the rotors' angular momentum in the body frame (spins s_i from rotors.hpp). The sign of
// the gyroscopic term follows from that spin convention and differs from the printed eq. (11);
// see docs/errata.md (E2). Beyond the paper, all 0 by default: the rotor layout, a full inertia
// tensor, a constant wind and RotorPy's aerodynamics (f_aero, tau_aero: aerodynamics.hpp).
#include <array>
#include <sstream>
#include <stdexcept>

#include "../params.hpp"
#include "../rotation.hpp"
#include "../rotors.hpp"
#include "../state.hpp"
#include "aerodynamics.hpp"
#include "ground.hpp"
#include "rigid_body.hpp"

namespace quadcopter {

template <class Scalar_>
class NewtonEuler {
 public:
  using Scalar = Scalar_;
  using State = StateVector<Scalar>;
  using Input = RotorSpeeds<Scalar>;  // rotor speeds w_1..w_4 [rad/s]
  static constexpr int kStates = kStateSize;
  static constexpr int kInputs = kInputSize;
  static constexpr std::array<const char*, kStates> kStateNames = ::quadcopter::kStateNames;

  /// Validates the parameters (std::invalid_argument on a non-physical value).
  explicit NewtonEuler(const Params<Scalar>& params = Params<Scalar>{})
      : p_(params),
        aero_(has_aerodynamics(params)),
        full_inertia_(has_inertia_products(params)),
        ground_effect_(has_ground_effect(params)),
        ground_contact_(has_ground_contact(params)) {
    p_.validate();
  }

  const Params<Scalar>& params() const noexcept { return p_; }

  /// The same model in another scalar type (for AutoDiff Jacobians, float, batched lanes).
  template <class T>
  NewtonEuler<T> cast() const {
    return NewtonEuler<T>(p_.template cast<T>());
  }

  /// State derivative x_dot = f(x, omega). Allocation-free; branch-free but for the terms the
  /// parameters switch off (decided at construction); singular where cos(theta) = 0, which
  /// callers check at the API boundary (is_euler_singular).
  template <class DX, class DU>
  State derivative(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& omega) const noexcept {
    return derivative(x, omega, wind_W(p_));
  }

  /// The same in the wind `wind_W` [m/s] (world frame) instead of the parameters' constant one: the
  /// drag and the aerodynamics act on the airspeed v_W - wind_W. WithWind (models/with_wind.hpp)
  /// calls it with a time-varying wind.
  template <class DX, class DU>
  State derivative(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& omega,
                   const Vector3<Scalar>& wind_W) const noexcept {
    const Wrench<Scalar> u = wrench_of(x, omega);
    return rhs(x, u, rotor_spin_sum(p_, omega), &omega, wind_W);
  }

  /// The same right-hand side driven directly by thrust and body torques; `spin_sum` is
  /// sum_i s_i w_i [rad/s] for the gyroscopic term (0 when the rotor speeds are unknown). Of the
  /// aerodynamics only the parasitic drag acts (the rotor terms need each rotor's speed).
  template <class DX>
  State derivative_from_wrench(const Eigen::MatrixBase<DX>& x, const Wrench<Scalar>& u,
                               const Scalar& spin_sum) const noexcept {
    return rhs(x, u, spin_sum, static_cast<const Input*>(nullptr), wind_W(p_));
  }

 private:
  // The rotors' wrench, in ground effect when it is on (the third row of R_WB, eq. 3, gives the hubs' heights).
  template <class DX, class DU>
  Wrench<Scalar> wrench_of(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& omega) const noexcept {
    if (!ground_effect_) return rotor_wrench(p_, omega);
    const EulerTrig<Scalar> c(x.template segment<3>(idx::euler));
    return rotor_wrench_in_ground_effect(p_, omega, Scalar(x[idx::z]), -c.sth, c.cth * c.sphi, c.cth * c.cphi);
  }

  template <class DX, class OM>
  State rhs(const Eigen::MatrixBase<DX>& x, const Wrench<Scalar>& u, const Scalar& spin_sum, const OM* omega,
            const Vector3<Scalar>& wind) const noexcept {
    const EulerTrig<Scalar> c(x.template segment<3>(idx::euler));
    const Scalar vx = x[idx::vx], vy = x[idx::vy], vz = x[idx::vz];
    const Scalar p = x[idx::p], q = x[idx::q], r = x[idx::r];
    // eq. (10) + (21) (rigid_body.hpp): thrust along z_B^W, the third column of R_WB (eq. 3).
    auto a_W = translational_acceleration(
        p_, u.thrust, c.cpsi * c.sth * c.cphi + c.spsi * c.sphi, c.spsi * c.sth * c.cphi - c.cpsi * c.sphi,
        c.cth * c.cphi, vx, vy, vz, wind);
    Vector3<Scalar> tau_B = u.tau_B;
    if (aero_) {
      const AeroLoads<Scalar> a = aerodynamic_loads(p_, rotation_WB(c), Vector3<Scalar>(vx, vy, vz),
                                                    Vector3<Scalar>(p, q, r), omega, wind);
      a_W.x += a.a_W[0];
      a_W.y += a.a_W[1];
      a_W.z += a.a_W[2];
      tau_B += a.tau_B;
    }
    if (ground_contact_) {
      const auto g = ground_contact_acceleration(p_, Scalar(x[idx::z]), vx, vy, vz);
      a_W.x += g.x;
      a_W.y += g.y;
      a_W.z += g.z;
    }
    const Scalar ax = a_W.x, ay = a_W.y, az = a_W.z;

    // eq. (4): eta_dot = W_eta^{-1} w_B.
    const Scalar s = c.sphi * q + c.cphi * r;  // shared by the first and last rows
    const Scalar phid = p + s * c.sth / c.cth;
    const Scalar thetad = c.cphi * q - c.sphi * r;
    const Scalar psid = s / c.cth;

    // eq. (11), body frame (rigid_body.hpp): Euler's equation with the gyroscopic term.
    const auto wd_B = body_rate_derivative(p_, p, q, r, tau_B, spin_sum, full_inertia_);
    const Scalar pd = wd_B.x, qd = wd_B.y, rd = wd_B.z;

    // Written in aligned pairs: element-wise stores defeat store-to-load forwarding into the
    // integrator's vector loads (measured: 56 -> 43 ns per derivative, benchmarks/README.md).
    using Pair = Eigen::Matrix<Scalar, 2, 1>;
    State xd;
    xd.template segment<2>(0) = Pair(vx, vy);
    xd.template segment<2>(2) = Pair(vz, ax);
    xd.template segment<2>(4) = Pair(ay, az);
    xd.template segment<2>(6) = Pair(phid, thetad);
    xd.template segment<2>(8) = Pair(psid, pd);
    xd.template segment<2>(10) = Pair(qd, rd);
    return xd;
  }

 public:
  /// Signed distance from the ZYX singularity, cos(theta): the attitude is undefined where it is 0,
  /// and a sign change between two states means a step went across it.
  static double singularity_measure(const State& x) noexcept {
    using std::cos;
    return cos(value_of(x[idx::theta]));
  }
  static constexpr const char* kSingularityName = "pitch reached the ZYX Euler singularity (theta = +-90 deg)";

  /// Hover equilibrium at position xi: every rate zero, attitude level, yaw psi.
  State hover_state(const Vector3<Scalar>& xi = Vector3<Scalar>::Zero(), const Scalar& psi = Scalar(0)) const {
    State x = State::Zero();
    x.template segment<3>(idx::position) = xi;
    x[idx::psi] = psi;
    return x;
  }
  /// Rotor speeds that hold hover: all equal to sqrt(m g / 4 k).
  Input hover_input() const { return Input::Constant(hover_speed(p_)); }

 private:
  Params<Scalar> p_;
  bool aero_;          // some aerodynamic coefficient is non-zero (aerodynamics.hpp)
  bool full_inertia_;  // some product of inertia is non-zero
  bool ground_effect_;   // rotor_radius > 0: Cheeseman-Bennett ground effect (ground.hpp)
  bool ground_contact_;  // ground_stiffness > 0: the ground plane (ground.hpp)
};

}  // namespace quadcopter
