#pragma once
// Fixed-step explicit integrators, templated on any model (models/concept.hpp: State, Input,
// Scalar and a const derivative(x, u), or derivative(t, x, u) for a time-varying one, which needs
// the overloads that take the time). The input is held constant over the step (zero-order
// hold). Stages are fixed-size Eigen vectors on the stack: no allocation, no type erasure.
// Each step runs on the model's plain view when it has one and plain() holds (concept.hpp), and is
// forced inline, as a hand-written loop would be: the stages then stay in registers.
#include <type_traits>

#include "../models/concept.hpp"

namespace quadcopter {

namespace detail {
/// The times of rk4's stages from t (hd: the step in time): the midpoint (stages 2 and 3) and the end.
/// One definition: the batch's StepWinds (batch/lane_winds.hpp) reads its winds at the same times.
QUADCOPTER_ALWAYS_INLINE double rk4_mid_time(double t, double hd) noexcept { return t + 0.5 * hd; }
QUADCOPTER_ALWAYS_INLINE double rk4_end_time(double t, double hd) noexcept { return t + hd; }

// One step of each method on `model` (the model itself or its plain view).
template <class M>
QUADCOPTER_ALWAYS_INLINE typename M::State euler(const M& model, double t, const typename M::State& x,
                                                 const typename M::Input& u, const typename M::Scalar& h) noexcept {
  return x + h * rhs(model, t, x, u);
}
template <class M>
QUADCOPTER_ALWAYS_INLINE typename M::State rk4(const M& model, double t, const typename M::State& x,
                                               const typename M::Input& u, const typename M::Scalar& h) noexcept {
  using Scalar = typename M::Scalar;
  using State = typename M::State;
  const Scalar half = h / Scalar(2);
  const double hd = static_cast<double>(value_of(h));
  const State k1 = rhs(model, t, x, u);
  const State k2 = rhs(model, rk4_mid_time(t, hd), State(x + half * k1), u);
  const State k3 = rhs(model, rk4_mid_time(t, hd), State(x + half * k2), u);
  const State k4 = rhs(model, rk4_end_time(t, hd), State(x + h * k3), u);
  return x + (h / Scalar(6)) * (k1 + Scalar(2) * (k2 + k3) + k4);
}
}  // namespace detail

/// Forward Euler from time t [s]: x + h f(t, x, u). First order.
template <class Model, std::enable_if_t<is_model_v<Model>, int> = 0>
QUADCOPTER_ALWAYS_INLINE typename Model::State euler_step(const Model& model, double t,
                                                          const typename Model::State& x,
                                                          const typename Model::Input& u,
                                                          const typename Model::Scalar& h) noexcept {
  if constexpr (has_plain_view_v<Model>) {
    if (model.plain()) return detail::euler(model.plain_view(), t, x, u, h);
  }
  return detail::euler(model, t, x, u, h);
}

/// Classical fourth-order Runge-Kutta from time t [s] (a time-varying model is evaluated at t,
/// t + h/2 and t + h; value_of(h) is the step in time).
template <class Model, std::enable_if_t<is_model_v<Model>, int> = 0>
QUADCOPTER_ALWAYS_INLINE typename Model::State rk4_step(const Model& model, double t,
                                                        const typename Model::State& x,
                                                        const typename Model::Input& u,
                                                        const typename Model::Scalar& h) noexcept {
  if constexpr (has_plain_view_v<Model>) {
    if (model.plain()) return detail::rk4(model.plain_view(), t, x, u, h);
  }
  return detail::rk4(model, t, x, u, h);
}

/// The same steps of a time-invariant model, derivative(x, u) (t does not matter).
template <class Model, std::enable_if_t<is_model_v<Model> && !is_time_varying_v<Model>, int> = 0>
QUADCOPTER_ALWAYS_INLINE typename Model::State euler_step(const Model& model, const typename Model::State& x,
                                                          const typename Model::Input& u,
                                                          const typename Model::Scalar& h) noexcept {
  return euler_step(model, 0.0, x, u, h);
}
template <class Model, std::enable_if_t<is_model_v<Model> && !is_time_varying_v<Model>, int> = 0>
QUADCOPTER_ALWAYS_INLINE typename Model::State rk4_step(const Model& model, const typename Model::State& x,
                                                        const typename Model::Input& u,
                                                        const typename Model::Scalar& h) noexcept {
  return rk4_step(model, 0.0, x, u, h);
}

/// RK4 with the input re-evaluated at every stage, u = input(t_stage, x_stage): the controller runs
/// continuously inside the right-hand side. u1 = input(t, x), already computed by the caller. The
/// input is any callable (t, x) -> Input, used through its own type (no type erasure).
template <class Model, class InputFn>
typename Model::State rk4_step_closed_loop(const Model& model, InputFn& input, const typename Model::Scalar& t,
                                           const typename Model::State& x, const typename Model::Input& u1,
                                           const typename Model::Scalar& h) {
  using Scalar = typename Model::Scalar;
  using State = typename Model::State;
  using Input = typename Model::Input;
  const Scalar half = h / Scalar(2);
  const double td = static_cast<double>(value_of(t)), hd = static_cast<double>(value_of(h));
  const State k1 = detail::rhs(model, td, x, u1);
  const State x2 = x + half * k1;
  const State k2 = detail::rhs(model, td + 0.5 * hd, x2, Input(input(Scalar(t + half), x2)));
  const State x3 = x + half * k2;
  const State k3 = detail::rhs(model, td + 0.5 * hd, x3, Input(input(Scalar(t + half), x3)));
  const State x4 = x + h * k3;
  const State k4 = detail::rhs(model, td + hd, x4, Input(input(Scalar(t + h), x4)));
  return x + (h / Scalar(6)) * (k1 + Scalar(2) * (k2 + k3) + k4);
}

// Not a model, or a time-varying one called without the time: these overloads only turn the error into
// one readable line.
template <class Model, class X, class U, class H, std::enable_if_t<!is_model_v<Model> || is_time_varying_v<Model>, int> = 0>
X euler_step(const Model&, const X& x, const U&, const H&) noexcept {
  static_assert(is_model_v<Model>,
                "quadcopter::euler_step: Model must provide Scalar, State, Input, kStates, kInputs and a const "
                "derivative(x, u) returning State (see quadcopter/models/concept.hpp)");
  static_assert(!is_time_varying_v<Model>,
                "quadcopter::euler_step: a time-varying model (derivative(t, x, u)) needs euler_step(model, t, x, u, h)");
  return x;
}
template <class Model, class X, class U, class H, std::enable_if_t<!is_model_v<Model> || is_time_varying_v<Model>, int> = 0>
X rk4_step(const Model&, const X& x, const U&, const H&) noexcept {
  static_assert(is_model_v<Model>,
                "quadcopter::rk4_step: Model must provide Scalar, State, Input, kStates, kInputs and a const "
                "derivative(x, u) returning State (see quadcopter/models/concept.hpp)");
  static_assert(!is_time_varying_v<Model>,
                "quadcopter::rk4_step: a time-varying model (derivative(t, x, u)) needs rk4_step(model, t, x, u, h)");
  return x;
}

}  // namespace quadcopter
