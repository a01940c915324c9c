#pragma once
// linearize() as it was written on Eigen's AutoDiffScalar before Dual (dual.hpp) replaced it: the
// reference of test_dual.cpp (the same Jacobians bit for bit) and of benchmarks/bench_jacobians.cpp
// (the same work, timed).
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <quadcopter/analysis/linearize.hpp>

namespace qct {

/// linearize() as it was written on Eigen's AutoDiffScalar (the reference).
template <class Model>
quadcopter::Linearization<Model::kStates, Model::kInputs> linearize_eigen(const Model& model,
                                                                           const typename Model::State& x,
                                                                           const typename Model::Input& u,
                                                                           double t = 0.0) {
  constexpr int N = Model::kStates, M = Model::kInputs;
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, N + M, 1>>;
  const auto ad_model = model.template cast<AD>();
  Eigen::Matrix<AD, N, 1> xa;
  Eigen::Matrix<AD, M, 1> ua;
  for (int i = 0; i < N; ++i) xa[i] = AD(x[i], N + M, i);
  for (int j = 0; j < M; ++j) ua[j] = AD(u[j], N + M, N + j);
  const Eigen::Matrix<AD, N, 1> f = quadcopter::detail::rhs(ad_model, t, xa, ua);
  quadcopter::Linearization<N, M> lin;
  for (int i = 0; i < N; ++i) {
    lin.A.row(i) = f[i].derivatives().template head<N>().transpose();
    lin.B.row(i) = f[i].derivatives().template tail<M>().transpose();
  }
  return lin;
}

}  // namespace qct
