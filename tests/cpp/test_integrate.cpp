#include "test_support.hpp"

using namespace qct;

namespace {
// A smooth manoeuvre: unequal constant rotor speeds from a tumbling, moving start.
template <class Scalar, class Step>
quadcopter::StateVector<Scalar> fly(Step step, double h, double t_final) {
  const NewtonEuler<Scalar> model(Params<double>{}.cast<Scalar>());
  quadcopter::StateVector<Scalar> x = generic_state().cast<Scalar>();
  const quadcopter::RotorSpeeds<Scalar> u(Scalar(630), Scalar(605), Scalar(612), Scalar(640));
  const int n = static_cast<int>(std::lround(t_final / h));
  for (int i = 0; i < n; ++i) x = step(model, x, u, Scalar(h));
  return x;
}
template <class Step>
double measured_order(Step step, double h) {
  // Reference: RK4 in long double at a step 64x smaller than the finest tested.
  const auto ref = fly<long double>([](const auto& m, const auto& x, const auto& u, auto hh) {
    return quadcopter::rk4_step(m, x, u, hh);
  }, h / 256, 1.0).template cast<double>().eval();
  const double e1 = (fly<double>(step, h, 1.0) - ref).norm();
  const double e2 = (fly<double>(step, h / 2, 1.0) - ref).norm();
  const double e3 = (fly<double>(step, h / 4, 1.0) - ref).norm();
  INFO("errors " << e1 << " " << e2 << " " << e3);
  const double o1 = std::log2(e1 / e2), o2 = std::log2(e2 / e3);
  INFO("orders " << o1 << " " << o2);
  CHECK(std::abs(o1 - o2) < 0.15);  // in the asymptotic regime
  return 0.5 * (o1 + o2);
}
}  // namespace

TEST_CASE("RK4 converges with order 4 on a smooth manoeuvre", "[integrate]") {
  const double order = measured_order([](const auto& m, const auto& x, const auto& u, auto h) {
    return quadcopter::rk4_step(m, x, u, h);
  }, 0.02);
  CHECK(order == Approx(4.0).margin(0.1));
}

TEST_CASE("Forward Euler converges with order 1 on the same manoeuvre", "[integrate]") {
  const double order = measured_order([](const auto& m, const auto& x, const auto& u, auto h) {
    return quadcopter::euler_step(m, x, u, h);
  }, 0.002);
  CHECK(order == Approx(1.0).margin(0.05));
}
