#pragma once
// What the variable-step solvers (Rk45, CvodeIntegrator) integrate: a model (models/concept.hpp),
// x_dot = f(x, u) with u held between restarts, or more generally a *system* that also sees the
// time, x_dot = f(t, x, u). simulate() hands them the second kind for a closed loop evaluated
// inside the right-hand side (sim/closed_loop.hpp: f(t, x, .) = model(x, input(t, x))).
//
// A system has the model's types (Scalar, State, Input, kStates, kInputs) and
//   State derivative(double t, const State& x, const Input& u) const;     instead of derivative(x, u)
// and optionally
//   bool jacobian(double t, const State& x, const Input& u, Eigen::Matrix<double, N, N>& A) const;
//       its own df/dx for CVODE's Newton matrix (false: not available at this point);
//   void normalize_state(State& x) const noexcept;
//       the projection onto the state manifold (models/concept.hpp): Rk45 applies it to every
//       accepted step;
//   bool failed() const;
//       true once an evaluation failed for a reason of its own (an input that threw or was
//       infeasible): the solvers then stop at once instead of retrying with smaller steps.
#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "../models/concept.hpp"

namespace quadcopter {
namespace detail {

template <class Sys>
using has_time_derivative = concept_detail::has_time_derivative_impl<Sys>;

template <class Sys, class = void>
struct has_own_jacobian : std::false_type {};
template <class Sys>
struct has_own_jacobian<
    Sys, std::void_t<decltype(std::declval<const Sys&>().jacobian(
             0.0, std::declval<const typename Sys::State&>(), std::declval<const typename Sys::Input&>(),
             std::declval<Eigen::Matrix<double, Sys::kStates, Sys::kStates>&>()))>> : std::true_type {};

template <class Sys, class = void>
struct has_failure_flag : std::false_type {};
template <class Sys>
struct has_failure_flag<Sys, std::void_t<decltype(bool(std::declval<const Sys&>().failed()))>> : std::true_type {};

template <class Sys, class = void>
struct has_projection : std::false_type {};
template <class Sys>
struct has_projection<Sys, std::void_t<decltype(std::declval<const Sys&>().normalize_state(
                               std::declval<typename Sys::State&>()))>> : std::true_type {};

/// Projects x onto the system's state manifold, if it has one (normalize_state).
template <class Sys>
void project(const Sys& sys, typename Sys::State& x) noexcept {
  if constexpr (has_projection<Sys>::value) sys.normalize_state(x);
  else static_cast<void>(sys), static_cast<void>(x);
}

// rhs(sys, t, x, u): models/concept.hpp (a system is called as a time-varying model is).

/// True when the system says its last evaluation failed (never for a plain model).
template <class Sys>
bool rhs_failed(const Sys& sys) noexcept {
  if constexpr (has_failure_flag<Sys>::value) return sys.failed();
  else return false;
}

}  // namespace detail
}  // namespace quadcopter
