// The recording scalar (export/recorder.hpp, issue 33): every model of the bindings' registry
// (src/bindings/model_list.hpp, listed again below: the tests do not include the binding layer)
// records, and its graph evaluated in double gives the model's own derivative.
#include <quadcopter/export/recorder.hpp>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <tuple>

#include <catch2/catch.hpp>
#include <quadcopter/analysis/linearize.hpp>
#include <quadcopter/models/euler_lagrange.hpp>
#include <quadcopter/models/linear.hpp>
#include <quadcopter/models/motors.hpp>
#include <quadcopter/models/newton_euler.hpp>
#include <quadcopter/models/newton_euler_quaternion.hpp>
#include <quadcopter/models/tang_phelps.hpp>
#include <quadcopter/models/wind_field.hpp>
#include <quadcopter/models/with_wind.hpp>

#include "every_term_params.hpp"

namespace {

using namespace quadcopter;

Params<double> full_params() { return qct::every_term_params(); }
Params<double> commanded(Params<double> p) {
  p.motor_offset = 150.0, p.motor_gain = 700.0;
  return p;
}

// The registry's model types, each built with the parameters that switch most of its terms on.
template <class M>
M make();
template <>
NewtonEuler<double> make() { return NewtonEuler<double>(full_params()); }
template <>
EulerLagrange<double> make() { return EulerLagrange<double>(Params<double>{}); }  // the paper's physics only
template <>
TangPhelps<double> make() { return TangPhelps<double>(Params<double>{}); }
template <>
NewtonEulerInWindField<double> make() { return NewtonEulerInWindField<double>(full_params(), WindField::random(7, 0.3, 0.2)); }
template <>
LinearModel<double> make() {
  const NewtonEuler<double> ne(full_params());
  const auto lin = linearize(ne, ne.hover_state(), ne.hover_input());
  return LinearModel<double>(lin.A, lin.B, InputKind::squared_rotor_speeds, full_params(), ne.hover_state());
}
template <>
NewtonEulerQuaternion<double> make() { return NewtonEulerQuaternion<double>(full_params()); }
template <>
WithMotors<NewtonEuler<double>> make() { return WithMotors<NewtonEuler<double>>(full_params()); }
template <>
WithMotors<NewtonEulerQuaternion<double>> make() { return WithMotors<NewtonEulerQuaternion<double>>(commanded(full_params())); }
template <>
WithWind<NewtonEuler<double>> make() {
  return WithWind<NewtonEuler<double>>(NewtonEuler<double>(full_params()), wind::Sum({wind::Constant({0.5, 0.1, -0.2})}));
}
template <>
WithWind<NewtonEulerQuaternion<double>> make() {
  return WithWind<NewtonEulerQuaternion<double>>(NewtonEulerQuaternion<double>(full_params()), wind::Sum{});
}
template <>
WithWind<WithMotors<NewtonEulerQuaternion<double>>> make() {
  using B = WithMotors<NewtonEulerQuaternion<double>>;
  return WithWind<B>(B(full_params()), wind::Sum({wind::Constant({-0.3, 0.4, 0.0})}));
}

// A random state near the flight envelope: below and above the ground (contact, ground effect),
// rotor speeds inside and outside the motor limits, the quaternion of any norm near 1.
template <class M>
typename M::State random_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  typename M::State x;
  for (int i = 0; i < M::kStates; ++i) x[i] = U(rng);
  x[2] = 0.5 * U(rng);  // height: |z| < 0.5 m, the ground at 0
  if constexpr (M::kStates == 13 || M::kStates == 17) {
    const double n = x.template segment<4>(6).norm();
    x.template segment<4>(6) *= (1.0 + 0.01 * U(rng)) / n;
  }
  if constexpr (M::kStates > 13)
    for (int i = M::kStates - 4; i < M::kStates; ++i) x[i] = 500.0 + 350.0 * U(rng);  // w, limits 100..900
  return x;
}

template <class M>
void check_model(const char* name) {
  const M model = make<M>();
  const Recording rec = record(model);
  REQUIRE(rec.n_states == M::kStates);
  REQUIRE(rec.n_inputs == M::kInputs);
  REQUIRE(rec.outputs.size() == static_cast<std::size_t>(M::kStates));
  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const typename M::State x = random_state<M>(rng);
    typename M::Input u;
    for (int j = 0; j < M::kInputs; ++j) u[j] = saturates_input_v<M> && model.params().motor_gain > 0.0
                                                     ? 0.5 + 0.7 * U(rng)          // commands, some beyond [0, 1]
                                                     : 600.0 + 450.0 * U(rng);  // speeds, some beyond the limits
    const Eigen::VectorXd want = detail::rhs(model, 0.0, x, u);
    const Eigen::VectorXd got = evaluate(rec, x, u);
    for (int i = 0; i < M::kStates; ++i) {
      // Relative to the component, floored at 1e-3 of the largest one (components that vanish by
      // cancellation, e.g. the motors' lag at a saturated command, are compared absolutely there).
      const double scale = std::max(std::abs(want[i]), 1e-3 * want.lpNorm<Eigen::Infinity>());
      worst = std::max(worst, std::abs(got[i] - want[i]) / scale);
    }
  }
  INFO(name << ": " << rec.graph.nodes().size() << " nodes, worst relative difference " << worst);
  CHECK(worst <= 1e-13);
}

// A toy model with a data-dependent branch (not a select): it cannot be recorded.
template <class S>
struct Branchy {
  using Scalar = S;
  using State = Eigen::Matrix<S, 1, 1>;
  using Input = Eigen::Matrix<S, 1, 1>;
  static constexpr int kStates = 1, kInputs = 1;
  template <class DX, class DU>
  State derivative(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& u) const noexcept {
    State xd;
    xd[0] = x[0] < S(0) ? S(-x[0]) : S(u[0]);
    return xd;
  }
  template <class T>
  Branchy<T> cast() const {
    return {};
  }
};

}  // namespace

TEST_CASE("recorder: every registry model's graph gives its derivative", "[recorder]") {
  check_model<NewtonEuler<double>>("NewtonEuler");
  check_model<EulerLagrange<double>>("EulerLagrange");
  check_model<TangPhelps<double>>("TangPhelps");
  check_model<NewtonEulerInWindField<double>>("NewtonEulerInWindField");
  check_model<LinearModel<double>>("LinearModel");
  check_model<NewtonEulerQuaternion<double>>("NewtonEulerQuaternion");
  check_model<WithMotors<NewtonEuler<double>>>("NewtonEulerWithMotors");
  check_model<WithMotors<NewtonEulerQuaternion<double>>>("NewtonEulerQuaternionWithMotors");
  check_model<WithWind<NewtonEuler<double>>>("NewtonEulerWithWind");
  check_model<WithWind<NewtonEulerQuaternion<double>>>("NewtonEulerQuaternionWithWind");
  check_model<WithWind<WithMotors<NewtonEulerQuaternion<double>>>>("NewtonEulerQuaternionWithMotorsWithWind");
}

TEST_CASE("recorder: parameters are folded, selections are nodes", "[recorder]") {
  // The papers' model: no select at all, no parameter arithmetic left in the graph.
  const Recording plain = record(NewtonEuler<double>(Params<double>{}));
  int selects = 0;
  for (const auto& n : plain.graph.nodes()) selects += n.op == recording::Op::if_less;
  CHECK(selects == 0);
  // Motors: each command clamped by two selects; ground contact and effect add theirs.
  const Recording motors = record(WithMotors<NewtonEuler<double>>(full_params()));
  selects = 0;
  for (const auto& n : motors.graph.nodes()) selects += n.op == recording::Op::if_less;
  CHECK(selects >= 8 + 4 + 2);
  CHECK(motors.state_names.size() == 16u);
  CHECK(motors.state_names[12] == std::string("w1"));
}

TEST_CASE("recorder: what cannot be recorded says why", "[recorder]") {
  using W = WithWind<NewtonEuler<double>>;
  const W gusty(NewtonEuler<double>(Params<double>{}), wind::Sum({wind::Gust({1.0, 0.0, 0.0}, 0.5, 1.0)}));
  CHECK_THROWS_WITH(record(gusty), Catch::Contains("wind depends on time"));
  // A zero gust is a constant wind.
  const W calm(NewtonEuler<double>(Params<double>{}), wind::Sum({wind::Gust({0.0, 0.0, 0.0}, 0.5, 1.0)}));
  CHECK_NOTHROW(record(calm));

  // A data-dependent branch: refused with the reason, and the session ends cleanly.
  CHECK_THROWS_WITH(record(Branchy<double>{}), Catch::Contains("data-dependent branch"));
  CHECK_NOTHROW(record(NewtonEuler<double>(Params<double>{})));
}
