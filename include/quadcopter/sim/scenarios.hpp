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
#include "schedule.hpp"
#include "simulate.hpp"

namespace quadcopter {

/// Rotor-speed steps of the section-3 manoeuvre [rad/s], added to and taken from the hover speed.
/// The paper prints no values; these reproduce its reported outcomes (docs/errata.md, section 3).
struct OpenLoopSteps {
  double climb = 53.0;  ///< all rotors +climb for 0.25 s, then -climb for 0.25 s
  double roll = 20.5;   ///< rotor 4 up and rotor 2 down, then the reverse
  double pitch = 20.0;  ///< rotor 3 up and rotor 1 down, then the reverse
  double yaw = 47.0;    ///< rotors 1, 3 up and 2, 4 down, then the reverse
};

/// Phase length of the section-3 manoeuvre [s]; the whole run is 8 phases = 2 s.
inline constexpr double kOpenLoopPhase = 0.25;

inline Schedule<double> luukkonen_open_loop_schedule(const Params<double>& p,
                                                     const OpenLoopSteps& d = OpenLoopSteps{}) {
  p.validate();
  const double h = hover_speed(p);
  Schedule<double>::Table w(9, 4);
  w << h + d.climb, h + d.climb, h + d.climb, h + d.climb,  // climb
      h - d.climb, h - d.climb, h - d.climb, h - d.climb,   // stop the climb
      h, h - d.roll, h, h + d.roll,                         // roll: 4 up, 2 down
      h, h + d.roll, h, h - d.roll,                         // stop the roll
      h - d.pitch, h, h + d.pitch, h,                       // pitch: 3 up, 1 down
      h + d.pitch, h, h - d.pitch, h,                       // stop the pitch
      h + d.yaw, h - d.yaw, h + d.yaw, h - d.yaw,           // yaw: 1, 3 up, 2, 4 down
      h - d.yaw, h + d.yaw, h - d.yaw, h + d.yaw,           // stop the yaw
      h, h, h, h;                                           // hover
  std::vector<double> t(9);
  for (int i = 0; i < 9; ++i) t[i] = kOpenLoopPhase * i;
  return Schedule<double>(std::move(t), std::move(w));
}

/// Section 4's initial condition: xi = (0, 0, 1) m, eta = (10, 10, 10) deg, at rest.
inline StateVector<double> luukkonen_pd_initial_state() {
  StateVector<double> x = StateVector<double>::Zero();
  x[idx::z] = 1.0;
  x.segment<3>(idx::euler).setConstant(10.0 * 3.14159265358979323846 / 180.0);
  return x;
}

/// Section 5.1's plan: eq. (28) jounce with a = 1, b = 0.5, c = 2 along x, from rest at the origin.
inline JounceTrajectory luukkonen_feedforward_plan() {
  return JounceTrajectory({JounceAxis(1.0, 0.5, 2.0), JounceAxis(), JounceAxis()}, Vector3<double>::Zero());
}

/// Section 5.2's plan: "for all positions x, y and z and their derivatives the values are same as
/// in Figure 10", i.e. the section 5.1 plan (x moves, y and z stay at zero). (The same profile on
/// all three axes is unstable with Table 3's y gain, K_yP = 8.55: docs/errata.md, E10.)
inline JounceTrajectory luukkonen_integrated_pd_plan() { return luukkonen_feedforward_plan(); }

/// Fig. 14: start at the origin, three checkpoints, the final destination (same altitude). The
/// paper prints no coordinates; these make a zig-zag like its figure.
inline std::vector<Vector3<double>> luukkonen_checkpoints() {
  return {{2.0, 1.0, 0.0}, {4.0, -1.0, 0.0}, {6.0, 1.0, 0.0}, {8.0, 0.0, 0.0}};
}
inline constexpr std::uint64_t kCheckpointWindSeed = 2011;
/// The unmodelled forces of the checkpoint flight: mean 0.01 N, gusts up to 0.015 N (the weight is
/// 4.6 N). Strong enough that a leg misses its checkpoint and is replanned, weak enough to arrive.
inline WindField luukkonen_checkpoint_wind(std::uint64_t seed = kCheckpointWindSeed) {
  return WindField::random(seed, 0.01, 0.015, 4.0);
}

/// Tang & Phelps' printed linear model (Appendix A) on squared rotor speeds, around hover.
inline LinearModel<double> tang_phelps_printed_model(const Params<double>& p = Params<double>{}) {
  const TangPhelpsPrintedLinearization lin = tang_phelps_printed_linearization(true);
  return LinearModel<double>(lin.A, lin.B, InputKind::squared_rotor_speeds, p);
}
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
