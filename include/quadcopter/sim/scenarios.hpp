#pragma once
// The papers' experiments as named scenarios, runnable from C++ (run_scenario) and Python
// (quadcopter.scenarios, `python -m quadcopter run NAME`), built from the same pieces:
//   luukkonen-open-loop       section 3: open-loop climb, roll, pitch and yaw steps from hover
//   luukkonen-pd              section 4: PD stabilisation of altitude and attitude, eq. (23), Table 2
//   luukkonen-feedforward     section 5.1: open-loop inversion of a jounce plan, a=1, b=0.5, c=2 along x
//   luukkonen-integrated-pd   section 5.2: the same plan on x, y and z, tracked with eq. (29)-(30), Table 3
//   luukkonen-checkpoints     Fig. 14: checkpoint flight through a seeded random wind, with replanning
//   tang-phelps-uncontrolled  Tang & Phelps section 3.2.1: their printed linear model, no control
//   tang-phelps-lqr           section 3.2.2: the same with their LQR (Q = I, R = I)
// Not part of <quadcopter/quadcopter.hpp>: the registry compiles simulate() for seven (model, input)
// pairs with every method (about a minute of g++ time) in each unit that includes it. The pieces
// alone (schedules, plans, initial states: paper_setups.hpp) are light and in the umbrella header.
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "../analysis/lqr.hpp"
#include "../control/lqr.hpp"
#include "../control/pd.hpp"
#include "../control/trajectory.hpp"
#include "../models/linear.hpp"
#include "../models/newton_euler.hpp"
#include "../models/tang_phelps.hpp"
#include "../models/wind.hpp"
#include "../params.hpp"
#include "../rotors.hpp"
#include "paper_setups.hpp"
#include "schedule.hpp"
#include "simulate.hpp"

namespace quadcopter {

/// Their LQR with Q = I12, R = I4 on the printed matrices: Omega^2 = Omega_h^2 - K x.
inline LqrController<LinearModel<double>> tang_phelps_lqr_controller(const LinearModel<double>& model) {
  const LqrResult r = lqr(model.A(), model.B(), Eigen::MatrixXd::Identity(12, 12), Eigen::MatrixXd::Identity(4, 4));
  const LqrController<LinearModel<double>>::Gain K = r.K;
  return LqrController<LinearModel<double>>(K, StateVector<double>::Zero(), model.hover_input(),
                                            InputKind::squared_rotor_speeds, model.params().omega_max);
}

// ---- The registry: each scenario is written ONCE, as a build function that hands its model,
// initial state and input to a callback. run_scenario instantiates it with simulate(); the
// bindings with scenario_setup(), which returns the same objects for Python (quadcopter.scenarios
// runs them with the Python simulate). Nothing else lists what a scenario is made of.

/// A scenario's objects, type-erased for the bindings (a fresh input on every call: the
/// checkpoint controller has memory).
using ScenarioModel = std::variant<NewtonEuler<double>, WindyNewtonEuler<double>, LinearModel<double>>;
using ScenarioInput = std::variant<Schedule<double>, ConstantInput<RotorSpeeds<double>>, PdController,
                                   FeedforwardController, IntegratedPdController, CheckpointController,
                                   LqrController<LinearModel<double>>>;
struct ScenarioSetup {
  ScenarioModel model;
  StateVector<double> x0;
  ScenarioInput input;
};

/// A scenario's defaults (what it is, how long, which integrator, how the controller is evaluated)
/// and its two uses, both instantiated from its one build function.
struct ScenarioSpec {
  const char* name;
  const char* description;
  double t_final;
  double dt;
  Method method;
  ControlMode control;
  int record_every;
  Trajectory<double> (*run)(const Params<double>& p, const SimulateOptions& opt);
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
    return fn(WindyNewtonEuler<double>(p, luukkonen_checkpoint_wind()), StateVector<double>::Zero().eval(),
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

template <class S>
Trajectory<double> run(const Params<double>& p, const SimulateOptions& opt) {
  return S::build(p, [&](const auto& model, const StateVector<double>& x0, auto input) {
    return simulate(model, x0, input, opt);
  });
}
template <class S>
ScenarioSetup setup(const Params<double>& p) {
  return S::build(p, [](const auto& model, const StateVector<double>& x0, auto input) {
    return ScenarioSetup{ScenarioModel(model), x0, ScenarioInput(std::move(input))};
  });
}
template <class S>
ScenarioSpec spec(const char* name, const char* description, double t_final, double dt, Method method,
                  ControlMode control, int record_every) {
  return {name, description, t_final, dt, method, control, record_every, &run<S>, &setup<S>};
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

/// Runs a named scenario with the given options (scenario_options(name) for its defaults) on the
/// paper's parameters `p` (Luukkonen's Table 1 by default).
inline Trajectory<double> run_scenario(const std::string& name, const SimulateOptions& opt,
                                       const Params<double>& p = Params<double>{}) {
  return scenario_spec(name).run(p, opt);
}
inline Trajectory<double> run_scenario(const std::string& name) { return run_scenario(name, scenario_options(name)); }

/// The scenario's model, initial state and a fresh input, for callers that run it themselves.
inline ScenarioSetup scenario_setup(const std::string& name, const Params<double>& p = Params<double>{}) {
  return scenario_spec(name).setup(p);
}

}  // namespace quadcopter
