#pragma once
// Simulation loop: integrate a model from x0 over [0, t_final] with rotor speeds from any input
// source u(t, x) (a constant, a Schedule, a controller, a Python callable through the bindings).
//
// Methods. euler and rk4 take fixed steps of dt. rk45 (Dormand-Prince 5(4), integrate/rk45.hpp) and
// cvode-bdf / cvode-adams (SUNDIALS CVODE, integrate/cvode.hpp; only when QUADCOPTER_HAS_CVODE is
// defined, i.e. with the CMake target quadcopter::cvode) choose their own steps to meet rtol/atol;
// for them dt is the output interval: the samples are on the same grid 0, dt, 2 dt, ..., t_final as
// a fixed-step run, interpolated from the solver's dense output (dt = 0: one sample per accepted
// step; t_eval: exactly those times).
//
// Input, ControlMode::continuous: u(t, x) is evaluated inside the right-hand side, at every stage
// of every method, and the closed loop is one ODE (sim/closed_loop.hpp; CVODE's exact Newton
// matrix differentiates the model and the controller). The input must be a pure function of
// (t, x): a Controller with memory is refused. The variable-step methods still stop and restart at
// the input's breakpoints (a Schedule's times), where it may jump; there is no control_dt.
//
// Input, ControlMode::sampled: a zero-order hold. The input is sampled at update times and held until the next one:
//   - fixed-step methods: at the start of every step (every control_dt if that is a multiple of dt);
//   - variable-step methods: at t = 0, at every multiple of control_dt and at the input's own
//     breakpoints (a Schedule's times, see input_breakpoints). control_dt = 0 means "dt" for an
//     input without breakpoints (a feedback law: sampled where a fixed-step run of the same dt
//     samples it) and "no periodic update" for an input with breakpoints (a Schedule, a
//     ConstantInput). control_dt = inf holds the first sample. The solver stops exactly at each
//     update time and, if the sampled value changed, restarts there (CVodeReInit, or a fresh RK45
//     stage), so it never integrates across a jump. An unchanged sample costs no restart.
//
// Events: g(t, x) = 0 (Event), located on the RK45 dense output or by CVODE's root finding
// (CVodeRootInit); a terminal event ends the run there with Status::event.
//
// Errors at this boundary: bad options throw std::invalid_argument before anything runs; problems
// met during the run (an infeasible rotor command, a non-finite state, the Euler singularity at
// theta = +-90 deg, too much work, a solver failure) stop the loop and are reported through
// Trajectory::status and ::message, with every sample up to that point kept (and the state reached
// as the last sample).
//
// The pieces, one job per file:
//   sim/options.hpp            Method, Jacobian, ControlMode, Event, SimulateOptions, validate_options
//   sim/trajectory.hpp         Trajectory, Status, SolverStats, EventHit (what a run returns)
//   sim/input.hpp              ConstantInput, input_breakpoints (what the driver asks of an input)
//   sim/checks.hpp             validate_initial_state, check_state: what stops a run
//   sim/fixed_loop.hpp         the euler / rk4 loop
//   sim/adaptive_loop.hpp      the variable-step driver (zero-order-hold updates, events)
//   sim/closed_loop.hpp        the system it integrates: held input or closed loop, its Jacobian
//   sim/stepper.hpp            the interface between that driver and a solver
//   integrate/rk45_stepper.hpp, integrate/cvode_stepper.hpp   the two solvers behind it
//   models/concept.hpp         what simulate() needs of a model, and what it uses only if present
// This file is the entry point: simulate() validates, then picks the loop and the stepper.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "../control/controller.hpp"
#include "../integrate/rk45_stepper.hpp"
#include "../models/concept.hpp"
#include "adaptive_loop.hpp"
#include "checks.hpp"
#include "fixed_loop.hpp"
#include "input.hpp"
#include "options.hpp"
#include "schedule.hpp"
#include "trajectory.hpp"

#if QUADCOPTER_CVODE_ENABLED
#include "../integrate/cvode_stepper.hpp"
#endif

namespace quadcopter {

namespace detail {
template <class T>
inline constexpr bool is_eigen_v = std::is_base_of_v<Eigen::EigenBase<std::decay_t<T>>, std::decay_t<T>>;

/// A constant input given as a vector (e.g. an Eigen::Vector4d of rotor speeds, as Python's
/// simulate(model, x0, omega) takes) as the ConstantInput it stands for; a vector whose size is not
/// the model's input size is refused (at compile time when it is fixed).
template <class Model, class Vector>
ConstantInput<typename Model::Input> constant_input_of(const Vector& u) {
  static_assert(Vector::ColsAtCompileTime == 1 || Vector::ColsAtCompileTime == Eigen::Dynamic,
                "quadcopter::simulate: a constant input is a column vector of the model's kInputs entries");
  static_assert(Vector::RowsAtCompileTime == Model::kInputs || Vector::RowsAtCompileTime == Eigen::Dynamic,
                "quadcopter::simulate: a constant input must have the model's kInputs entries");
  if (u.rows() != Model::kInputs || u.cols() != 1)
    throw std::invalid_argument("simulate: a constant input must have " + std::to_string(Model::kInputs) +
                                " entries, got " + std::to_string(u.rows()) + " x " + std::to_string(u.cols()));
  return constant_input(typename Model::Input(u.template cast<typename Model::Scalar>()));
}

/// simulate() with an input callable as u(t, x).
template <class Model, class InputFn>
TrajectoryOf<Model> simulate_input(const Model& model, const typename Model::State& x0, InputFn& input,
                                   const SimulateOptions& opt) {
  validate_options(opt);
  validate_initial_state(model, x0);
  for (const Event& e : opt.events)
    if (e.state_index >= Model::kStates)
      throw std::invalid_argument("simulate: event '" + e.name + "' watches state index " +
                                  std::to_string(e.state_index) + ", but the model has " +
                                  std::to_string(Model::kStates) + " states");
  if constexpr (std::is_base_of_v<Controller, std::remove_cv_t<std::remove_reference_t<InputFn>>>) {
    if (opt.control == ControlMode::continuous && !input.is_stateless())
      throw std::invalid_argument(
          "simulate: this controller has memory (is_stateless() is false): it must be sampled, not evaluated "
          "continuously at the solver's trial states; use ControlMode::sampled");
  }
  if (!is_variable_step(opt.method)) return detail::simulate_fixed(model, x0, input, opt);

  constexpr int N = Model::kStates;
  if (!opt.atol_state.empty() && static_cast<int>(opt.atol_state.size()) != N)
    throw std::invalid_argument("simulate: atol_state has " + std::to_string(opt.atol_state.size()) +
                                " values; the model has " + std::to_string(N) + " states");
  Eigen::Matrix<double, N, 1> atol;
  for (int i = 0; i < N; ++i) atol[i] = opt.atol_state.empty() ? opt.atol : opt.atol_state[static_cast<std::size_t>(i)];
  detail::EventSet<Model> ev;
  ev.events = &opt.events;

  using Sys = detail::InputRhs<Model, std::remove_reference_t<InputFn>>;
  const Sys sys(model, input, opt.control == ControlMode::continuous);
  if (opt.method == Method::rk45) {
    detail::Rk45Stepper<Sys> st(sys, opt, atol);
    return detail::run_adaptive(model, x0, input, opt, st, ev, sys);
  }
#if QUADCOPTER_CVODE_ENABLED
  if constexpr (std::is_same_v<typename Model::Scalar, double>) {
    if (opt.jacobian == Jacobian::exact && !is_differentiable_v<Model>)
      throw std::invalid_argument(
          "simulate: jacobian = exact differentiates the model, which needs its cast<T>() to AutoDiff scalars "
          "(see quadcopter/models/concept.hpp); this model has none: use jacobian = fd");
    std::vector<int> dirs;
    for (const Event& e : opt.events) dirs.push_back(e.direction);
    detail::CvodeStepper<Sys> st(sys, opt, atol, static_cast<int>(dirs.size()), &detail::EventSet<Model>::all, &ev,
                                 dirs.empty() ? nullptr : dirs.data());
    return detail::run_adaptive(model, x0, input, opt, st, ev, sys);
  } else {
    throw std::invalid_argument("simulate: the CVODE methods need a double-precision model");
  }
#else
  throw std::invalid_argument("simulate: CVODE is not available in this build");
#endif
}

}  // namespace detail

/// Integrates `model` (any model, models/concept.hpp) from x0 over [0, opt.t_final] with the input
/// u = input(t, x). Returns the samples with how the run ended; throws std::invalid_argument on
/// unusable options or x0 (see the file comment).
/// The input: anything callable as u(t, x) (sim/input.hpp), or a constant vector of the model's
/// kInputs entries.
template <class Model, class InputFn, std::enable_if_t<is_model_v<Model>, int> = 0>
TrajectoryOf<Model> simulate(const Model& model, const typename Model::State& x0, InputFn&& input,
                             const SimulateOptions& opt) {
  if constexpr (detail::is_eigen_v<InputFn>) {  // a constant: flown as ConstantInput (no hold updates)
    return simulate(model, x0, detail::constant_input_of<Model>(input), opt);
  } else if constexpr (is_immutable_input_v<InputFn>) {
    using In = const std::remove_cv_t<std::remove_reference_t<InputFn>>;
    In& in = input;
    return detail::simulate_input<Model, In>(model, x0, in, opt);
  } else {
    return detail::simulate_input(model, x0, input, opt);
  }
}

/// Not a model: only here so that the error is one readable line instead of a page of template
/// substitution failures.
template <class Model, class X0, class InputFn, std::enable_if_t<!is_model_v<Model>, int> = 0>
Trajectory<double> simulate(const Model&, const X0&, InputFn&&, const SimulateOptions&) {
  static_assert(is_model_v<Model>,
                "quadcopter::simulate: Model must provide Scalar, State, Input, kStates, kInputs and a const "
                "derivative(x, u) returning State (see quadcopter/models/concept.hpp)");
  return {};
}

}  // namespace quadcopter
