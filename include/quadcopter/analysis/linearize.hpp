#pragma once
// Exact Jacobians of any model by forward-mode automatic differentiation of its own templated
// derivative (Dual, dual.hpp: a fixed-size derivative vector, no heap allocation).
// A model qualifies if it is a model (models/concept.hpp) whose cast<T>() returns the same model
// in scalar T, or one with its own linearization(t, x, u) (is_differentiable_v).
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include <Eigen/Core>

#include "../models/concept.hpp"

namespace quadcopter {

template <int N, int M>
struct Linearization {
  Eigen::Matrix<double, N, N> A;  ///< df/dx at the operating point
  Eigen::Matrix<double, N, M> B;  ///< df/du at the operating point
};

/// A = df/dx and B = df/du at (x, u) (and time t [s], for a time-varying model), exact to rounding.
template <class Model, std::enable_if_t<is_differentiable_v<Model>, int> = 0>
Linearization<Model::kStates, Model::kInputs> linearize(const Model& model, const typename Model::State& x,
                                                        const typename Model::Input& u, double t = 0.0) {
  constexpr int N = Model::kStates, M = Model::kInputs;
  if constexpr (concept_detail::has_linearization<Model>::value) {
    return model.linearization(t, x, u);  // the model's own (models/concept.hpp)
  } else {
    using AD = Dual<N + M>;
    const auto ad_model = model.template cast<AD>();
    Eigen::Matrix<AD, N, 1> xa;
    Eigen::Matrix<AD, M, 1> ua;
    for (int i = 0; i < N; ++i) xa[i] = AD(static_cast<double>(x[i]), i);
    for (int j = 0; j < M; ++j) ua[j] = AD(static_cast<double>(u[j]), N + j);
    const Eigen::Matrix<AD, N, 1> f = detail::rhs(ad_model, t, xa, ua);
    Linearization<N, M> lin;
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) lin.A(i, j) = f[i].derivatives()[j];
      for (int j = 0; j < M; ++j) lin.B(i, j) = f[i].derivatives()[N + j];
    }
    return lin;
  }
}

/// A = df/dx (N x N) at (x, u) (and time t [s], read by a time-varying model only); used for CVODE's
/// Newton matrix. It is linearize()'s A: one AutoDiff instantiation of the model (the derivative
/// vector of N + M entries) serves both, and each entry of A comes out of the very operations a
/// derivative vector of N entries would run (the u entries are lanes of their own), bit for bit.
template <class Model, std::enable_if_t<is_differentiable_v<Model>, int> = 0>
Eigen::Matrix<double, Model::kStates, Model::kStates> state_jacobian(const Model& model,
                                                                     const typename Model::State& x,
                                                                     const typename Model::Input& u,
                                                                     double t = 0.0) {
  return linearize(model, x, u, t).A;
}

/// The same linearisation with the squared rotor speeds u_i = w_i^2 as inputs (Tang & Phelps' choice):
/// df/du_i = (df/dw_i) / (2 w_i). Throws std::domain_error if a rotor speed is not > 0.
template <class Model, std::enable_if_t<is_differentiable_v<Model>, int> = 0>
Linearization<Model::kStates, Model::kInputs> linearize_squared_inputs(const Model& model,
                                                                       const typename Model::State& x,
                                                                       const typename Model::Input& omega,
                                                                       double t = 0.0) {
  auto lin = linearize(model, x, omega, t);
  for (int j = 0; j < Model::kInputs; ++j) {
    const double w = static_cast<double>(omega[j]);
    if (!(w > 0.0)) {
      std::ostringstream os;
      os << "linearize_squared_inputs: rotor " << (j + 1) << " speed " << w
         << " rad/s must be > 0 (d/d(w^2) = d/dw / 2w)";
      throw std::domain_error(os.str());
    }
    lin.B.col(j) /= 2.0 * w;
  }
  return lin;
}

// Not a differentiable model: these overloads only turn the error into one readable line.
template <class Model, class X, class U, std::enable_if_t<!is_differentiable_v<Model>, int> = 0>
Eigen::Matrix<double, 1, 1> state_jacobian(const Model&, const X&, const U&) {
  static_assert(is_differentiable_v<Model>,
                "quadcopter::state_jacobian: Model must provide Scalar, State, Input, kStates, kInputs, a const "
                "derivative(x, u) and cast<T>() to AutoDiff scalars (see quadcopter/models/concept.hpp)");
  return {};
}
template <class Model, class X, class U, std::enable_if_t<!is_differentiable_v<Model>, int> = 0>
Linearization<1, 1> linearize(const Model&, const X&, const U&) {
  static_assert(is_differentiable_v<Model>,
                "quadcopter::linearize: Model must provide Scalar, State, Input, kStates, kInputs, a const "
                "derivative(x, u) and cast<T>() to AutoDiff scalars (see quadcopter/models/concept.hpp)");
  return {};
}
template <class Model, class X, class U, std::enable_if_t<!is_differentiable_v<Model>, int> = 0>
Linearization<1, 1> linearize_squared_inputs(const Model&, const X&, const U&) {
  static_assert(is_differentiable_v<Model>,
                "quadcopter::linearize_squared_inputs: Model must provide Scalar, State, Input, kStates, kInputs, "
                "a const derivative(x, u) and cast<T>() to AutoDiff scalars (see quadcopter/models/concept.hpp)");
  return {};
}

}  // namespace quadcopter
