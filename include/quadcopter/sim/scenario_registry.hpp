#pragma once
// The named scenarios' registry (the papers' experiments and this engine's own SE(3) scenarios): each
// one's build function (model, initial state, input), its settings and scenario_setup(), which hands
// a scenario's objects to a caller that runs them itself (the Python package runs them with its own
// simulate). Light: nothing here instantiates simulate(); run_scenario / run_scenario_any are in
// scenarios.hpp, which includes this file and compiles simulate() for every scenario's (model,
// input) pair (about a minute of g++ time in each unit that includes it).
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "../analysis/linear_analysis.hpp"
#include "../control/lqr.hpp"
#include "../control/pd.hpp"
#include "../control/se3.hpp"
#include "../control/trajectory_tracking.hpp"
#include "../models/linear.hpp"
#include "../models/newton_euler.hpp"
#include "../models/newton_euler_quaternion.hpp"
#include "../models/tang_phelps.hpp"
#include "../models/wind_field.hpp"
#include "../params.hpp"
#include "../rotors.hpp"
#include "input.hpp"
#include "options.hpp"
#include "paper_setups.hpp"
#include "schedule.hpp"

namespace quadcopter {

/// Their LQR with Q = I12, R = I4 on the printed matrices: Omega^2 = Omega_h^2 - K x.
inline LqrController<LinearModel<double>> tang_phelps_lqr_controller(const LinearModel<double>& model) {
  const LqrResult r = lqr(model.A(), model.B(), Eigen::MatrixXd::Identity(12, 12), Eigen::MatrixXd::Identity(4, 4));
  const LqrController<LinearModel<double>>::Gain K = r.K;
  return LqrController<LinearModel<double>>(K, StateVector<double>::Zero(), model.hover_input(),
                                            InputKind::squared_rotor_speeds, model.params().omega_max);
}

// ---- This engine's own SE(3) scenarios (not the papers'): their references, as data.

/// se3-flip: hold (0, 0, 2) m; from t = 1 s, a full 360 deg roll about x_B in 0.5 s (attitude mode,
/// quintic angle, rest to rest) at twice the hover thrust, 2 m g; then the position loop brings the
/// drone back. (Slower or weaker flips fall further: 0.8 s at m g loses 1.8 m; at 0.5 m g the lower
/// rotors stop and the attitude is lost. docs/motors-and-se3.md has the table.)
inline std::shared_ptr<const FlipReference> se3_flip_reference(const Params<double>& p) {
  return std::make_shared<const FlipReference>(Vector3<double>(0, 0, 2), 1.0, 0.5, 2.0 * p.m * p.g,
                                               Vector3<double>::UnitX());
}
/// se3-figure-eight: x = 1.5 sin(w t), y = 0.5 sin(2 w t), z = 1 m, period 4 s (up to 2.8 m/s).
inline std::shared_ptr<const LemniscateReference> se3_figure_eight_reference() {
  return std::make_shared<const LemniscateReference>(Vector3<double>(0, 0, 1), 1.5, 1.0, 4.0);
}

// ---- The registry: each scenario is written ONCE, as a build function that hands its model,
// initial state and input to a callback. run_scenario instantiates it with simulate(); the
// bindings with scenario_setup(), which returns the same objects for Python (quadcopter.scenarios
// runs them with the Python simulate). Nothing else lists what a scenario is made of.

/// A scenario's objects, type-erased for the bindings (a fresh input on every call: the
/// checkpoint controller has memory).
using ScenarioModel =
    std::variant<NewtonEuler<double>, NewtonEulerInWindField<double>, LinearModel<double>, NewtonEulerQuaternion<double>>;
using ScenarioInput = std::variant<Schedule<double>, ConstantInput<RotorSpeeds<double>>, PdController,
                                   FeedforwardController, IntegratedPdController, CheckpointController,
                                   LqrController<LinearModel<double>>, Se3Controller>;
struct ScenarioSetup {
  ScenarioModel model;
  Eigen::VectorXd x0;  ///< 12 states, or 13 for NewtonEulerQuaternion
  ScenarioInput input;
};

/// A scenario's defaults (what it is, how long, which integrator, how the controller is evaluated),
/// its setup and its build type's place in scenario::All (run_scenario_any runs it by that index).
struct ScenarioSpec {
  const char* name;
  const char* description;
  double t_final;
  double dt;
  Method method;
  ControlMode control;
  int record_every;
  int states;  ///< the model's state count: 12, or 13 (NewtonEulerQuaternion)
  std::size_t index;  ///< S's position in scenario::All
  ScenarioSetup (*setup)(const Params<double>& p);
};

namespace scenario {

struct LuukkonenOpenLoop {
  template <class Fn>
  static auto build(const Params<double>& p, Fn&& fn) {
    return fn(NewtonEuler<double>(p), StateVector<double>::Zero().eval(), luukkonen_open_loop_schedule(p));
  }
};
struct LuukkonenPd {
  template <class Fn>
  static auto build(const Params<double>& p, Fn&& fn) {
    return fn(NewtonEuler<double>(p), luukkonen_pd_initial_state(), PdController(p));
  }
};
struct LuukkonenFeedforward {
  template <class Fn>
  static auto build(const Params<double>& p, Fn&& fn) {
    return fn(NewtonEuler<double>(p), StateVector<double>::Zero().eval(),
              FeedforwardController(p, luukkonen_feedforward_plan()));
  }
};
struct LuukkonenIntegratedPd {
  template <class Fn>
  static auto build(const Params<double>& p, Fn&& fn) {
    return fn(NewtonEuler<double>(p), StateVector<double>::Zero().eval(),
              IntegratedPdController(p, luukkonen_integrated_pd_plan()));
  }
};
struct LuukkonenCheckpoints {
  template <class Fn>
  static auto build(const Params<double>& p, Fn&& fn) {
    return fn(NewtonEulerInWindField<double>(p, luukkonen_checkpoint_wind()), StateVector<double>::Zero().eval(),
              CheckpointController(p, luukkonen_checkpoints()));
  }
};
struct TangPhelpsUncontrolled {
  template <class Fn>
  static auto build(const Params<double>& p, Fn&& fn) {
    const LinearModel<double> lin = tang_phelps_printed_model(p);
    return fn(lin, tang_phelps_printed_linearization(true).x0, constant_input(lin.hover_input()));
  }
};
struct TangPhelpsLqr {
  template <class Fn>
  static auto build(const Params<double>& p, Fn&& fn) {
    const LinearModel<double> lin = tang_phelps_printed_model(p);
    return fn(lin, tang_phelps_printed_linearization(true).x0, tang_phelps_lqr_controller(lin));
  }
};
struct Se3Flip {
  template <class Fn>
  static auto build(const Params<double>& p, Fn&& fn) {
    const NewtonEulerQuaternion<double> model(p);
    return fn(model, model.hover_state(Vector3<double>(0, 0, 2)), Se3Controller(p, se3_flip_reference(p)));
  }
};
struct Se3FigureEight {
  template <class Fn>
  static auto build(const Params<double>& p, Fn&& fn) {
    const NewtonEulerQuaternion<double> model(p);
    return fn(model, model.hover_state(Vector3<double>(0, 0, 1)), Se3Controller(p, se3_figure_eight_reference()));
  }
};

template <class S>
ScenarioSetup setup(const Params<double>& p) {
  return S::build(p, [](const auto& model, const auto& x0, auto input) {
    return ScenarioSetup{ScenarioModel(model), Eigen::VectorXd(x0), ScenarioInput(std::move(input))};
  });
}
/// Every scenario's build type, once; scenario_specs() gives each its settings, scenarios.hpp
/// instantiates simulate() for each (a spec whose type is missing here does not compile).
template <class... S>
struct List {};
using All = List<LuukkonenOpenLoop, LuukkonenPd, LuukkonenFeedforward, LuukkonenIntegratedPd, LuukkonenCheckpoints,
                 TangPhelpsUncontrolled, TangPhelpsLqr, Se3Flip, Se3FigureEight>;
template <class S, class L>
struct IndexOf;
template <class S, class... Rest>
struct IndexOf<S, List<S, Rest...>> : std::integral_constant<std::size_t, 0> {};
template <class S, class Head, class... Rest>
struct IndexOf<S, List<Head, Rest...>> : std::integral_constant<std::size_t, 1 + IndexOf<S, List<Rest...>>::value> {};

/// The state count of scenario S's model, read from its build function's types (nothing is built).
struct StatesOf {
  template <class M, class X0, class In>
  std::integral_constant<int, M::kStates> operator()(const M&, const X0&, const In&) const {
    return {};
  }
};
template <class S>
ScenarioSpec spec(const char* name, const char* description, double t_final, double dt, Method method,
                  ControlMode control, int record_every) {
  constexpr int states = decltype(S::build(std::declval<const Params<double>&>(), StatesOf{}))::value;
  return {name, description, t_final, dt, method, control, record_every, states, IndexOf<S, All>::value, &setup<S>};
}

}  // namespace scenario

inline const std::vector<ScenarioSpec>& scenario_specs() {
  using namespace scenario;
  static const std::vector<ScenarioSpec> specs = {
      spec<LuukkonenOpenLoop>(
          "luukkonen-open-loop", "Luukkonen (2011) section 3: open-loop manoeuvre from hover (climb, roll, pitch, yaw)",
          2.0, 1e-4, Method::rk4, ControlMode::sampled, 1),
      spec<LuukkonenPd>(
          "luukkonen-pd", "Luukkonen (2011) section 4: PD stabilisation from z = 1 m, angles 10 deg (eq. 23, Table 2)",
          10.0, 1e-3, Method::rk4, ControlMode::continuous, 1),
      spec<LuukkonenFeedforward>(
          "luukkonen-feedforward",
          "Luukkonen (2011) section 5.1: open-loop inversion of a jounce plan along x (a=1, b=0.5, c=2)", 8.0, 1e-3,
          Method::rk4, ControlMode::continuous, 1),
      spec<LuukkonenIntegratedPd>(
          "luukkonen-integrated-pd",
          "Luukkonen (2011) section 5.2: integrated PD tracking the section 5.1 plan (eq. 29-30, Table 3)", 12.0, 1e-3,
          Method::rk4, ControlMode::continuous, 1),
      spec<LuukkonenCheckpoints>(
          "luukkonen-checkpoints", "Luukkonen (2011) Fig. 14: checkpoint flight through seeded random wind, replanning",
          30.0, 1e-3, Method::rk4, ControlMode::sampled, 10),
      spec<TangPhelpsUncontrolled>(
          "tang-phelps-uncontrolled",
          "Tang & Phelps (2017) section 3.2.1: printed linear model from y = 1 m, psi = 45 deg, no control", 10.0,
          1e-3, Method::rk4, ControlMode::continuous, 20),
      spec<TangPhelpsLqr>(
          "tang-phelps-lqr", "Tang & Phelps (2017) section 3.2.2: printed linear model with their LQR (Q = I, R = I)",
          10.0, 1e-3, Method::rk4, ControlMode::continuous, 20),
      spec<Se3Flip>(
          "se3-flip",
          "This engine's own (not the papers'): a 360 deg roll flip on the quaternion model, SE(3) controller "
          "(Lee, Leok & McClamroch 2010), hover to hover",
          5.0, 1e-3, Method::rk4, ControlMode::continuous, 1),
      spec<Se3FigureEight>(
          "se3-figure-eight",
          "This engine's own (not the papers'): SE(3) tracking (Lee, Leok & McClamroch 2010) of a figure-eight "
          "on the quaternion model, from hover",
          12.0, 1e-3, Method::rk4, ControlMode::continuous, 1),
  };
  return specs;
}

inline std::string scenario_name_list() {
  std::string s;
  for (const auto& sp : scenario_specs()) s += (s.empty() ? "" : ", ") + std::string(sp.name);
  return s;
}

/// The spec of a scenario; std::invalid_argument listing the valid names otherwise.
inline const ScenarioSpec& scenario_spec(const std::string& name) {
  for (const auto& sp : scenario_specs())
    if (name == sp.name) return sp;
  throw std::invalid_argument("unknown scenario '" + name + "'; valid scenarios: " + scenario_name_list());
}

/// The scenario's default simulation options (change any, then pass them to run_scenario).
inline SimulateOptions scenario_options(const std::string& name) {
  const ScenarioSpec& sp = scenario_spec(name);
  SimulateOptions o;
  o.t_final = sp.t_final;
  o.dt = sp.dt;
  o.method = sp.method;
  o.control = sp.control;
  o.record_every = sp.record_every;
  return o;
}

/// The scenario's model, initial state and a fresh input, for callers that run it themselves.
inline ScenarioSetup scenario_setup(const std::string& name, const Params<double>& p = Params<double>{}) {
  return scenario_spec(name).setup(p);
}

}  // namespace quadcopter
