#pragma once
// Fixed-step explicit integrators, templated on any model that exposes State, Input, Scalar and a
// const derivative(x, u). The input is held constant over the step (zero-order hold). Stages are
// fixed-size Eigen vectors on the stack: no allocation, no type erasure.
namespace quadcopter {

/// Forward Euler: x + h f(x, u). First order.
template <class Model>
typename Model::State euler_step(const Model& model, const typename Model::State& x,
                                 const typename Model::Input& u, const typename Model::Scalar& h) noexcept {
  return x + h * model.derivative(x, u);
}

/// Classical fourth-order Runge-Kutta.
template <class Model>
typename Model::State rk4_step(const Model& model, const typename Model::State& x,
                               const typename Model::Input& u, const typename Model::Scalar& h) noexcept {
  using Scalar = typename Model::Scalar;
  using State = typename Model::State;
  const Scalar half = h / Scalar(2);
  const State k1 = model.derivative(x, u);
  const State k2 = model.derivative(State(x + half * k1), u);
  const State k3 = model.derivative(State(x + half * k2), u);
  const State k4 = model.derivative(State(x + h * k3), u);
  return x + (h / Scalar(6)) * (k1 + Scalar(2) * (k2 + k3) + k4);
}

}  // namespace quadcopter
