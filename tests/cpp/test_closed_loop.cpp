// Closed-loop ODEs (ControlMode::continuous) with the variable-step methods: the controller inside
// the right-hand side of RK45 and CVODE, against a fine RK4 closed loop; the exact closed-loop
// Newton matrix (AutoDiff through model and controller) against difference quotients; each
// controller's du/dx against central differences; the difference-quotient fallback for a
// controller without one; a saturated closed loop; and what stops a closed-loop run.
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <quadcopter/control/se3.hpp>
#include <quadcopter/cvode.hpp>

#include "test_support.hpp"

using namespace qct;
using Catch::Matchers::Contains;
using quadcopter::ControlMode;
using quadcopter::Method;
using quadcopter::PdController;
using quadcopter::SimulateOptions;
using quadcopter::Status;
using Jac = quadcopter::Controller::InputJacobian;

namespace {

SimulateOptions closed_loop(Method m, double t_final, double rtol = 1e-10) {
  SimulateOptions opt;
  opt.method = m;
  opt.control = ControlMode::continuous;
  opt.t_final = t_final;
  opt.dt = 0.01;
  opt.rtol = rtol;
  opt.atol = 1e-3 * rtol;
  return opt;
}

/// The continuous closed loop by RK4 at a fine step: the reference (its error ~ h^4).
template <class Model, class Ctrl>
State rk4_reference(const Model& model, Ctrl& ctrl, const State& x0, double t_final, double h) {
  SimulateOptions opt;
  opt.method = Method::rk4;
  opt.control = ControlMode::continuous;
  opt.t_final = t_final;
  opt.dt = h;
  opt.record_every = 1000000;
  const auto tr = quadcopter::simulate(model, x0, ctrl, opt);
  REQUIRE(tr.ok());
  return tr.x.row(static_cast<int>(tr.t.size()) - 1).transpose();
}

/// du/dx of any controller by central differences of compute().
Jac central_du_dx(quadcopter::Controller& c, double t, const State& x) {
  Jac J;
  for (int j = 0; j < 12; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    State xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    J.col(j) = (c.compute(t, xp) - c.compute(t, xm)) / (2 * h);
  }
  return J;
}

/// A PD through a plain lambda: no jacobian(), so the closed loop differences it.
struct PlainPd {
  PdController pd;
  Input operator()(double t, const State& x) { return pd.compute(t, x); }
};

}  // namespace

TEST_CASE("Continuous control runs inside the right-hand side of rk45 and CVODE", "[closed_loop][cvode]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  const State x0 = quadcopter::luukkonen_pd_initial_state();
  PdController pd(p);
  const double t_final = 3.0;
  const State ref = rk4_reference(model, pd, x0, t_final, 2.5e-4);
  for (Method m : {Method::rk45, Method::cvode_bdf, Method::cvode_adams}) {
    CAPTURE(quadcopter::to_string(m));
    const auto tr = quadcopter::simulate(model, x0, pd, closed_loop(m, t_final));
    REQUIRE(tr.status == Status::success);
    CHECK(rel_err(State(tr.x.row(static_cast<int>(tr.t.size()) - 1).transpose()), ref) < 1e-8);
    CHECK(tr.stats.reinits == 0);  // one ODE: no zero-order-hold restarts
    CHECK(tr.stats.input_updates >= tr.stats.rhs_evals - tr.stats.rhs_evals_jacobian);
    // The recorded input is the controller's at each sample.
    const int k = static_cast<int>(tr.t.size()) / 2;
    CHECK(rel_err(Input(tr.u.row(k).transpose()), pd.compute(tr.t[k], tr.x.row(k).transpose())) < 1e-15);
  }
}

TEST_CASE("Sampled control stays a zero-order hold with the variable-step methods", "[closed_loop][cvode]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  PdController pd(p);
  SimulateOptions opt = closed_loop(Method::cvode_bdf, 1.0, 1e-8);
  opt.control = ControlMode::sampled;
  opt.control_dt = 0.01;
  const auto tr = quadcopter::simulate(model, quadcopter::luukkonen_pd_initial_state(), pd, opt);
  REQUIRE(tr.ok());
  CHECK(tr.stats.input_updates == 100);  // t = 0, 0.01, ..., 0.99
  CHECK(tr.stats.reinits == 99);
}

TEST_CASE("Each controller's du/dx is its law's derivative", "[closed_loop]") {
  const Params<double> p;
  State x = quadcopter::luukkonen_pd_initial_state();
  x.segment<3>(quadcopter::idx::body_rates) << 0.1, -0.2, 0.05;
  x.segment<3>(quadcopter::idx::velocity) << 0.3, -0.1, 0.2;
  Jac J;
  SECTION("PD") {
    PdController c(p);
    REQUIRE(quadcopter::input_jacobian(c, 0.0, x, J));
    CHECK((J - central_du_dx(c, 0.0, x)).cwiseAbs().maxCoeff() < 1e-5 * std::max(1.0, J.cwiseAbs().maxCoeff()));
    CHECK(J.cwiseAbs().maxCoeff() > 1.0);
  }
  SECTION("LQR, both input kinds") {
    using Lqr = quadcopter::LqrController<NewtonEuler<double>>;
    Lqr::Gain K;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 12; ++j) K(i, j) = 3.0 * std::sin(1.0 + i + 0.7 * j);  // any gain
    const Input w_h = NewtonEuler<double>(p).hover_input();
    for (auto kind : {quadcopter::InputKind::rotor_speeds, quadcopter::InputKind::squared_rotor_speeds}) {
      Lqr c(kind == quadcopter::InputKind::rotor_speeds ? K : Lqr::Gain(1e3 * K), State::Zero(), w_h, kind,
            p.omega_max);
      State xl = 0.01 * x;
      REQUIRE(quadcopter::input_jacobian(c, 0.0, xl, J));
      CHECK((J - central_du_dx(c, 0.0, xl)).cwiseAbs().maxCoeff() < 1e-5 * J.cwiseAbs().maxCoeff());
      if (kind == quadcopter::InputKind::rotor_speeds) CHECK((J + K).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
  SECTION("integrated PD") {
    quadcopter::IntegratedPdController c(p, quadcopter::luukkonen_integrated_pd_plan());
    State xi = State::Zero();
    xi << 0.1, -0.05, 0.2, 0.3, 0.1, -0.1, 0.05, -0.04, 0.1, 0.2, -0.1, 0.05;
    REQUIRE(quadcopter::input_jacobian(c, 2.0, xi, J));
    CHECK((J - central_du_dx(c, 2.0, xi)).cwiseAbs().maxCoeff() < 1e-5 * J.cwiseAbs().maxCoeff());
  }
  SECTION("feedforward: a function of time only") {
    quadcopter::FeedforwardController c(p, quadcopter::luukkonen_feedforward_plan());
    REQUIRE(quadcopter::input_jacobian(c, 2.0, x, J));
    CHECK(J.isZero(0.0));
    CHECK(central_du_dx(c, 2.0, x).isZero(0.0));
  }
}

TEST_CASE("The closed-loop Newton matrix is df/dx of model(x, u(t, x))", "[closed_loop]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  State x = quadcopter::luukkonen_pd_initial_state();
  x.segment<3>(quadcopter::idx::body_rates) << 0.1, -0.2, 0.05;
  PdController pd(p);
  PlainPd plain{PdController(p)};
  const quadcopter::detail::InputRhs<NewtonEuler<double>, PdController> sys(model, pd, true);
  const quadcopter::detail::InputRhs<NewtonEuler<double>, PlainPd> plain_sys(model, plain, true);
  Eigen::Matrix<double, 12, 12> A, A_plain, A_fd;
  REQUIRE(sys.jacobian(0.0, x, Input::Zero(), A));
  REQUIRE(plain_sys.jacobian(0.0, x, Input::Zero(), A_plain));  // the controller differenced
  for (int j = 0; j < 12; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    State xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    A_fd.col(j) = (sys.derivative(0.0, xp, Input::Zero()) - sys.derivative(0.0, xm, Input::Zero())) / (2 * h);
  }
  const double scale = A.cwiseAbs().maxCoeff();
  CHECK((A - A_fd).cwiseAbs().maxCoeff() < 1e-6 * scale);
  CHECK((A_plain - A).cwiseAbs().maxCoeff() < 1e-6 * scale);
  // The controller's feedback is in it: the open-loop df/dx differs.
  CHECK((A - quadcopter::state_jacobian(model, x, pd.compute(0.0, x))).cwiseAbs().maxCoeff() > 1.0);
  CHECK_FALSE(sys.failed());
}

TEST_CASE("CVODE's closed loop with the exact, the differenced-controller and CVODE's own Jacobian agree",
          "[closed_loop][cvode]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  const State x0 = quadcopter::luukkonen_pd_initial_state();
  PdController pd(p);
  PlainPd plain{PdController(p)};
  SimulateOptions opt = closed_loop(Method::cvode_bdf, 3.0);
  const auto exact = quadcopter::simulate(model, x0, pd, opt);
  const auto fd_controller = quadcopter::simulate(model, x0, plain, opt);
  opt.jacobian = quadcopter::Jacobian::finite_difference;
  const auto fd = quadcopter::simulate(model, x0, pd, opt);
  REQUIRE((exact.ok() && fd_controller.ok() && fd.ok()));
  const State xe = exact.x.row(static_cast<int>(exact.t.size()) - 1).transpose();
  CHECK(rel_err(State(fd_controller.x.row(static_cast<int>(fd_controller.t.size()) - 1).transpose()), xe) < 1e-8);
  CHECK(rel_err(State(fd.x.row(static_cast<int>(fd.t.size()) - 1).transpose()), xe) < 1e-8);
  CHECK(exact.stats.rhs_evals_jacobian == 0);
  CHECK(fd.stats.rhs_evals_jacobian > 0);
}

TEST_CASE("A saturated closed loop: the kinks of the allocation are integrated to tolerance", "[closed_loop][cvode]") {
  Params<double> p;
  p.omega_max = 700.0;  // hover is ~620 rad/s: the PD's corrections saturate
  const NewtonEuler<double> model(p);
  State x0 = State::Zero();
  x0[quadcopter::idx::z] = 0.0;
  x0.segment<3>(quadcopter::idx::euler) << 0.5, -0.4, 0.6;
  PdController pd(p, quadcopter::PdGains{}, 1.0);
  const double t_final = 3.0;
  const State ref = rk4_reference(model, pd, x0, t_final, 1e-4);
  for (Method m : {Method::rk45, Method::cvode_bdf}) {
    CAPTURE(quadcopter::to_string(m));
    const auto tr = quadcopter::simulate(model, x0, pd, closed_loop(m, t_final, 1e-9));
    REQUIRE(tr.status == Status::success);
    // It did saturate: some rotor at its limit or stopped over part of the run.
    CHECK((tr.u.array() >= p.omega_max - 1e-9).any());
    CHECK(rel_err(State(tr.x.row(static_cast<int>(tr.t.size()) - 1).transpose()), ref) < 1e-6);
  }
}

TEST_CASE("What stops a closed-loop run", "[closed_loop][cvode]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  const State x0 = quadcopter::luukkonen_pd_initial_state();
  for (Method m : {Method::rk45, Method::cvode_bdf}) {
    CAPTURE(quadcopter::to_string(m));
    SECTION(std::string("an infeasible command keeps the samples so far: ") + quadcopter::to_string(m)) {
      PdController pd(p);
      auto bad = [&](double t, const State& x) {
        Input u = pd.compute(t, x);
        if (t > 0.5) u[2] = std::nan("");
        return u;
      };
      const auto tr = quadcopter::simulate(model, x0, bad, closed_loop(m, 2.0, 1e-8));
      CHECK(tr.status == Status::infeasible_input);
      CHECK_THAT(tr.message, Contains("rotor 3"));
      CHECK(tr.t[static_cast<int>(tr.t.size()) - 1] > 0.4);
      CHECK(tr.t[static_cast<int>(tr.t.size()) - 1] <= 0.5 + 1e-12);
      CHECK(tr.x.allFinite());
      // It gives up near t = 0.5 s, not after max_steps steps that no longer move t (CVODE's floor
      // on the step size, 16 eps t_final as RK45's: 10^6 steps and 14 s before it).
      CAPTURE(tr.stats.steps, tr.stats.rhs_evals);
      CHECK(tr.stats.steps < 2000);
    }
  }
  SECTION("an exception from the controller ends the run with the samples so far") {
    // Every method and both control modes: Status::input_error, the trajectory up to the last state
    // reached before the throw (continuous: before t = 0.25 s; sampled every 0.01 s: the state at
    // the sample t = 0.26 s that threw), and the exception itself in Trajectory::error.
    for (Method m : {Method::rk4, Method::rk45, Method::cvode_bdf, Method::cvode_adams})
      for (ControlMode mode : {ControlMode::continuous, ControlMode::sampled}) {
        CAPTURE(quadcopter::to_string(m), mode == ControlMode::continuous);
        long calls = 0;
        auto boom = [&](double t, const State& x) -> Input {
          ++calls;
          if (t > 0.25) throw std::runtime_error("controller failed");
          return PdController(p).compute(t, x);
        };
        SimulateOptions opt = closed_loop(m, 1.0, 1e-8);
        opt.control = mode;
        const auto tr = quadcopter::simulate(model, x0, boom, opt);
        CHECK(tr.status == Status::input_error);
        CHECK_THAT(tr.message, Contains("the input threw at t = ") && Contains("controller failed"));
        REQUIRE(tr.t.size() >= 2);
        const double t_last = tr.t[tr.t.size() - 1];
        CHECK(t_last > 0.2);
        CHECK(t_last <= 0.26 + 1e-9);
        for (Eigen::Index i = 1; i < tr.t.size(); ++i) CHECK(tr.t[i] > tr.t[i - 1]);
        CHECK(tr.x.allFinite());
        CHECK(tr.u.allFinite());
        REQUIRE(tr.error);
        CHECK_THROWS_WITH(std::rethrow_exception(tr.error), "controller failed");
        CHECK(calls > 1);
      }
    // Thrown by the very first sample: one sample, at t = 0, with no input applied (NaN).
    auto at_once = [](double, const State&) -> Input { throw std::invalid_argument("no"); };
    const auto tr = quadcopter::simulate(model, x0, at_once, closed_loop(Method::rk45, 1.0));
    CHECK(tr.status == Status::input_error);
    REQUIRE(tr.t.size() == 1);
    CHECK(tr.t[0] == 0.0);
    CHECK(tr.u.array().isNaN().all());
  }
  SECTION("a controller with memory must be sampled") {
    quadcopter::CheckpointController c(p, quadcopter::luukkonen_checkpoints());
    CHECK_THROWS_WITH(quadcopter::simulate(model, State::Zero(), c, closed_loop(Method::cvode_bdf, 1.0)),
                      Contains("has memory"));
  }
}

TEST_CASE("A continuous schedule still restarts at its breakpoints", "[closed_loop][cvode]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  const auto sched = quadcopter::luukkonen_open_loop_schedule(p);
  SimulateOptions opt = closed_loop(Method::cvode_bdf, 2.0, 1e-9);
  const auto cont = quadcopter::simulate(model, State::Zero(), sched, opt);
  opt.control = ControlMode::sampled;
  const auto held = quadcopter::simulate(model, State::Zero(), sched, opt);
  REQUIRE((cont.ok() && held.ok()));
  CHECK(rel_err(State(cont.x.row(static_cast<int>(cont.t.size()) - 1).transpose()), State(held.x.row(static_cast<int>(held.t.size()) - 1).transpose())) < 1e-7);
  CHECK(cont.stats.reinits >= 1);
}

TEST_CASE("A continuous closed loop stops at the controller's stop times", "[closed_loop][cvode]") {
  // Section 5.1's plan: pieces of b, 2b, b, c, b, 2b, b (b = 0.5 s, c = 2 s) from t = 0.
  const Params<double> p;
  const NewtonEuler<double> model(p);
  const auto plan = quadcopter::luukkonen_feedforward_plan();
  const std::vector<double> expected{0.0, 0.5, 1.5, 2.0, 4.0, 4.5, 5.5, 6.0};
  REQUIRE(plan.breakpoints().size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) CHECK(plan.breakpoints()[i] == Approx(expected[i]).margin(1e-15));
  quadcopter::FeedforwardController ff(p, plan);
  quadcopter::IntegratedPdController ipd(p, plan);
  CHECK(ff.stop_times() == plan.breakpoints());
  CHECK(ipd.stop_times() == plan.breakpoints());
  CHECK(PdController(p).stop_times().empty());

  for (Method m : {Method::rk45, Method::cvode_bdf, Method::cvode_adams}) {
    CAPTURE(quadcopter::to_string(m));
    SimulateOptions opt = closed_loop(m, 5.0, 1e-10);
    opt.dt = 0.0;  // one sample per step: the steps end at every stop time in (0, t_final)
    const auto tr = quadcopter::simulate(model, State::Zero(), ipd, opt);
    REQUIRE(tr.ok());
    CHECK(tr.stats.reinits == 5);  // 0.5, 1.5, 2, 4, 4.5
    for (double tb : {0.5, 1.5, 2.0, 4.0, 4.5}) {
      bool hit = false;
      for (Eigen::Index i = 0; i < tr.t.size(); ++i) hit = hit || tr.t[i] == tb;
      CHECK(hit);
    }
  }
  // The flip's command jumps at its start and end: the attitude mode holds on [t_start, t_end).
  const auto flip = std::make_shared<quadcopter::FlipReference>(quadcopter::Vector3<double>(0, 0, 1), 1.0, 0.5, 2 * p.m * p.g);
  quadcopter::AttitudeCommand<double> cmd;
  CHECK(flip->attitude(1.0, cmd));
  CHECK_FALSE(flip->attitude(1.5, cmd));
  CHECK(quadcopter::Se3Controller(p, flip).stop_times() == std::vector<double>{1.0, 1.5});
}

TEST_CASE("Continuous rk45 on a float model", "[closed_loop]") {
  const NewtonEuler<float> model(Params<double>{}.cast<float>());
  const Params<float> pf = Params<double>{}.cast<float>();
  auto pd = [&](float, const quadcopter::StateVector<float>& x) {
    return quadcopter::pd_rotor_speeds(pf, quadcopter::PdGains{}, quadcopter::PdSetpoint{}, x);
  };
  quadcopter::StateVector<float> x0 = quadcopter::luukkonen_pd_initial_state().cast<float>();
  SimulateOptions opt = closed_loop(Method::rk45, 2.0, 1e-5);
  const auto tr = quadcopter::simulate(model, x0, pd, opt);
  REQUIRE(tr.ok());
  PdController pd_double{Params<double>{}};
  const auto ref = quadcopter::simulate(NewtonEuler<double>(Params<double>{}), quadcopter::luukkonen_pd_initial_state(),
                                        pd_double, closed_loop(Method::rk45, 2.0, 1e-10));
  const State xf = tr.x.row(tr.x.rows() - 1).transpose().cast<double>();
  CHECK(rel_err(xf, State(ref.x.row(ref.x.rows() - 1).transpose())) < 1e-4);
}
