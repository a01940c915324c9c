#pragma once
// Helpers shared by the batch engine's tests (test_batch.cpp, test_batch_isa.cpp): a random batch
// near hover with per-drone parameters, and the relative difference of two states.
#include <algorithm>
#include <random>
#include <vector>

#include <quadcopter/batch/rollout.hpp>

namespace qct_batch {

namespace qb = quadcopter::batch;
using quadcopter::Params;
using quadcopter::RotorSpeeds;
using quadcopter::StateVector;

/// A random batch near hover with per-drone parameters (domain randomisation).
template <class T>
struct Batch {
  int n;
  std::vector<T> x0, omega;
  std::vector<Params<double>> params;
  Batch(int n_, unsigned seed, double spread = 0.3) : n(n_), x0(12 * n_), omega(4 * n_), params(n_) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < n; ++i) {
      Params<double>& p = params[i];
      p.m *= 1 + 0.2 * u(gen);
      p.Ixx *= 1 + 0.1 * u(gen);
      p.Iyy *= 1 + 0.1 * u(gen);
      p.Ax *= 1 + 0.5 * u(gen);
      p.k *= 1 + 0.05 * u(gen);
      p.b *= 1 + 0.05 * u(gen);
      for (int j = 0; j < 12; ++j) x0[12 * i + j] = static_cast<T>(spread * u(gen));
      const double wh = quadcopter::hover_speed(p);
      for (int j = 0; j < 4; ++j) omega[4 * i + j] = static_cast<T>(wh * (1 + 0.01 * u(gen)));
    }
  }
  qb::RolloutProblem<T> problem() const {
    qb::RolloutProblem<T> pb;
    pb.n = n;
    pb.x0 = x0.data();
    pb.drive = qb::ConstantSpeeds<T>{omega.data()};
    pb.params = params.data();
    pb.n_params = n;
    return pb;
  }
  StateVector<T> state(int i) const { return Eigen::Map<const StateVector<T>>(&x0[12 * i]); }
  RotorSpeeds<T> input(int i) const { return Eigen::Map<const RotorSpeeds<T>>(&omega[4 * i]); }
};

template <class T>
double rel_diff(const StateVector<T>& a, const StateVector<T>& b) {
  return static_cast<double>((a - b).template lpNorm<Eigen::Infinity>() /
                             std::max(T(1), b.template lpNorm<Eigen::Infinity>()));
}

}  // namespace qct_batch
