#pragma once
// The model concept: what the engine asks of a model type, written down in one place, with
// detection traits for the entry points' static_asserts and for `if constexpr` on optional parts.
//
// REQUIRED (is_model_v<M>) -- enough for euler_step, rk4_step, rk4_step_closed_loop, dp5_step,
// Rk45 and simulate() with every method:
//   using Scalar = ...;          the scalar type (double, float, AutoDiffScalar, batch::Lanes, ...)
//   using State = ...;           an Eigen column vector of kStates Scalars (Eigen::Matrix<Scalar, kStates, 1>)
//   using Input = ...;           an Eigen column vector of kInputs Scalars
//   static constexpr int kStates, kInputs;   > 0
//   State derivative(const State& x, const Input& u) const;   x_dot = f(x, u): pure, no state
//     or, for a time-varying model (is_time_varying_v<M>: WithWind, models/with_wind.hpp),
//   State derivative(double t, const State& x, const Input& u) const;   x_dot = f(t, x, u), as pure
//     (every integrator evaluates either through detail::rhs; t is a double in every scalar type)
// (the quadrotor models take any Eigen expressions, template <class DX, class DU>, and are
// noexcept; the integrators' hot paths are noexcept and assume the derivative does not throw).
// simulate() returns Trajectory<Scalar, kStates, kInputs>: one row per sample, kStates (kInputs)
// columns; the 12-state models get Trajectory<Scalar>, as before.
//
// OPTIONAL -- used only where present; a model without them plugs in without faking them:
//   static double singularity_measure(const State& x) noexcept;
//   static constexpr const char* kSingularityName;                   (has_singularity_v<M>)
//       (read through the model, model.singularity_measure(x): members of the instance qualify too,
//       as they do for kStateNames in simulate(): the bindings' type-erased models)
//       A signed distance from a singularity of the state's parametrisation (the Euler models:
//       cos(theta)). simulate() refuses an x0 with |measure| <= kEulerSingularityCos and stops a
//       run with Status::euler_singularity where that holds or the measure changes sign over a
//       step, naming kSingularityName. Without it simulate() checks finiteness only.
//       The Python bindings' state checks use it where present (src/bindings/common.hpp, to_state).
//   params().omega_max                                                (has_rotor_limit_v<M>)
//       The rotor-speed limit [rad/s] (Params<Scalar>, params.hpp). simulate() then checks every
//       applied input u_i in [0, omega_max] (Status::infeasible_input). Without it the input is
//       not range-checked (it need not be rotor speeds). A model that saturates its input itself
//       (static constexpr bool kSaturatesInput = true: WithMotors, models/motors.hpp, whose input
//       is a command the motors clamp) has no such check either. params() is also needed by
//       design_hover_lqr (control/lqr.hpp), batch::rollout (per-lane Params) and the bindings.
//   template <class T> M<T> cast() const;                             (has_cast_v<M, T>)
//       The same model in scalar T. With T = Eigen::AutoDiffScalar (is_differentiable_v<M>) it
//       is required by linearize, state_jacobian, linearize_squared_inputs and by the CVODE
//       methods' exact Newton matrix (Jacobian::exact, the default; a model without it runs
//       CVODE with Jacobian::finite_difference and gets std::invalid_argument for exact).
//       The float / Lanes casts serve the bindings and the batch engine.
//   Input hover_input() const;                                        (has_hover_input_v<M>)
//       Rotor speeds that hold hover: design_hover_lqr, the scenarios, the bindings.
//   State hover_state(...) const;   NewtonEuler, NewtonEulerInWindField and NewtonEulerQuaternion (their bindings).
//   static constexpr std::array<const char*, kStates> kStateNames;    (has_state_names_v<M>)
//       The name of every state component, in order: simulate()'s messages, the bindings'
//       STATE_NAMES, Trajectory column names and CSV headers, Event.crossing by name. The
//       12-state models use state.hpp's kStateNames (x y z vx vy vz phi theta psi p q r, also for
//       EulerLagrange and TangPhelps, whose last three are not body rates); NewtonEulerQuaternion
//       x y z vx vy vz qw qx qy qz p q r. Without it messages say "x[i]".
//   void validate_state(const State& x) const;                        (has_validate_state_v<M>)
//       Throws std::invalid_argument with a clear message for a state the model refuses (e.g. a
//       non-unit quaternion). simulate() calls it on x0 (validate_initial_state), the bindings on
//       every state they convert (to_state). Not called inside a run (check_state is).
//   void normalize_state(State& x) const noexcept;                    (has_normalize_state_v<M>)
//       The projection onto the model's state manifold (the quaternion's unit sphere). The
//       integrators' policy (docs/quaternion.md): simulate()'s euler / rk4 loops project after
//       every step, Rk45 after every accepted step (its FSAL stage is kept), and the
//       variable-step driver projects every recorded sample, event state and restart state
//       (CVODE owns its state between restarts: the model's derivative must keep the manifold
//       attracting itself). rk4_step / euler_step themselves never project.
//   static constexpr bool kSaturatesInput = true;                    (saturates_input_v<M>)
//       The input is a command the model saturates itself (WithMotors, models/motors.hpp): any
//       finite input is valid, so simulate() does not range-check it (see params() above).
//   bool plain() const noexcept;  View plain_view() const noexcept;   (has_plain_view_v<M>)
//   using PlainViewOwner = M;
//       A compile-time fast path. plain() is true when every term the parameters may switch on
//       is off (RigidBodyModel: aerodynamics, inertia products, ground effect and contact), and
//       plain_view() is then a model of the same State and Input whose derivative leaves those
//       terms out at compile time: the same law, the same bits (both paths are the same source
//       expressions; a build that contracts to FMA might fuse them differently). The view
//       refers to the model and is valid only when plain(). It belongs to the class naming itself
//       PlainViewOwner, not to classes deriving from it (they may change the law). rk4_step /
//       euler_step test plain() once per step and run the whole step on the view
//       (integrate/fixed_step.hpp), so the optimiser sees one straight-line derivative per stage
//       instead of four run-time branches in each (benchmarks/README.md, "One drone at
//       hand-written speed").
//
#include <array>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "../dual.hpp"
#include "../scalar.hpp"


namespace quadcopter {

namespace concept_detail {

// An Eigen column vector of N values of scalar S (false, not an error, for anything else).
template <class V, class S, int N, class = void>
struct is_vector_of : std::false_type {};
template <class V, class S, int N>
struct is_vector_of<V, S, N, std::void_t<typename V::Scalar, decltype(V::RowsAtCompileTime), decltype(V::ColsAtCompileTime)>>
    : std::bool_constant<std::is_same_v<typename V::Scalar, S> && V::RowsAtCompileTime == N &&
                         V::ColsAtCompileTime == 1> {};

// Scalar, State, Input, kStates, kInputs (compile-time constants > 0), State and Input vectors.
template <class M, class = void>
struct has_types : std::false_type {};
template <class M>
struct has_types<M, std::void_t<typename M::Scalar, typename M::State, typename M::Input,
                                std::integral_constant<int, M::kStates>, std::integral_constant<int, M::kInputs>>>
    : std::bool_constant<(M::kStates > 0) && (M::kInputs > 0) &&
                         is_vector_of<typename M::State, typename M::Scalar, M::kStates>::value &&
                         is_vector_of<typename M::Input, typename M::Scalar, M::kInputs>::value> {};

// A const derivative(x, u) whose result converts to State.
template <class M>
using derivative_t = decltype(std::declval<const M&>().derivative(std::declval<const typename M::State&>(),
                                                                  std::declval<const typename M::Input&>()));
template <class M, class = void>
struct has_derivative : std::false_type {};
template <class M>
struct has_derivative<M, std::void_t<derivative_t<M>>> : std::is_convertible<derivative_t<M>, typename M::State> {};

// A const derivative(t, x, u) whose result converts to State (a time-varying model, e.g. WithWind).
template <class M>
using time_derivative_t = decltype(std::declval<const M&>().derivative(
    0.0, std::declval<const typename M::State&>(), std::declval<const typename M::Input&>()));
template <class M, class = void>
struct has_time_derivative_impl : std::false_type {};
template <class M>
struct has_time_derivative_impl<M, std::void_t<time_derivative_t<M>>>
    : std::is_convertible<time_derivative_t<M>, typename M::State> {};

// Read through an instance, so that static members (the models) and members (a type-erased model
// whose singularity is a value: src/bindings/sim/erased_model.hpp) both qualify.
template <class M>
using singularity_measure_t =
    decltype(std::declval<const M&>().singularity_measure(std::declval<const typename M::State&>()));
template <class M, class = void>
struct has_singularity : std::false_type {};
template <class M>
struct has_singularity<M, std::void_t<singularity_measure_t<M>, decltype(std::declval<const M&>().kSingularityName)>>
    : std::bool_constant<std::is_convertible_v<singularity_measure_t<M>, double> &&
                         std::is_convertible_v<decltype(std::declval<const M&>().kSingularityName), const char*>> {};

template <class M, class = void>
struct has_plain_view : std::false_type {};
// Only the class that defines the view (PlainViewOwner): a class deriving from it may have changed
// the law, and its own derivative then stands.
template <class M>
struct has_plain_view<M, std::void_t<decltype(std::declval<const M&>().plain_view()),
                                     decltype(bool(std::declval<const M&>().plain())), typename M::PlainViewOwner>>
    : std::is_same<typename M::PlainViewOwner, M> {};

template <class M, class = void>
struct saturates_input : std::false_type {};
template <class M>
struct saturates_input<M, std::void_t<decltype(M::kSaturatesInput)>> : std::bool_constant<M::kSaturatesInput> {};

template <class M, class = void>
struct has_state_names : std::false_type {};
template <class M>
struct has_state_names<M, std::void_t<decltype(M::kStateNames)>>
    : std::is_same<std::remove_cv_t<decltype(M::kStateNames)>, std::array<const char*, M::kStates>> {};

template <class M, class = void>
struct has_validate_state : std::false_type {};
template <class M>
struct has_validate_state<
    M, std::void_t<decltype(std::declval<const M&>().validate_state(std::declval<const typename M::State&>()))>>
    : std::true_type {};

template <class M, class = void>
struct has_normalize_state : std::false_type {};
template <class M>
struct has_normalize_state<
    M, std::void_t<decltype(std::declval<const M&>().normalize_state(std::declval<typename M::State&>()))>>
    : std::bool_constant<noexcept(std::declval<const M&>().normalize_state(std::declval<typename M::State&>()))> {};

template <class M, class = void>
struct has_rotor_limit : std::false_type {};
template <class M>
struct has_rotor_limit<M, std::void_t<decltype(value_of(std::declval<const M&>().params().omega_max))>>
    : std::bool_constant<!saturates_input<M>::value> {};

template <class M, class T>
using cast_t = decltype(std::declval<const M&>().template cast<T>());

template <class M, class = void>
struct has_hover_input : std::false_type {};
template <class M>
struct has_hover_input<M, std::void_t<decltype(std::declval<const M&>().hover_input())>>
    : std::is_convertible<decltype(std::declval<const M&>().hover_input()), typename M::Input> {};

}  // namespace concept_detail

/// M is time-varying: its derivative is derivative(t, x, u) (t [s], a double in every scalar type),
/// not derivative(x, u): a model that reads a function of time (WithWind, models/with_wind.hpp).
template <class M>
inline constexpr bool is_time_varying_v = std::conjunction_v<concept_detail::has_types<M>,
                                                             concept_detail::has_time_derivative_impl<M>>;

/// M is a model: Scalar, State, Input, kStates, kInputs and a const derivative(x, u) or, for a
/// time-varying model, derivative(t, x, u) (see above).
template <class M>
inline constexpr bool is_model_v =
    std::conjunction_v<concept_detail::has_types<M>,
                       std::disjunction<concept_detail::has_derivative<M>, concept_detail::has_time_derivative_impl<M>>>;

namespace detail {
/// f(t, x, u): derivative(t, x, u) of a time-varying model or system, else derivative(x, u). The
/// one place every integrator evaluates a right-hand side through. Forced inline: a forwarder around
/// a large derivative is otherwise kept as a call, and the batch engine's RK4 stages pay for it
/// (measured: 7 % more instructions per drone-step).
template <class M, class X, class U>
QUADCOPTER_ALWAYS_INLINE typename M::State rhs(const M& model, double t, const X& x, const U& u) noexcept {
  if constexpr (concept_detail::has_time_derivative_impl<M>::value) return model.derivative(t, x, u);
  else return model.derivative(x, u);
}
}  // namespace detail

/// M offers a compile-time fast path: plain() and plain_view() (see above).
template <class M>
inline constexpr bool has_plain_view_v = concept_detail::has_plain_view<M>::value;

/// M has an attitude (parametrisation) singularity: static singularity_measure(x) and kSingularityName.
template <class M>
inline constexpr bool has_singularity_v =
    std::conjunction_v<concept_detail::has_types<M>, concept_detail::has_singularity<M>>;

/// M saturates its input itself (kSaturatesInput): any finite input is valid (WithMotors).
template <class M>
inline constexpr bool saturates_input_v = concept_detail::saturates_input<M>::value;

/// M has a command map (WithMotors, models/motors.hpp, and WithWind of it): commands_normalised(),
/// whether its input is a normalised command, and command_for_speeds(w), the input that commands
/// the rotor speeds w.
template <class M, class = void>
inline constexpr bool has_command_map_v = false;
template <class M>
inline constexpr bool has_command_map_v<M, std::void_t<decltype(std::declval<const M&>().commands_normalised())>> = true;

/// M reads its attitude through an attitude policy (typename M::AttitudePolicy: the models deriving
/// from RigidBodyModel; WithMotors and WithWind do not forward it, their base model has it): the
/// sensors' truth and the bindings' rigid-body API ask it, never the model's name.
template <class M, class = void>
inline constexpr bool has_attitude_policy_v = false;
template <class M>
inline constexpr bool has_attitude_policy_v<M, std::void_t<typename M::AttitudePolicy>> = true;

/// M names its states: static constexpr std::array<const char*, kStates> kStateNames.
template <class M>
inline constexpr bool has_state_names_v =
    std::conjunction_v<concept_detail::has_types<M>, concept_detail::has_state_names<M>>;

/// M checks a state itself: validate_state(x) const, throwing std::invalid_argument.
template <class M>
inline constexpr bool has_validate_state_v =
    std::conjunction_v<concept_detail::has_types<M>, concept_detail::has_validate_state<M>>;

/// M has a projection onto its state manifold: normalize_state(State&) const noexcept.
template <class M>
inline constexpr bool has_normalize_state_v =
    std::conjunction_v<concept_detail::has_types<M>, concept_detail::has_normalize_state<M>>;

/// M has a rotor-speed limit, params().omega_max, and does not saturate its input itself
/// (kSaturatesInput): simulate() then range-checks every input.
template <class M>
inline constexpr bool has_rotor_limit_v = concept_detail::has_rotor_limit<M>::value;

namespace concept_detail {
// cast<T>() exists and gives a model whose Scalar is T.
template <class C, class T, bool = is_model_v<C>>
struct model_on : std::false_type {};
template <class C, class T>
struct model_on<C, T, true> : std::is_same<typename C::Scalar, T> {};
template <class M, class T, class = void>
struct has_cast : std::false_type {};
template <class M, class T>
struct has_cast<M, T, std::void_t<cast_t<M, T>>> : model_on<std::decay_t<cast_t<M, T>>, T> {};

// The forward-mode scalar of linearize (d/dx, d/du; dual.hpp), which state_jacobian (d/dx) reuses.
template <class M, bool = is_model_v<M>>
struct differentiable : std::false_type {};
// Or a model that brings its exact Jacobians itself: linearization(t, x, u) const, returning
// Linearization<kStates, kInputs> (analysis/linearize.hpp; the bindings' type-erased models, whose
// Jacobian is the model's own linearize, compiled once elsewhere).
template <class M, class = void>
struct has_linearization : std::false_type {};
template <class M>
struct has_linearization<M, std::void_t<decltype(std::declval<const M&>().linearization(
                                0.0, std::declval<const typename M::State&>(), std::declval<const typename M::Input&>()))>>
    : std::true_type {};
template <class M>
struct differentiable<M, true>
    : std::bool_constant<has_cast<M, Dual<M::kStates + M::kInputs>>::value || has_linearization<M>::value> {};
}  // namespace concept_detail

/// M has cast<T>() giving the same model (a model) in scalar T.
template <class M, class T>
inline constexpr bool has_cast_v = concept_detail::has_cast<M, T>::value;

/// linearize / state_jacobian can differentiate M: a model whose cast<T>() takes it to the
/// forward-mode scalar they use (Dual, dual.hpp: fixed-size derivative vectors), or one with its own
/// linearization(t, x, u).
template <class M>
inline constexpr bool is_differentiable_v = concept_detail::differentiable<M>::value;

/// M has hover_input(): the rotor speeds that hold hover.
template <class M>
inline constexpr bool has_hover_input_v =
    std::conjunction_v<concept_detail::has_types<M>, concept_detail::has_hover_input<M>>;

}  // namespace quadcopter
