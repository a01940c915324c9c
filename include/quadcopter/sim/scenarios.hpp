#pragma once
// The papers' experiments and this engine's own SE(3) scenarios as named scenarios, runnable from C++
// (run_scenario, run_scenario_any) and Python (quadcopter.scenarios, `python -m quadcopter run NAME`),
// built from the same pieces:
//   luukkonen-open-loop       section 3: open-loop climb, roll, pitch and yaw steps from hover
//   luukkonen-pd              section 4: PD stabilisation of altitude and attitude, eq. (23), Table 2
//   luukkonen-feedforward     section 5.1: open-loop inversion of a jounce plan, a=1, b=0.5, c=2 along x
//   luukkonen-integrated-pd   section 5.2: the same plan on x, y and z, tracked with eq. (29)-(30), Table 3
//   luukkonen-checkpoints     Fig. 14: checkpoint flight through a seeded random wind, with replanning
//   tang-phelps-uncontrolled  Tang & Phelps section 3.2.1: their printed linear model, no control
//   tang-phelps-lqr           section 3.2.2: the same with their LQR (Q = I, R = I)
//   se3-flip                  not from the papers: a 360 deg roll flip on NewtonEulerQuaternion, flown by
//                             Se3Controller (Lee, Leok & McClamroch 2010) in attitude mode, hover to hover
//   se3-figure-eight          not from the papers: Se3Controller tracking a LemniscateReference on
//                             NewtonEulerQuaternion, from hover at the curve's centre
// Not part of <quadcopter/quadcopter.hpp>: this header compiles simulate() for eight (model, input)
// pairs with every method (about a minute of g++ time) in each unit that includes it (the two SE(3)
// scenarios share one pair). The registry alone (scenario_registry.hpp: specs, builders,
// scenario_setup) compiles no simulation; the pieces (schedules, plans, initial states:
// paper_setups.hpp) are light and in the umbrella header.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <variant>

#include "scenario_registry.hpp"
#include "simulate.hpp"

namespace quadcopter {

/// A scenario's run: the trajectory of its model (12 states, or 13 for the quaternion model).
using QuaternionTrajectory = Trajectory<double, kQuaternionStateSize, kInputSize>;
using ScenarioTrajectory = std::variant<Trajectory<double>, QuaternionTrajectory>;

namespace scenario {

template <class S>
ScenarioTrajectory run(const Params<double>& p, const SimulateOptions& opt) {
  return S::build(p, [&](const auto& model, const auto& x0, auto input) {
    return ScenarioTrajectory(simulate(model, x0, input, opt));
  });
}
/// Runs the scenario of index i in All: a table of run<S>, one per build type.
template <class... S>
ScenarioTrajectory run_at(std::size_t i, List<S...>, const Params<double>& p, const SimulateOptions& opt) {
  using Run = ScenarioTrajectory (*)(const Params<double>&, const SimulateOptions&);
  static constexpr Run runs[] = {&run<S>...};
  return runs[i](p, opt);
}

}  // namespace scenario

/// Runs any named scenario with the given options (scenario_options(name) for its defaults) on the
/// parameters `p` (Luukkonen's Table 1 by default): the trajectory of its model, 12 or 13 states
/// (std::get<QuaternionTrajectory> for se3-flip and se3-figure-eight).
inline ScenarioTrajectory run_scenario_any(const std::string& name, const SimulateOptions& opt,
                                           const Params<double>& p = Params<double>{}) {
  return scenario::run_at(scenario_spec(name).index, scenario::All{}, p, opt);
}
inline ScenarioTrajectory run_scenario_any(const std::string& name) {
  return run_scenario_any(name, scenario_options(name));
}

/// Runs a named scenario of a 12-state model (every paper's scenario); std::invalid_argument, before
/// anything runs, for a scenario of the 13-state quaternion model (use run_scenario_any).
inline Trajectory<double> run_scenario(const std::string& name, const SimulateOptions& opt,
                                       const Params<double>& p = Params<double>{}) {
  const ScenarioSpec& sp = scenario_spec(name);
  if (sp.states != kStateSize)
    throw std::invalid_argument("scenario '" + name + "' flies a " + std::to_string(sp.states) +
                                "-state model: run it with run_scenario_any (a ScenarioTrajectory variant)");
  return std::get<Trajectory<double>>(scenario::run_at(sp.index, scenario::All{}, p, opt));
}
inline Trajectory<double> run_scenario(const std::string& name) { return run_scenario(name, scenario_options(name)); }

}  // namespace quadcopter
