#include "every_term_params.hpp"
#include "quaternion_support.hpp"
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

namespace {
// A class deriving from a model may change its law: it does not inherit the integrators' fast path.
struct HeavierThrust : NewtonEuler<double> {
  template <class DX, class DU>
  State derivative(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& omega) const noexcept {
    return NewtonEuler<double>::derivative(x, Input(1.1 * omega));
  }
};

// rk4_step / euler_step on a model with a plain view (its fast path when plain() holds) against the
// same step through the model's own derivative, which tests the parameters' flags at every stage.
template <class Model>
void check_plain_view(const Model& model, const typename Model::State& x, const typename Model::Input& u,
                      bool plain) {
  using S = typename Model::Scalar;
  CHECK(model.plain() == plain);
  const S h = S(1e-3);
  const auto rk4 = quadcopter::rk4_step(model, x, u, h);
  const auto euler = quadcopter::euler_step(model, x, u, h);
  CHECK(rk4 == quadcopter::detail::rk4(model, 0.0, x, u, h));  // bit for bit
  CHECK(euler == quadcopter::detail::euler(model, 0.0, x, u, h));
  const auto plain_rk4 = quadcopter::detail::rk4(model.plain_view(), 0.0, x, u, h);
  if (plain) {
    // The general law: derivative with the wind given tests every switch.
    const auto general = model.derivative(x, u, quadcopter::wind_W(model.params()));
    CHECK(model.plain_view().derivative(x, u) == general);
    CHECK(model.derivative(x, u) == general);
    CHECK(plain_rk4 == rk4);
  } else {
    CHECK((plain_rk4 - rk4).cwiseAbs().maxCoeff() > S(1e-9));  // the optional terms act
  }
}
}  // namespace

TEST_CASE("rk4_step and euler_step run a plain model on its compile-time view, with the same bits",
          "[integrate][plain_view]") {
  using quadcopter::NewtonEulerQuaternion;
  using quadcopter::WithWind;
  static_assert(quadcopter::has_plain_view_v<NewtonEuler<double>>);
  static_assert(quadcopter::has_plain_view_v<NewtonEulerQuaternion<float>>);
  static_assert(quadcopter::is_model_v<NewtonEuler<double>::PlainView>);
  static_assert(!quadcopter::has_plain_view_v<WithWind<NewtonEuler<double>>>);  // the wind is the model's
  static_assert(!quadcopter::has_plain_view_v<HeavierThrust>);
  {
    const HeavierThrust heavier;
    const State x = generic_state();
    const Input w(630, 605, 612, 640);
    CHECK(quadcopter::rk4_step(heavier, x, w, 1e-3) == quadcopter::rk4_step(NewtonEuler<double>(), x, Input(1.1 * w), 1e-3));
  }
  const Input u(630, 605, 612, 640);
  const Params<double> every = every_term_params();
  // One optional term at a time makes the model not plain (the constant wind and the rotor limits
  // are part of the plain law).
  Params<double> aero, inertia, ground_effect, contact, wind_and_limits;
  aero.c_Dx = every.c_Dx;
  inertia.Ixy = every.Ixy;
  ground_effect.rotor_radius = every.rotor_radius;
  contact.ground_stiffness = every.ground_stiffness, contact.ground_damping = every.ground_damping;
  wind_and_limits.wind_x = every.wind_x, wind_and_limits.omega_max = every.omega_max;
  State low = generic_state();
  low[2] = 0.05;  // near the ground: ground effect and contact act
  for (const State& x : {generic_state(), low}) {
    check_plain_view(NewtonEuler<double>(), x, u, true);
    check_plain_view(NewtonEuler<double>(wind_and_limits), x, u, true);
    check_plain_view(NewtonEuler<double>(every), x, u, false);
    check_plain_view(NewtonEuler<double>(aero), x, u, false);
    check_plain_view(NewtonEuler<double>(inertia), x, u, false);
    check_plain_view(NewtonEulerQuaternion<double>(), quadcopter::euler_to_quaternion_state(x), u, true);
    check_plain_view(NewtonEulerQuaternion<double>(every), quadcopter::euler_to_quaternion_state(x), u, false);
    check_plain_view(NewtonEulerQuaternion<double>(aero), quadcopter::euler_to_quaternion_state(x), u, false);
    check_plain_view(NewtonEulerQuaternion<double>(inertia), quadcopter::euler_to_quaternion_state(x), u, false);
    check_plain_view(NewtonEulerQuaternion<float>(), quadcopter::QuaternionStateVector<float>(
                         quadcopter::euler_to_quaternion_state(x).cast<float>()),
                     quadcopter::RotorSpeeds<float>(u.cast<float>()), true);
    check_plain_view(NewtonEuler<float>(), quadcopter::StateVector<float>(x.cast<float>()),
                     quadcopter::RotorSpeeds<float>(u.cast<float>()), true);
  }
  check_plain_view(NewtonEuler<double>(ground_effect), low, u, false);
  State below = low;
  below[2] = -0.01;  // 1 cm into the ground: the contact pushes
  check_plain_view(NewtonEuler<double>(contact), below, u, false);
  // Floating-point scalars only: AutoDiff and the batch lanes take the model's own derivative.
  static_assert(!quadcopter::has_plain_view_v<NewtonEuler<Eigen::AutoDiffScalar<Eigen::Vector2d>>>);
}
