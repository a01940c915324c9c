// The model concept (models/concept.hpp): every model type has the parts it is documented to
// have, and a toy model with only the required members (a 2-state oscillator: no singularity, no
// rotor limit, no cast) plugs into simulate() -- fixed-step, RK45 with events and zero-order-hold
// restarts, and CVODE with difference quotients -- without faking anything. Also built into the
// CVODE test executable, where only the CVODE test case is compiled in.
#include <quadcopter/models/concept.hpp>  // first: the header compiles on its own

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <quadcopter/quadcopter.hpp>
#include <unsupported/Eigen/AutoDiff>

namespace {

using namespace quadcopter;
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 16, 1>>;
constexpr double kOmega = 2.0;  // natural frequency of the toy oscillators [rad/s]

/// The least a model can be: x = (position, velocity), u = force per unit mass,
/// x_dot = (v, -omega^2 p + u). No params(), no singularity, no cast, not even noexcept.
struct MinimalOscillator {
  using Scalar = double;
  using State = Eigen::Vector2d;
  using Input = Eigen::Matrix<double, 1, 1>;
  static constexpr int kStates = 2;
  static constexpr int kInputs = 1;
  State derivative(const State& x, const Input& u) const { return State(x[1], -kOmega * kOmega * x[0] + u[0]); }
};

/// The same oscillator on any scalar, with cast<T>(): differentiable, so linearize and CVODE's
/// exact Newton matrix accept it.
template <class S>
struct Oscillator {
  using Scalar = S;
  using State = Eigen::Matrix<S, 2, 1>;
  using Input = Eigen::Matrix<S, 1, 1>;
  static constexpr int kStates = 2;
  static constexpr int kInputs = 1;
  template <class T>
  Oscillator<T> cast() const {
    return {};
  }
  template <class DX, class DU>
  State derivative(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& u) const noexcept {
    return State(S(x[1]), S(-kOmega * kOmega * x[0] + u[0]));
  }
};

// Not models.
struct NoDerivative {
  using Scalar = double;
  using State = Eigen::Vector2d;
  using Input = Eigen::Matrix<double, 1, 1>;
  static constexpr int kStates = 2;
  static constexpr int kInputs = 1;
};
struct MutableDerivative : NoDerivative {
  State derivative(const State& x, const Input&) { return x; }  // not const
};
struct WrongStateSize : NoDerivative {
  static constexpr int kStates = 3;  // State has 2 rows
  State derivative(const State& x, const Input&) const { return x; }
};
struct NoInput {
  using Scalar = double;
  using State = Eigen::Vector2d;
  static constexpr int kStates = 2;
  State derivative(const State& x) const { return x; }
};

/// x(t) of the free oscillator from (p0, 0) with a constant force u: p = u/w^2 + (p0 - u/w^2) cos wt.
Eigen::Vector2d oscillator_solution(double p0, double u, double t) {
  const double c = u / (kOmega * kOmega);
  return Eigen::Vector2d(c + (p0 - c) * std::cos(kOmega * t), -(p0 - c) * kOmega * std::sin(kOmega * t));
}

/// A force stepping from 0 to `after` at t_step: a piecewise-constant input that declares its
/// breakpoint, so the variable-step methods stop and restart exactly there.
struct ForceStep {
  double t_step = 1.0, after = 1.0;
  std::vector<double> times{0.0, 1.0};
  Eigen::Matrix<double, 1, 1> operator()(double t, const Eigen::Vector2d&) const {
    return Eigen::Matrix<double, 1, 1>(t < t_step ? 0.0 : after);
  }
  const std::vector<double>& breakpoints() const noexcept { return times; }
};

/// The same step behind a run-time choice (as the bindings' type-erased input makes it): with
/// `piecewise` it is ForceStep; without, a feedback law that happens to have breakpoints().
struct SwitchableStep : ForceStep {
  bool piecewise = true;
  bool piecewise_constant() const noexcept { return piecewise; }
};

// The model types of the engine and what each provides.
template <class M>
constexpr bool kFullModel = is_model_v<M> && has_rotor_limit_v<M> && has_cast_v<M, float> && has_cast_v<M, AD> &&
                            is_differentiable_v<M> && has_hover_input_v<M> && has_state_names_v<M>;

}  // namespace

#if !defined(QUADCOPTER_HAS_CVODE) || !QUADCOPTER_HAS_CVODE

TEST_CASE("concept: every model type of the engine satisfies the model concept", "[concept]") {
  STATIC_REQUIRE(kFullModel<NewtonEuler<double>>);
  STATIC_REQUIRE(kFullModel<NewtonEulerInWindField<double>>);
  STATIC_REQUIRE(kFullModel<EulerLagrange<double>>);
  STATIC_REQUIRE(kFullModel<TangPhelps<double>>);
  STATIC_REQUIRE(kFullModel<LinearModel<double>>);
  STATIC_REQUIRE(kFullModel<NewtonEulerQuaternion<double>>);
  // The Euler-angle models have the ZYX singularity; the linear and quaternion models have none
  // and need no fake members for it (simulate and the bindings use if constexpr).
  STATIC_REQUIRE(has_singularity_v<NewtonEuler<double>>);
  STATIC_REQUIRE(has_singularity_v<NewtonEulerInWindField<double>>);
  STATIC_REQUIRE(has_singularity_v<EulerLagrange<double>>);
  STATIC_REQUIRE(has_singularity_v<TangPhelps<double>>);
  STATIC_REQUIRE_FALSE(has_singularity_v<LinearModel<double>>);
  STATIC_REQUIRE_FALSE(has_singularity_v<NewtonEulerQuaternion<double>>);
  // Only the quaternion model checks and projects its states.
  STATIC_REQUIRE(has_validate_state_v<NewtonEulerQuaternion<double>>);
  STATIC_REQUIRE(has_normalize_state_v<NewtonEulerQuaternion<double>>);
  STATIC_REQUIRE(has_normalize_state_v<NewtonEulerQuaternion<AD>>);
  STATIC_REQUIRE_FALSE(has_validate_state_v<NewtonEuler<double>>);
  STATIC_REQUIRE_FALSE(has_normalize_state_v<NewtonEuler<double>>);
  STATIC_REQUIRE(NewtonEulerQuaternion<double>::kStateNames[6] == std::string_view("qw"));
  STATIC_REQUIRE(NewtonEuler<double>::kStateNames[7] == std::string_view("theta"));
  STATIC_REQUIRE(NewtonEuler<double>::kStateNames[10] == std::string_view("q"));
  STATIC_REQUIRE(EulerLagrange<double>::kStateNames[10] == std::string_view("theta_dot"));  // not a body rate
  // Other scalars: float (the bindings' and batch engine's casts) and AutoDiff (the Jacobians).
  STATIC_REQUIRE(is_model_v<NewtonEuler<float>>);
  STATIC_REQUIRE(is_model_v<NewtonEuler<AD>>);
  STATIC_REQUIRE(is_model_v<EulerLagrange<AD>>);
  STATIC_REQUIRE(is_model_v<TangPhelps<float>>);
  STATIC_REQUIRE(has_cast_v<NewtonEuler<double>, long double>);
}

TEST_CASE("concept: the traits tell required from optional parts and reject non-models", "[concept]") {
  STATIC_REQUIRE(is_model_v<MinimalOscillator>);
  STATIC_REQUIRE_FALSE(has_singularity_v<MinimalOscillator>);
  STATIC_REQUIRE_FALSE(has_rotor_limit_v<MinimalOscillator>);
  STATIC_REQUIRE_FALSE(has_cast_v<MinimalOscillator, float>);
  STATIC_REQUIRE_FALSE(is_differentiable_v<MinimalOscillator>);
  STATIC_REQUIRE_FALSE(has_hover_input_v<MinimalOscillator>);

  STATIC_REQUIRE(is_model_v<Oscillator<double>>);
  STATIC_REQUIRE(has_cast_v<Oscillator<double>, float>);
  STATIC_REQUIRE(is_differentiable_v<Oscillator<double>>);
  STATIC_REQUIRE_FALSE(has_singularity_v<Oscillator<double>>);

  STATIC_REQUIRE_FALSE(is_model_v<int>);
  STATIC_REQUIRE_FALSE(is_model_v<Eigen::Vector2d>);
  STATIC_REQUIRE_FALSE(is_model_v<NoDerivative>);
  STATIC_REQUIRE_FALSE(is_model_v<MutableDerivative>);
  STATIC_REQUIRE_FALSE(is_model_v<WrongStateSize>);
  STATIC_REQUIRE_FALSE(is_model_v<NoInput>);
  STATIC_REQUIRE_FALSE(is_differentiable_v<NoDerivative>);

  // The attitude policy: the rigid-body models (a variant's is its base model's), not the papers'
  // other forms nor a model of another skeleton.
  STATIC_REQUIRE(has_attitude_policy_v<NewtonEuler<double>>);
  STATIC_REQUIRE(has_attitude_policy_v<NewtonEulerQuaternion<float>>);
  STATIC_REQUIRE_FALSE(has_attitude_policy_v<WithWind<WithMotors<NewtonEulerQuaternion<double>>>>);
  STATIC_REQUIRE_FALSE(has_attitude_policy_v<EulerLagrange<double>>);
  STATIC_REQUIRE_FALSE(has_attitude_policy_v<TangPhelps<double>>);
  STATIC_REQUIRE_FALSE(has_attitude_policy_v<MinimalOscillator>);
}

TEST_CASE("concept: a minimal model runs with rk4 and euler", "[concept][simulate]") {
  const MinimalOscillator model;
  const Eigen::Vector2d x0(1.0, 0.0);
  SimulateOptions opt;
  opt.t_final = 3.0;
  opt.dt = 1e-3;
  // A negative input: no rotor limit to violate, so nothing is reported as infeasible.
  const double u = -0.5;
  const auto tr = simulate(model, x0, constant_input(MinimalOscillator::Input(u)), opt);
  REQUIRE(tr.status == Status::success);
  STATIC_REQUIRE(decltype(tr.x)::ColsAtCompileTime == 2);
  STATIC_REQUIRE(decltype(tr.u)::ColsAtCompileTime == 1);
  REQUIRE(tr.t.size() == 3001);
  REQUIRE(tr.steps == 3000);
  REQUIRE(tr.t[tr.t.size() - 1] == 3.0);
  for (Eigen::Index i = 0; i < tr.t.size(); i += 250) {
    const Eigen::Vector2d exact = oscillator_solution(1.0, u, tr.t[i]);
    CHECK((tr.x.row(i).transpose() - exact).cwiseAbs().maxCoeff() < 1e-11);
    CHECK(tr.u(i, 0) == u);
  }
  // The loop is rk4_step: one hand-made step agrees exactly.
  const Eigen::Vector2d x1 = rk4_step(model, x0, MinimalOscillator::Input(u), 1e-3);
  CHECK(tr.x.row(1).transpose() == x1);

  opt.method = Method::euler;
  opt.dt = 1e-5;
  opt.record_every = 1000;
  const auto te = simulate(model, x0, constant_input(MinimalOscillator::Input(u)), opt);
  REQUIRE(te.status == Status::success);
  CHECK((te.x.bottomRows(1).transpose() - oscillator_solution(1.0, u, 3.0)).cwiseAbs().maxCoeff() < 1e-3);

  // Continuous control: a damping feedback u = -2 v evaluated at every RK4 stage.
  opt.method = Method::rk4;
  opt.dt = 1e-3;
  opt.record_every = 1;
  opt.control = ControlMode::continuous;
  auto damping = [](double, const Eigen::Vector2d& x) { return MinimalOscillator::Input(-2.0 * x[1]); };
  const auto tc = simulate(model, x0, damping, opt);
  REQUIRE(tc.status == Status::success);
  CHECK(tc.x.bottomRows(1).norm() < 0.25);  // damped (zeta = 0.5); undamped, |x| stays >= 1
  // The same closed loop inside RK45's right-hand side agrees with RK4's to its tolerance.
  opt.method = Method::rk45;
  opt.dt = 0.1;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const auto ta = simulate(model, x0, damping, opt);
  REQUIRE(ta.status == Status::success);
  CHECK((ta.x.bottomRows(1) - tc.x.bottomRows(1)).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("concept: a minimal model runs with rk45, events and zero-order-hold restarts", "[concept][simulate]") {
  const MinimalOscillator model;
  const Eigen::Vector2d x0(1.0, 0.0);
  SimulateOptions opt;
  opt.method = Method::rk45;
  opt.t_final = 3.0;
  opt.dt = 0.1;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const auto tr = simulate(model, x0, constant_input(MinimalOscillator::Input(0.0)), opt);
  REQUIRE(tr.status == Status::success);
  REQUIRE(tr.t.size() == 31);
  for (Eigen::Index i = 0; i < tr.t.size(); ++i)
    CHECK((tr.x.row(i).transpose() - oscillator_solution(1.0, 0.0, tr.t[i])).cwiseAbs().maxCoeff() < 1e-8);
  CHECK(tr.stats.reinits == 0);  // a constant input never restarts

  // The first downward zero crossing of the position, at t = pi / (2 omega), ends the run.
  opt.events.push_back(Event::crossing("zero", 0, 0.0, -1));
  const auto te = simulate(model, x0, constant_input(MinimalOscillator::Input(0.0)), opt);
  REQUIRE(te.status == Status::event);
  REQUIRE(te.events.size() == 1);
  const double t_zero = 3.14159265358979323846 / (2.0 * kOmega);
  CHECK(std::abs(te.events[0].t - t_zero) < 1e-8);
  STATIC_REQUIRE(decltype(te.events[0].x)::RowsAtCompileTime == 2);
  CHECK(std::abs(te.events[0].x[0]) < 1e-8);
  CHECK(te.t[te.t.size() - 1] == te.events[0].t);

  // A force switched on at t = 1 (a declared breakpoint): the solver stops there and restarts once.
  opt.events.clear();
  const auto ts = simulate(model, x0, ForceStep{}, opt);
  REQUIRE(ts.status == Status::success);
  CHECK(ts.stats.reinits == 1);
  CHECK(ts.stats.input_updates == 2);
  // From t = 1 on, the forced motion from x(1): p = c + (p1 - c) cos(w tau) + v1 / w sin(w tau).
  const Eigen::Vector2d x1 = oscillator_solution(1.0, 0.0, 1.0);
  const double c = 1.0 / (kOmega * kOmega), tau = 2.0;  // at t_final = 3
  const double p3 = c + (x1[0] - c) * std::cos(kOmega * tau) + x1[1] / kOmega * std::sin(kOmega * tau);
  CHECK(std::abs(ts.x(ts.t.size() - 1, 0) - p3) < 1e-8);

  // The same input whose piecewise_constant() says yes at run time is that schedule, bit for bit;
  // saying no, it is sampled every dt like a feedback law (and never restarts at t = 1 for it).
  const auto tp = simulate(model, x0, SwitchableStep{}, opt);
  CHECK(tp.stats.input_updates == 2);
  CHECK(tp.x == ts.x);
  SwitchableStep law;
  law.piecewise = false;
  const auto tl = simulate(model, x0, law, opt);
  REQUIRE(tl.status == Status::success);
  CHECK(tl.stats.input_updates == static_cast<long>(std::lround(opt.t_final / opt.dt)));
  CHECK(std::abs(tl.x(tl.t.size() - 1, 0) - p3) < 1e-6);
}

TEST_CASE("concept: simulate checks a minimal model's initial state without names or a singularity", "[concept]") {
  const MinimalOscillator model;
  SimulateOptions opt;
  try {
    simulate(model, Eigen::Vector2d(0.0, std::nan("")), constant_input(MinimalOscillator::Input(0.0)), opt);
    FAIL("a non-finite x0 was accepted");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()) == "simulate: initial state component x[1] is not finite");
  }
  // A run that blows up is stopped: here the input overflows first, and a model without a rotor
  // limit still refuses a non-finite input (InputCheck), naming it.
  auto blow_up = [](double, const Eigen::Vector2d& x) { return MinimalOscillator::Input(1e300 * (1.0 + x[0] * x[0])); };
  opt.t_final = 1.0;
  const auto tr = simulate(model, Eigen::Vector2d(1.0, 0.0), blow_up, opt);
  CHECK(tr.status == Status::infeasible_input);
  CHECK(tr.message.find("non-finite input") != std::string::npos);
  // A state that runs away under a finite input is stopped as non-finite (the only state check such
  // a model has): x'' = -w^2 x + u with u = 1e308 overflows within the first steps.
  auto huge = [](double, const Eigen::Vector2d&) { return MinimalOscillator::Input(1e308); };
  const auto ts = simulate(model, Eigen::Vector2d(1.0, 1e308), huge, opt);
  CHECK(ts.status == Status::non_finite_state);
  CHECK(ts.message.find("the state is no longer finite") != std::string::npos);
}

TEST_CASE("concept: a differentiable toy model is linearised exactly", "[concept][linearize]") {
  const Oscillator<double> model;
  const auto lin = linearize(model, Eigen::Vector2d(0.3, -0.1), Eigen::Matrix<double, 1, 1>(0.2));
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -kOmega * kOmega, 0.0;
  CHECK(lin.A == A);
  CHECK(lin.B == Eigen::Vector2d(0.0, 1.0));
  CHECK(state_jacobian(model, Eigen::Vector2d(0.3, -0.1), Eigen::Matrix<double, 1, 1>(0.2)) == A);
}

#else  // the CVODE executable

TEST_CASE("concept: a toy model runs on CVODE, the exact Jacobian only if it casts to AutoDiff", "[concept][cvode]") {
  const Eigen::Vector2d x0(1.0, 0.0);
  SimulateOptions opt;
  opt.method = Method::cvode_bdf;
  opt.t_final = 3.0;
  opt.dt = 0.5;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.jacobian = Jacobian::finite_difference;
  const MinimalOscillator minimal;
  const auto tr = simulate(minimal, x0, constant_input(MinimalOscillator::Input(0.0)), opt);
  REQUIRE(tr.status == Status::success);
  for (Eigen::Index i = 0; i < tr.t.size(); ++i)
    CHECK((tr.x.row(i).transpose() - oscillator_solution(1.0, 0.0, tr.t[i])).cwiseAbs().maxCoeff() < 1e-7);
  CHECK(tr.stats.rhs_evals_jacobian > 0);  // difference quotients

  opt.jacobian = Jacobian::exact;
  try {
    simulate(minimal, x0, constant_input(MinimalOscillator::Input(0.0)), opt);
    FAIL("jacobian = exact was accepted for a model without cast<T>()");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("use jacobian = fd") != std::string::npos);
  }

  const Oscillator<double> differentiable;
  opt.method = Method::cvode_adams;
  const auto te = simulate(differentiable, x0, constant_input(Oscillator<double>::Input(0.0)), opt);
  REQUIRE(te.status == Status::success);
  CHECK(te.stats.jac_evals > 0);
  CHECK(te.stats.rhs_evals_jacobian == 0);  // the AutoDiff Jacobian, no difference quotients
  CHECK((te.x.bottomRows(1).transpose() - oscillator_solution(1.0, 0.0, 3.0)).cwiseAbs().maxCoeff() < 1e-7);
}

#endif
