#pragma once
// The skeleton of both Newton-Euler models (issue 28), written once: NewtonEuler (ZYX Euler angles,
// newton_euler.hpp) and NewtonEulerQuaternion (a unit quaternion, newton_euler_quaternion.hpp) differ
// in their attitude alone, which each supplies as a policy type. State:
//   x = [ xi_W (3) | v_W (3) | attitude (Attitude::kSize) | w_B (3) ]
//   xi_dot    = v_W
//   v_W_dot   = -g e3 + (T/m) R_WB e3 - (1/m) diag(Ax, Ay, Az) (v_W - wind_W) + R_WB f_aero / m + f_ground / m
//                                                                                  eq. (10), (21)
//   attitude_dot = the policy's kinematics of w_B          eq. (4) for ZYX angles; docs/quaternion.md
//   I w_B_dot = tau_B + tau_aero - w_B x (I w_B) - w_B x h_B,  h_B = I_M sum_i s_i w_i e3   eq. (11), E2
// The laws are rigid_body.hpp's, the aerodynamics aerodynamics.hpp's, the ground ground.hpp's; every
// term a parameter switches off is skipped by a flag decided once at construction.
//
// The attitude policy `A` (an object: what one evaluation of the derivative shares, e.g. sin/cos):
//   using Scalar; using State;  static constexpr int kSize;  kStateNames (std::array, State's size)
//   template <class DX> explicit A(const Eigen::MatrixBase<DX>& x)   from the model's state
//   Triple<Scalar> z_B_W() const             thrust direction R_WB e3 (third column of R_WB)
//   Matrix3<Scalar> R_WB() const             body to world (the aerodynamics, when on)
//   std::array<Scalar, kSize> rates(p, q, r) const   attitude_dot for body rates w_B = (p, q, r)
//   template <class DX> static Triple<Scalar> z_W_B(x)   third row of R_WB (hub heights, ground effect)
//   static void set_level(State& x, const Scalar& psi)   a level attitude of yaw psi (hover_state)
// Each term keeps the operation order the models had before they shared this (bit-identical for
// double, float, AutoDiff and the batch lanes).
#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>

#include <Eigen/Core>

#include "../params.hpp"
#include "../rotors.hpp"
#include "../state.hpp"
#include "aerodynamics.hpp"
#include "concept.hpp"
#include "ground.hpp"
#include "rigid_body.hpp"

namespace quadcopter {

namespace rigid_body_detail {
// Model<S> -> Model<T> (cast<T>()).
template <class Model, class T>
struct rebind;
template <template <class> class Model, class S, class T>
struct rebind<Model<S>, T> {
  using type = Model<T>;
};

// x_dot stored in aligned pairs from component I on (the last one alone when the size is odd):
// element-wise stores defeat store-to-load forwarding into the integrators' vector loads
// (measured: 56 -> 43 ns per NewtonEuler derivative, benchmarks/README.md).
template <int I, class State>
QUADCOPTER_ALWAYS_INLINE void store_pairs(State&) noexcept {}
template <int I, class State, class S>
QUADCOPTER_ALWAYS_INLINE void store_pairs(State& xd, const S& a) noexcept {
  xd[I] = a;
}
template <int I, class State, class S, class... Rest>
QUADCOPTER_ALWAYS_INLINE void store_pairs(State& xd, const S& a, const S& b, const Rest&... rest) noexcept {
  xd.template segment<2>(I) = Eigen::Matrix<S, 2, 1>(a, b);
  store_pairs<I + 2>(xd, rest...);
}
}  // namespace rigid_body_detail

/// The rigid-body model of the file comment with attitude policy `Attitude`; `Model` is the model
/// class deriving from it (CRTP: cast<T>() gives Model<T>).
template <class Model, class Attitude>
class RigidBodyModel {
 public:
  using Scalar = typename Attitude::Scalar;
  using State = typename Attitude::State;
  using Input = RotorSpeeds<Scalar>;  // rotor speeds w_1..w_4 [rad/s]
  /// The attitude policy: what reads R_WB from a state (the sensors' truth) asks it.
  using AttitudePolicy = Attitude;
  static constexpr int kStates = State::RowsAtCompileTime;
  static constexpr int kInputs = kInputSize;
  static constexpr std::array<const char*, kStates> kStateNames = Attitude::kStateNames;

  const Params<Scalar>& params() const noexcept { return p_; }

  /// The same model in another scalar type (AutoDiff Jacobians, float, batched lanes).
  template <class T>
  typename rigid_body_detail::rebind<Model, T>::type cast() const {
    return typename rigid_body_detail::rebind<Model, T>::type(p_.template cast<T>());
  }

  /// State derivative x_dot = f(x, omega). Allocation-free; branch-free but for the terms the
  /// parameters switch off (decided at construction; in float and double one test, then the plain
  /// view's straight-line law when they are all off). Where the attitude is singular (NewtonEuler:
  /// cos(theta) = 0) callers check at the API boundary (the model's singularity_measure).
  template <class DX, class DU>
  State derivative(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& omega) const noexcept {
    if constexpr (std::is_floating_point_v<Scalar>) {
      if (plain()) return plain_view().derivative(x, omega);
    }
    return derivative(x, omega, wind_W(p_));
  }

  /// The same in the wind `wind_W` [m/s] (world frame) instead of the parameters' constant one: the
  /// drag and the aerodynamics act on the airspeed v_W - wind_W. WithWind (models/with_wind.hpp)
  /// calls it with a time-varying wind.
  template <class DX, class DU>
  State derivative(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& omega,
                   const Vector3<Scalar>& wind_W) const noexcept {
    const Wrench<Scalar> u = wrench_of(x, omega);
    return rhs<true>(x, u, rotor_spin_sum(p_, omega), &omega, wind_W);
  }

  /// The same right-hand side driven directly by thrust and body torques; `spin_sum` is
  /// sum_i s_i w_i [rad/s] for the gyroscopic term (0 when the rotor speeds are unknown). Of the
  /// aerodynamics only the parasitic drag acts (the rotor terms need each rotor's speed).
  template <class DX>
  State derivative_from_wrench(const Eigen::MatrixBase<DX>& x, const Wrench<Scalar>& u,
                               const Scalar& spin_sum) const noexcept {
    return rhs<true>(x, u, spin_sum, static_cast<const Input*>(nullptr), wind_W(p_));
  }

  /// The same model with the optional terms (aerodynamics, inertia products, ground effect and
  /// contact) left out at compile time: what derivative, rk4_step and euler_step run when plain()
  /// holds (models/concept.hpp, plain_view). It refers to this model, and leaves those terms out
  /// whatever the parameters say: only valid when plain(). Offered for float and double only: the
  /// batch lanes gained nothing from it (measured at AVX2) and their kernels would compile every
  /// step twice; AutoDiff evaluations are not latency-bound.
  class PlainView {
   public:
    using Scalar = RigidBodyModel::Scalar;
    using State = RigidBodyModel::State;
    using Input = RigidBodyModel::Input;
    static constexpr int kStates = RigidBodyModel::kStates;
    static constexpr int kInputs = RigidBodyModel::kInputs;
    explicit PlainView(const RigidBodyModel& model) noexcept : m_(model) {}
    template <class DX, class DU>
    QUADCOPTER_ALWAYS_INLINE State derivative(const Eigen::MatrixBase<DX>& x,
                                              const Eigen::MatrixBase<DU>& omega) const noexcept {
      return m_.template rhs<false>(x, rotor_wrench(m_.p_, omega), rotor_spin_sum(m_.p_, omega), &omega,
                                    wind_W(m_.p_));
    }

   private:
    const RigidBodyModel& m_;
  };
  /// The model whose plain view this is: a class deriving from Model (which might change the law)
  /// does not get the integrators' fast path (concept.hpp, has_plain_view_v).
  using PlainViewOwner = Model;
  /// Every optional term is off (the model's derivative is PlainView's).
  template <class S = Scalar, std::enable_if_t<std::is_floating_point_v<S>, int> = 0>
  bool plain() const noexcept {
    return !(aero_ || full_inertia_ || ground_effect_ || ground_contact_);
  }
  template <class S = Scalar, std::enable_if_t<std::is_floating_point_v<S>, int> = 0>
  PlainView plain_view() const noexcept {
    return PlainView(*this);
  }

  /// Hover equilibrium at position xi: every rate zero, attitude level, yaw psi (a rotation about z_W).
  State hover_state(const Vector3<Scalar>& xi = Vector3<Scalar>::Zero(), const Scalar& psi = Scalar(0)) const {
    State x = State::Zero();
    x.template segment<3>(kPosition) = xi;
    Attitude::set_level(x, psi);
    return x;
  }
  /// Rotor speeds that hold hover: all equal to sqrt(m g / 4 k).
  Input hover_input() const { return Input::Constant(hover_speed(p_)); }

 protected:
  /// Validates the parameters (std::invalid_argument on a non-physical value).
  explicit RigidBodyModel(const Params<Scalar>& params)
      : p_(params),
        aero_(has_aerodynamics(params)),
        full_inertia_(has_inertia_products(params)),
        ground_effect_(has_ground_effect(params)),
        ground_contact_(has_ground_contact(params)) {
    p_.validate();
  }

 private:
  // The layout of the file comment: xi_W, v_W, the attitude, w_B.
  static constexpr int kPosition = 0, kVelocity = 3, kBodyRates = 6 + Attitude::kSize;
  static_assert(kBodyRates + 3 == kStates, "RigidBodyModel: the state is xi_W, v_W, the attitude, w_B");

  // The rotors' wrench, in ground effect when it is on (the third row of R_WB gives the hubs' heights).
  template <class DX, class DU>
  Wrench<Scalar> wrench_of(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& omega) const noexcept {
    if (!ground_effect_) return rotor_wrench(p_, omega);
    const Triple<Scalar> z_W_B = Attitude::z_W_B(x);
    return rotor_wrench_in_ground_effect(p_, omega, Scalar(x[kPosition + 2]), z_W_B.x, z_W_B.y, z_W_B.z);
  }

  // Extras = false leaves the optional terms out at compile time (PlainView); true tests their flags.
  template <bool Extras, class DX, class OM>
  QUADCOPTER_ALWAYS_INLINE State rhs(const Eigen::MatrixBase<DX>& x, const Wrench<Scalar>& u, const Scalar& spin_sum,
                                     const OM* omega, const Vector3<Scalar>& wind) const noexcept {
    const Attitude attitude(x);
    const Scalar vx = x[kVelocity], vy = x[kVelocity + 1], vz = x[kVelocity + 2];
    const Scalar p = x[kBodyRates], q = x[kBodyRates + 1], r = x[kBodyRates + 2];
    // eq. (10) + (21) (rigid_body.hpp): thrust along z_B^W, the third column of R_WB (eq. 3).
    const Triple<Scalar> z_B_W = attitude.z_B_W();
    auto a_W = translational_acceleration(p_, u.thrust, z_B_W.x, z_B_W.y, z_B_W.z, vx, vy, vz, wind);
    Vector3<Scalar> tau_B = u.tau_B;
    if (Extras && aero_) {
      const AeroLoads<Scalar> a = aerodynamic_loads(p_, attitude.R_WB(), Vector3<Scalar>(vx, vy, vz),
                                                    Vector3<Scalar>(p, q, r), omega, wind);
      a_W.x += a.a_W[0];
      a_W.y += a.a_W[1];
      a_W.z += a.a_W[2];
      tau_B += a.tau_B;
    }
    if (Extras && ground_contact_) {
      const auto g = ground_contact_acceleration(p_, Scalar(x[kPosition + 2]), vx, vy, vz);
      a_W.x += g.x;
      a_W.y += g.y;
      a_W.z += g.z;
    }
    // The attitude's kinematics (eq. 4, or the quaternion's), then eq. (11), body frame
    // (rigid_body.hpp): Euler's equation with the gyroscopic term.
    const std::array<Scalar, Attitude::kSize> attitude_d = attitude.rates(p, q, r);
    const auto wd_B = body_rate_derivative(p_, p, q, r, tau_B, spin_sum, Extras && full_inertia_);
    State xd;
    std::apply(
        [&](const auto&... ad) {
          rigid_body_detail::store_pairs<0>(xd, vx, vy, vz, a_W.x, a_W.y, a_W.z, ad..., wd_B.x, wd_B.y, wd_B.z);
        },
        attitude_d);
    return xd;
  }

  Params<Scalar> p_;
  bool aero_;            // some aerodynamic coefficient is non-zero (aerodynamics.hpp)
  bool full_inertia_;    // some product of inertia is non-zero
  bool ground_effect_;   // rotor_radius > 0: Cheeseman-Bennett ground effect (ground.hpp)
  bool ground_contact_;  // ground_stiffness > 0: the ground plane (ground.hpp)
};

}  // namespace quadcopter
