#pragma once
// Newton-Euler quadrotor model with a unit-quaternion attitude: the motion of NewtonEuler
// (the same rotor wrench, drag, gravity, Euler's equation with the gyroscopic term: rigid_body.hpp)
// without the ZYX singularity. State (13):
//   x = [ xi_W (3) | v_W (3) | q = (qw, qx, qy, qz) (4) | w_B (3) ]
// q is a unit Hamilton quaternion, scalar first, with v_W = R_WB(q) v_B (quaternion.hpp).
//   xi_dot = v_W
//   v_W_dot = -g e3 + (T/m) R_WB(q) e3 - (1/m) diag(Ax, Ay, Az) (v_W - wind_W) + R_WB f_aero / m
//   q_dot = 1/2 q (x) (0, w_B) + k_n (1 - |q|^2) q                          (docs/quaternion.md)
//   I w_B_dot = tau_B + tau_aero - w_B x (I w_B) - w_B x h_B                eq. (11), E2
// with the layout, full inertia tensor, wind and aerodynamics of NewtonEuler (aerodynamics.hpp).
// The second term of q_dot is zero on the unit sphere and makes it attracting off it
// (d/dt (1 - |q|^2) = -2 k_n |q|^2 (1 - |q|^2)): the stabilisation the CVODE methods rely on, as
// they own their state between restarts. R_WB(q) is evaluated in its homogeneous form over |q|^2,
// so the forces see the attitude q / |q| even before a projection (normalize_state).
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../params.hpp"
#include "../quaternion.hpp"
#include "../rotors.hpp"
#include "../scalar.hpp"
#include "../state.hpp"
#include "aerodynamics.hpp"
#include "ground.hpp"
#include "rigid_body.hpp"

namespace quadcopter {

/// Index of every component of the quaternion model's state: x[qidx::qw].
namespace qidx {
inline constexpr int x = 0, y = 1, z = 2;
inline constexpr int vx = 3, vy = 4, vz = 5;
inline constexpr int qw = 6, qx = 7, qy = 8, qz = 9;
inline constexpr int p = 10, q = 11, r = 12;
inline constexpr int position = 0, velocity = 3, quaternion = 6, body_rates = 10;
}  // namespace qidx

inline constexpr int kQuaternionStateSize = 13;

template <class Scalar>
using QuaternionStateVector = Eigen::Matrix<Scalar, kQuaternionStateSize, 1>;

template <class Scalar_>
class NewtonEulerQuaternion {
 public:
  using Scalar = Scalar_;
  using State = QuaternionStateVector<Scalar>;
  using Input = RotorSpeeds<Scalar>;  // rotor speeds w_1..w_4 [rad/s]
  static constexpr int kStates = kQuaternionStateSize;
  static constexpr int kInputs = kInputSize;
  static constexpr std::array<const char*, kStates> kStateNames = {
      "x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "p", "q", "r"};
  /// k_n [1/s] of the norm-stabilising term: |q|^2 - 1 decays at rate 2 k_n. Small against
  /// 1/h for any usable step (no stiffness, RK4 stable for h < 1.39 s) and large enough that
  /// CVODE's own state stays within 100 rtol of |q| = 1 over a 100 s tumble
  /// (tests/cpp/test_quaternion_cvode.cpp; measured values in docs/quaternion.md).
  static constexpr double kNormGain = 1.0;
  /// Largest | |q| - 1 | validate_state accepts (a quaternion typed to 7 digits passes).
  static constexpr double kNormTolerance = 1e-6;

  /// Validates the parameters (std::invalid_argument on a non-physical value).
  explicit NewtonEulerQuaternion(const Params<Scalar>& params = Params<Scalar>{})
      : p_(params),
        aero_(has_aerodynamics(params)),
        full_inertia_(has_inertia_products(params)),
        ground_effect_(has_ground_effect(params)),
        ground_contact_(has_ground_contact(params)) {
    p_.validate();
  }

  const Params<Scalar>& params() const noexcept { return p_; }

  /// The same model in another scalar type (AutoDiff Jacobians, float).
  template <class T>
  NewtonEulerQuaternion<T> cast() const {
    return NewtonEulerQuaternion<T>(p_.template cast<T>());
  }

  /// State derivative x_dot = f(x, omega). Allocation-free; branch-free but for the terms the
  /// parameters switch off (decided at construction); defined for every non-zero quaternion (no
  /// attitude singularity).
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
  // The rotors' wrench, in ground effect when it is on (the third row of R_WB(q) gives the hubs' heights).
  template <class DX, class DU>
  Wrench<Scalar> wrench_of(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& omega) const noexcept {
    if (!ground_effect_) return rotor_wrench(p_, omega);
    const Scalar qw = x[qidx::qw], qx = x[qidx::qx], qy = x[qidx::qy], qz = x[qidx::qz];
    const Scalar two = Scalar(2) / (qw * qw + qx * qx + qy * qy + qz * qz);
    return rotor_wrench_in_ground_effect(p_, omega, Scalar(x[qidx::z]), two * (qx * qz - qw * qy),
                                         two * (qy * qz + qw * qx), Scalar(0.5) * two * (qw * qw - qx * qx - qy * qy + qz * qz));
  }

  template <class DX, class OM>
  State rhs(const Eigen::MatrixBase<DX>& x, const Wrench<Scalar>& u, const Scalar& spin_sum, const OM* omega,
            const Vector3<Scalar>& wind) const noexcept {
    const Scalar qw = x[qidx::qw], qx = x[qidx::qx], qy = x[qidx::qy], qz = x[qidx::qz];
    const Scalar p = x[qidx::p], q = x[qidx::q], r = x[qidx::r];
    const Scalar n2 = qw * qw + qx * qx + qy * qy + qz * qz;
    // Thrust direction z_B^W = R_WB(q) e3 (third column, homogeneous form over |q|^2).
    const Scalar inv = Scalar(1) / n2;
    const Scalar zx = Scalar(2) * (qx * qz + qw * qy) * inv, zy = Scalar(2) * (qy * qz - qw * qx) * inv;
    const Scalar zz = (qw * qw - qx * qx - qy * qy + qz * qz) * inv;
    const Scalar vx = x[qidx::vx], vy = x[qidx::vy], vz = x[qidx::vz];
    auto a_W = translational_acceleration(p_, u.thrust, zx, zy, zz, vx, vy, vz, wind);
    Vector3<Scalar> tau_B = u.tau_B;
    if (aero_) {
      const AeroLoads<Scalar> a =
          aerodynamic_loads(p_, quaternion_rotation_WB(Quaternion<Scalar>(qw, qx, qy, qz)),
                            Vector3<Scalar>(vx, vy, vz), Vector3<Scalar>(p, q, r), omega, wind);
      a_W.x += a.a_W[0];
      a_W.y += a.a_W[1];
      a_W.z += a.a_W[2];
      tau_B += a.tau_B;
    }
    if (ground_contact_) {
      const auto g = ground_contact_acceleration(p_, Scalar(x[qidx::z]), vx, vy, vz);
      a_W.x += g.x;
      a_W.y += g.y;
      a_W.z += g.z;
    }
    // q_dot = 1/2 q (x) (0, w_B) (body rates: right multiplication) + k_n (1 - |q|^2) q.
    const Scalar kn = Scalar(kNormGain) * (Scalar(1) - n2), h(0.5);
    const Scalar qwd = h * (-qx * p - qy * q - qz * r) + kn * qw;
    const Scalar qxd = h * (qw * p + qy * r - qz * q) + kn * qx;
    const Scalar qyd = h * (qw * q + qz * p - qx * r) + kn * qy;
    const Scalar qzd = h * (qw * r + qx * q - qy * p) + kn * qz;
    const auto wd_B = body_rate_derivative(p_, p, q, r, tau_B, spin_sum, full_inertia_);

    // Aligned pairs, as NewtonEuler (store-to-load forwarding into the integrators' loads).
    using Pair = Eigen::Matrix<Scalar, 2, 1>;
    State xd;
    xd.template segment<2>(0) = Pair(vx, vy);
    xd.template segment<2>(2) = Pair(vz, a_W.x);
    xd.template segment<2>(4) = Pair(a_W.y, a_W.z);
    xd.template segment<2>(6) = Pair(qwd, qxd);
    xd.template segment<2>(8) = Pair(qyd, qzd);
    xd.template segment<2>(10) = Pair(wd_B.x, wd_B.y);
    xd[12] = wd_B.z;
    return xd;
  }

 public:
  /// Throws std::invalid_argument for a non-finite state or a quaternion whose norm differs from 1
  /// by more than kNormTolerance (the zero quaternion included); the message says which.
  void validate_state(const State& x) const { check_state_vector(x); }
  /// The same check without a model (the conversions' bindings use it).
  static void check_state_vector(const State& x) {
    for (int i = 0; i < kStates; ++i)
      if (!std::isfinite(static_cast<double>(value_of(x[i])))) {
        std::ostringstream os;
        os << "state component " << kStateNames[static_cast<std::size_t>(i)] << " = "
           << static_cast<double>(value_of(x[i])) << " is not finite";
        throw std::invalid_argument(os.str());
      }
    double n2 = 0.0;
    for (int i = qidx::qw; i <= qidx::qz; ++i) n2 += static_cast<double>(value_of(x[i])) * static_cast<double>(value_of(x[i]));
    const double n = std::sqrt(n2);
    if (!(std::abs(n - 1.0) <= kNormTolerance)) {
      std::ostringstream os;
      os.precision(17);
      os << "the attitude quaternion (qw, qx, qy, qz) = (" << static_cast<double>(value_of(x[qidx::qw])) << ", "
         << static_cast<double>(value_of(x[qidx::qx])) << ", " << static_cast<double>(value_of(x[qidx::qy])) << ", "
         << static_cast<double>(value_of(x[qidx::qz])) << ") has norm " << n << (n == 0.0 ? " (no attitude)" : "")
         << "; it must be a unit quaternion (| |q| - 1 | <= " << kNormTolerance << "): divide it by its norm";
      throw std::invalid_argument(os.str());
    }
  }

  /// Projects the quaternion onto the unit sphere, q <- q / |q| (a zero or non-finite q is left
  /// as it is: check_state stops a run on a non-finite state). Branch-free (if_less), so that on
  /// the batch lanes every drone decides for itself.
  void normalize_state(State& x) const noexcept {
    using std::sqrt;
    const Scalar n = sqrt(x.template segment<4>(qidx::quaternion).squaredNorm());
    const Scalar one(1), inf(std::numeric_limits<double>::infinity());
    x.template segment<4>(qidx::quaternion) /= if_less(Scalar(0), n, if_less(n, inf, n, one), one);
  }

  /// Hover equilibrium at position xi: every rate zero, attitude level, yaw psi (a rotation about z_W).
  State hover_state(const Vector3<Scalar>& xi = Vector3<Scalar>::Zero(), const Scalar& psi = Scalar(0)) const {
    using std::cos;
    using std::sin;
    State x = State::Zero();
    x.template segment<3>(qidx::position) = xi;
    x[qidx::qw] = cos(psi / Scalar(2));
    x[qidx::qz] = sin(psi / Scalar(2));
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

/// NewtonEuler's state (ZYX Euler angles) -> NewtonEulerQuaternion's: the same position, velocity
/// and body rates, q = euler_to_quaternion(eta) (same R_WB).
template <class Derived>
QuaternionStateVector<typename Derived::Scalar> euler_to_quaternion_state(const Eigen::MatrixBase<Derived>& x12) noexcept {
  using S = typename Derived::Scalar;
  QuaternionStateVector<S> x;
  x.template segment<6>(0) = x12.template segment<6>(0);
  x.template segment<4>(qidx::quaternion) = euler_to_quaternion(Vector3<S>(x12.template segment<3>(idx::euler)));
  x.template segment<3>(qidx::body_rates) = x12.template segment<3>(idx::body_rates);
  return x;
}

/// NewtonEulerQuaternion's state -> NewtonEuler's: eta = quaternion_to_euler(q) (any non-zero q;
/// q and -q give the same state). At theta = +-90 deg the result is on NewtonEuler's singularity.
template <class Derived>
StateVector<typename Derived::Scalar> quaternion_to_euler_state(const Eigen::MatrixBase<Derived>& x13) noexcept {
  using S = typename Derived::Scalar;
  StateVector<S> x;
  x.template segment<6>(0) = x13.template segment<6>(0);
  x.template segment<3>(idx::euler) = quaternion_to_euler(Quaternion<S>(x13.template segment<4>(qidx::quaternion)));
  x.template segment<3>(idx::body_rates) = x13.template segment<3>(qidx::body_rates);
  return x;
}

}  // namespace quadcopter
