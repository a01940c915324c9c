// linearize() (the Jacobians of state_jacobian, CVODE's exact Newton matrices and every LQR design)
// on its forward-mode scalar Dual (dual.hpp) against the same function on Eigen's AutoDiffScalar,
// which it replaced to cut the extension's compile time: the same arithmetic (tests/cpp/test_dual.cpp
// checks the bits), so the ratio is the cost or gain of evaluating it eagerly. One sample is 100
// chained linearisations (each point moved by the previous A's first column).
#define CATCH_CONFIG_ENABLE_BENCHMARKING
#include <catch2/catch.hpp>

#include <quadcopter/quadcopter.hpp>

#include "eigen_linearize.hpp"

namespace {

template <class Model, class F>
double chain(const Model& model, typename Model::State x, const typename Model::Input& u, F&& linearize) {
  double sum = 0.0;
  for (int i = 0; i < 100; ++i) {
    const auto lin = linearize(model, x, u);
    x += 1e-9 * lin.A.col(0);
    sum += lin.A.sum() + lin.B.sum();
  }
  return sum;
}

quadcopter::Params<double> aero_params() {
  quadcopter::Params<double> p;
  p.c_Dx = 0.02, p.c_Dy = 0.03, p.c_Dz = 0.05, p.k_d = 1e-5, p.k_z = 2e-5, p.k_h = 1e-4, p.k_flap = 3e-6;
  p.omega_max = 900.0;
  return p;
}

}  // namespace

TEST_CASE("linearize: Dual vs Eigen AutoDiffScalar", "[jacobians][bench]") {
  const quadcopter::NewtonEuler<double> ne;
  quadcopter::StateVector<double> x;
  x << 0.3, -0.2, 1.5, 0.4, -0.7, 0.2, 0.15, -0.25, 0.6, 0.8, -0.5, 1.2;
  const quadcopter::RotorSpeeds<double> w(630, 605, 612, 640);
  using MQ = quadcopter::WithMotors<quadcopter::NewtonEulerQuaternion<double>>;
  const MQ mq(aero_params());
  const MQ::State xq = MQ::with_rotor_speeds(quadcopter::euler_to_quaternion_state(x), w);
  const auto dual = [](const auto& m, const auto& s, const auto& u) { return quadcopter::linearize(m, s, u); };
  const auto eigen = [](const auto& m, const auto& s, const auto& u) { return qct::linearize_eigen(m, s, u); };
  REQUIRE(chain(ne, x, w, dual) == chain(ne, x, w, eigen));
  REQUIRE(chain(mq, xq, w, dual) == chain(mq, xq, w, eigen));
  BENCHMARK("NewtonEuler linearize x100, Dual") { return chain(ne, x, w, dual); };
  BENCHMARK("NewtonEuler linearize x100, Eigen AutoDiffScalar") { return chain(ne, x, w, eigen); };
  BENCHMARK("quaternion + motors + aero linearize x100, Dual") { return chain(mq, xq, w, dual); };
  BENCHMARK("quaternion + motors + aero linearize x100, Eigen AutoDiffScalar") { return chain(mq, xq, w, eigen); };
}
