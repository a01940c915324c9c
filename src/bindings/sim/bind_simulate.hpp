#pragma once
// quadcopter._core._simulate: one overload per bound model type (bound_models.hpp). Each runs
// simulate() on the model seen as ErasedModel<N, Saturates> (sim/erased_model.hpp) with the input
// erased too (a Schedule, a C++ or Python Controller, a Python callable, constant speeds), so
// simulate() with every method (euler, rk4, rk45, CVODE), the heaviest code of the module, is
// compiled once per group of models (QCB_SIMULATE_GROUPS), not once per model and input kind. The
// overloads and the groups are compiled in bind_simulate_<k>.cpp, so that the parts build in
// parallel; bind_sim.cpp registers them in list order (the overload order).
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_set>
#include <utility>
#include <vector>

#include <quadcopter/control/controller.hpp>
#include <quadcopter/sim/schedule.hpp>
#include <quadcopter/sim/simulate.hpp>

#include "bound_models.hpp"
#include "common.hpp"
#include "sim/erased_model.hpp"

namespace qcb {

using Schedule = quadcopter::Schedule<double>;
using Event = quadcopter::Event;

/// An event as Python sees it: the C++ Event plus whether g calls back into Python (then the GIL
/// must stay held during the run).
struct PyEvent {
  Event event;
  bool python = false;
  /// Event.crossing by state name: the name and value, resolved again against the model's own
  /// STATE_NAMES by _simulate (a name's index differs between the 12- and the 13-state models).
  std::string state_name;
  double value = 0.0;
};

/// quadcopter.SimulateOptions: the C++ options, converted from keywords and validated once
/// (bind_sim.cpp), plus whether an event calls back into Python (then the run keeps the GIL).
struct PySimulateOptions {
  quadcopter::SimulateOptions opt;
  bool python_events = false;
  /// Per event of opt.events: the state name of an Event.crossing made from one (else empty) and its value.
  std::vector<std::pair<std::string, double>> crossing_names;
};

/// (t, x, u, status, message, steps, stats, events, error) of a finished run, error the Python
/// exception an input threw (status "input_error") or None: the state-size-free part, in bind_results.cpp.
py::tuple pack_parts(py::array t, py::array x, py::array u, quadcopter::Status status, const std::string& message,
                     long steps, const quadcopter::SolverStats& stats, py::list events, const std::exception_ptr& error);
/// pack_parts of a finished run of a model with N states (any bound model).
template <int N>
py::tuple pack(quadcopter::Trajectory<double, N, quadcopter::kInputSize>&& tr) {
  py::list events;
  for (const auto& e : tr.events)
    events.append(py::make_tuple(e.index, e.name, e.t, e.direction, Eigen::Matrix<double, N, 1>(e.x)));
  return pack_parts(to_numpy(std::move(tr.t)), to_numpy(std::move(tr.x)), to_numpy(std::move(tr.u)), tr.status,
                    tr.message, tr.steps, tr.stats, std::move(events), tr.error);
}
/// quadcopter.SolverStats; defined in bind_results.cpp.
void bind_solver_stats(py::module_& m);

/// How many bind_simulate_<k>.cpp there are: part k binds the models of index
/// [k n / kSimulateParts, (k + 1) n / kSimulateParts) of the n in BoundModels, and compiles
/// simulate() for some of the groups below.
inline constexpr std::size_t kSimulateParts = 2;

/// _simulate for part `Part` of BoundModels; defined in bind_simulate_<Part>.cpp.
template <std::size_t Part>
void bind_simulate_part(py::module_& m);

/// The groups of the bound models, X(N, Saturates): a model type M runs simulate_py of
/// ErasedModelOf<M> (a static_assert in def_simulate names a missing group). Each group's
/// simulate_py (and so its simulate()) is compiled in one bind_simulate_<k>.cpp (QCB_SIMULATE_DEFINE),
/// declared extern for the others below.
#define QCB_SIMULATE_GROUPS(X) X(12, false) X(13, false) X(16, true) X(17, true)

namespace detail {
#define QCB_SIMULATE_IS_GROUP(N, S) || (N == kStates && S == kSaturates)
/// Whether (kStates, kSaturates) is one of QCB_SIMULATE_GROUPS.
template <int kStates, bool kSaturates>
inline constexpr bool kSimulateGroup = false QCB_SIMULATE_GROUPS(QCB_SIMULATE_IS_GROUP);
#undef QCB_SIMULATE_IS_GROUP

/// The input of a run from Python, type-erased: a function pointer and its context. One simulate()
/// instantiation per model type then serves every input kind (a Schedule, constant speeds, a C++ or
/// Python controller, a Python callable) where a template per kind compiled five, each with every
/// method: most of the module's compile time. It costs one indirect call per input evaluation,
/// which a controller's virtual compute() costs anyway. (Ctrl-C is polled by time from the loop
/// itself, SimulateOptions::should_stop, not here: an input may be sampled once per run.) `times`:
/// the breakpoints of a piecewise-constant input (a Schedule's times; none for a constant), nullptr
/// for a feedback law; simulate asks piecewise_constant() at run time (sim/input.hpp), so both kinds
/// share the one instantiation.
template <class MState>
struct ErasedInput {
  using InputJacobian = Eigen::Matrix<double, 4, MState::RowsAtCompileTime>;
  Input (*fn)(const void* ctx, double t, const MState& x);
  const void* ctx;
  /// du/dx for a continuous closed loop's Newton matrix (a C++ or Python Controller's jacobian());
  /// nullptr or false: simulate differences the input (sim/closed_loop.hpp).
  bool (*jac)(const void* ctx, double t, const MState& x, InputJacobian& du_dx) = nullptr;
  /// A Controller's stop_times(), taken once before the run (a continuous closed loop restarts there).
  const std::vector<double>* stops = nullptr;
  const std::vector<double>* times = nullptr;
  Input operator()(double t, const MState& x) { return fn(ctx, t, x); }
  bool piecewise_constant() const noexcept { return times != nullptr; }
  const std::vector<double>& breakpoints() const noexcept {
    static const std::vector<double> none;
    return times ? *times : none;
  }
  std::vector<double> stop_times() const { return stops ? *stops : std::vector<double>{}; }
  bool jacobian(double t, const MState& x, InputJacobian& du_dx) const { return jac != nullptr && jac(ctx, t, x, du_dx); }
};

/// A controller with memory (is_stateless() false) in one run at a time: its state is the run's,
/// and a second concurrent run (another Python thread, the GIL released) would interleave its
/// updates with the first's. Constructed and destroyed with the GIL held, which guards the set.
class ExclusiveUse {
 public:
  explicit ExclusiveUse(const void* obj) : obj_(obj) {
    if (!in_use().insert(obj).second)
      throw std::runtime_error(
          "this controller has memory (is_stateless() is False) and is already running in another simulate "
          "call: give each concurrent run its own controller");
  }
  ~ExclusiveUse() { in_use().erase(obj_); }
  ExclusiveUse(const ExclusiveUse&) = delete;
  ExclusiveUse& operator=(const ExclusiveUse&) = delete;

 private:
  static std::unordered_set<const void*>& in_use() {
    static std::unordered_set<const void*> s;  // one per module: inline function, shared by both parts
    return s;
  }
  const void* obj_;
};
/// The stop_times() of a controller or callable, checked: finite times [s].
inline std::vector<double> checked_stop_times(std::vector<double> times) {
  for (const double ts : times)
    if (!std::isfinite(ts)) throw py::value_error("stop_times() must return finite times [s]");
  return times;
}

/// Event.crossing events made from a state name, re-resolved against model M's kStateNames (the
/// index was the 12-state one, or the quaternion model's for its own names): ValueError for a
/// name M does not have.
template <class M>
void resolve_crossings(const M& model, quadcopter::SimulateOptions& opt,
                       const std::vector<std::pair<std::string, double>>& names) {
  for (std::size_t k = 0; k < names.size() && k < opt.events.size(); ++k) {
    const std::string& name = names[k].first;
    if (name.empty()) continue;
    int index = -1;
    std::string valid;
    for (int i = 0; i < M::kStates; ++i) {
      const std::string si = quadcopter::detail::state_name(model, i);
      if (si == name) index = i;
      valid += (valid.empty() ? "" : ", ") + si;
    }
    if (index < 0)
      throw py::value_error("event '" + opt.events[k].name + "' watches state '" + name +
                            "', which this model does not have; its states: " + valid);
    Event& e = opt.events[k];
    if (index != e.state_index)
      e = Event::crossing(e.name, index, names[k].second, e.direction, e.terminal, M::kStates);
  }
}

/// The state a Controller sees on model M: 12 (the Euler-angle layout), 13 (quaternion attitude,
/// for controllers that accept it), the base model's for WithMotors, or 0 (none).
template <class M>
constexpr int controller_view() {
  if constexpr (M::kStates == quadcopter::kStateSize || M::kStates == 13) return M::kStates;
  else if constexpr (quadcopter::saturates_input_v<M>) return controller_view<typename M::BaseModel>();
  else return 0;
}

/// What flying a bound model with a Controller needs besides its ErasedModel view (def_simulate).
struct ControllerFit {
  int view = 0;  ///< the state a Controller sees: controller_view<M>()
  /// A motored model whose input is a normalised command (motors.hpp: motor_gain > 0): the command
  /// of rotor speeds, else null.
  Input (*command_for_speeds)(const void* model, const Input& speeds) = nullptr;
  const void* model = nullptr;
  double motor_gain = 1.0;
  /// Constant rotor speeds (or commands) from Python, checked against the model (to_model_input).
  Input (*constant_input)(const void* model, const py::object& omega) = nullptr;
};

/// _simulate's run for every model of one group: the options, the input kind, the GIL, the result.
template <int N, bool S>
py::tuple simulate_py(const ErasedModel<N, S>& model, const ControllerFit& fit, const Eigen::Matrix<double, N, 1>& x0,
                      const py::object& omega, const PySimulateOptions& options) {
  using MState = Eigen::Matrix<double, N, 1>;
  quadcopter::SimulateOptions opt = options.opt;
  // Ctrl-C: polled by time from the loop (every ~20 ms); the GIL is taken if the run released it.
  opt.should_stop = [] {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    return false;
  };
  const bool python_events = options.python_events;
  quadcopter::validate_initial_state(model, x0);
  resolve_crossings(model, opt, options.crossing_names);

  // The GIL is released unless Python code runs during the integration.
  auto run = [&](ErasedInput<MState> input, bool python) {
    quadcopter::Trajectory<double, N, quadcopter::kInputSize> tr;
    if (python || python_events) {
      tr = quadcopter::simulate(model, x0, input, opt);
    } else {
      py::gil_scoped_release nogil;
      tr = quadcopter::simulate(model, x0, input, opt);
    }
    return pack(std::move(tr));
  };
  using Erased = ErasedInput<MState>;
  if (py::isinstance<Schedule>(omega)) {
    const Schedule& sched = omega.cast<const Schedule&>();
    auto fn = [](const void* c, double t, const MState& x) -> Input {
      return (*static_cast<const Schedule*>(c))(t, x);
    };
    return run(Erased{fn, &sched, nullptr, nullptr, &sched.times()}, false);
  }
  if (py::isinstance<quadcopter::Controller>(omega)) {
    quadcopter::Controller& c = omega.cast<quadcopter::Controller&>();
    if (fit.view == 0 || (fit.view == 13 && !c.accepts_quaternion_state()))
      throw py::value_error(
          "this controller takes the 12-state (Euler-angle) state and this model has " + std::to_string(N) +
          " states; pass a callable, e.g. lambda t, x: "
          "controller.compute(t, quadcopter.quaternion_to_euler_state(x))");
    if (opt.control == quadcopter::ControlMode::continuous && !c.is_stateless())
      throw py::value_error("this controller has memory (is_stateless() is False): it must be sampled, not "
                            "evaluated continuously at trial states; use control='sampled'");
    // compute() is not const (a controller may keep state); ctx points to the non-const c. A
    // motored model's controller sees the base state (the first 12 or 13 components).
    Input (*fn)(const void*, double, const MState&) = [](const void* ctx, double t, const MState& x) -> Input {
      auto* ctl = static_cast<quadcopter::Controller*>(const_cast<void*>(ctx));
      return ctl->compute(t, x.template head<quadcopter::kStateSize>());
    };
    if constexpr (N >= 13) {
      if (fit.view == 13)
        fn = [](const void* ctx, double t, const MState& x) -> Input {
          auto* ctl = static_cast<quadcopter::Controller*>(const_cast<void*>(ctx));
          return ctl->compute_quaternion(t, x.template head<13>());
        };
    }
    // du/dx: the 12-state controllers' own (zero for the motor speeds); differences otherwise.
    bool (*jac)(const void*, double, const MState&, typename Erased::InputJacobian&) = nullptr;
    if (fit.view == quadcopter::kStateSize)
      jac = [](const void* ctx, double t, const MState& x, typename Erased::InputJacobian& du) {
        quadcopter::Controller::InputJacobian d12;
        if (!controller_jacobian(*static_cast<const quadcopter::Controller*>(ctx), t,
                                 x.template head<quadcopter::kStateSize>(), d12))
          return false;
        du.setZero();
        du.template leftCols<quadcopter::kStateSize>() = d12;
        return true;
      };
    // A Python subclass's compute runs with the GIL held; a C++ controller with it released.
    const bool python = static_cast<bool>(py::get_override(&c, "compute"));
    std::optional<ExclusiveUse> exclusive;
    if (!c.is_stateless()) exclusive.emplace(&c);
    const std::vector<double> stops = checked_stop_times(c.stop_times());  // a Python override runs here
    if (fit.command_for_speeds) {
      // A controller commands rotor speeds; motors with a command map (motor_gain > 0) take the
      // normalised command of those speeds (motors.hpp: command_for_speeds; du/dx scaled alike).
      struct Mapped {
        const void* controller;
        const ControllerFit* fit;
        Input (*fn)(const void*, double, const MState&);
        bool (*jac)(const void*, double, const MState&, typename Erased::InputJacobian&);
      };
      const Mapped mapped{&c, &fit, fn, jac};
      auto mapped_fn = [](const void* ctx, double t, const MState& x) -> Input {
        const auto& k = *static_cast<const Mapped*>(ctx);
        return k.fit->command_for_speeds(k.fit->model, k.fn(k.controller, t, x));
      };
      bool (*mapped_jac)(const void*, double, const MState&, typename Erased::InputJacobian&) = nullptr;
      if (jac)
        mapped_jac = [](const void* ctx, double t, const MState& x, typename Erased::InputJacobian& du) {
          const auto& k = *static_cast<const Mapped*>(ctx);
          if (!k.jac(k.controller, t, x, du)) return false;
          du /= k.fit->motor_gain;
          return true;
        };
      return run(Erased{mapped_fn, &mapped, mapped_jac, &stops}, python);
    }
    return run(Erased{fn, &c, jac, &stops}, python);
  }
  if (PyCallable_Check(omega.ptr())) {
    // The callable runs with the GIL held; what it raises ends the run (status "input_error") and
    // is raised again by quadcopter.simulate with the samples so far attached.
    auto fn = [](const void* ctx, double t, const MState& x) -> Input {
      const py::object& f = *static_cast<const py::object*>(ctx);
      py::object r = f(t, to_numpy(MState(x)));
      return to_vector<4>(r, "omega(t, x) return value");
    };
    // A callable may declare where it is not smooth in t, as a Controller does.
    std::vector<double> stops;
    if (py::hasattr(omega, "stop_times"))
      stops = checked_stop_times(omega.attr("stop_times")().cast<std::vector<double>>());
    return run(Erased{fn, &omega, nullptr, &stops}, true);
  }
  const Input w = fit.constant_input(fit.model, omega);
  static const std::vector<double> no_breakpoints;
  auto fn = [](const void* ctx, double, const MState&) -> Input { return *static_cast<const Input*>(ctx); };
  return run(Erased{fn, &w, nullptr, nullptr, &no_breakpoints}, false);
}

#define QCB_SIMULATE_INSTANTIATION(N, S)                                                                   \
  py::tuple simulate_py<N, S>(const ErasedModel<N, S>&, const ControllerFit&, const Eigen::Matrix<double, N, 1>&, \
                              const py::object&, const PySimulateOptions&);
#define QCB_SIMULATE_EXTERN(N, S) extern template QCB_SIMULATE_INSTANTIATION(N, S)
#define QCB_SIMULATE_DEFINE(N, S) template QCB_SIMULATE_INSTANTIATION(N, S)
QCB_SIMULATE_GROUPS(QCB_SIMULATE_EXTERN)
#undef QCB_SIMULATE_EXTERN

/// quadcopter._core._simulate for one model type (overloaded on the model's class): the checks that
/// read the model's own type, then its group's simulate_py.
template <class M>
void def_simulate(py::module_& m) {
  static_assert(kSimulateGroup<M::kStates, quadcopter::saturates_input_v<M>>,
                "_simulate: add this model's (kStates, saturates_input_v) to QCB_SIMULATE_GROUPS");
  m.def(
      "_simulate",
      [](const M& model, const ArrayLike& x0_obj, const py::object& omega, const PySimulateOptions& options) {
        const auto& opt = options.opt;
        if (!opt.atol_state.empty() && opt.atol_state.size() != static_cast<std::size_t>(M::kStates))
          throw py::value_error("atol must be a number or an array of shape (" + std::to_string(M::kStates) +
                                ",), got shape (" + std::to_string(opt.atol_state.size()) + ",)");
        const typename M::State x0 = to_state<M>(x0_obj, "x0", &model);
        const ErasedModelOf<M> erased(model);
        ControllerFit fit;
        fit.view = controller_view<M>();
        fit.model = &model;
        fit.constant_input = [](const void* mm, const py::object& w) -> Input {
          return to_model_input(w, *static_cast<const M*>(mm));
        };
        if constexpr (quadcopter::has_command_map_v<M>) {
          if (model.commands_normalised()) {
            fit.command_for_speeds = [](const void* mm, const Input& w) -> Input {
              return static_cast<const M*>(mm)->command_for_speeds(w);
            };
            fit.motor_gain = model.params().motor_gain;
          }
        }
        return simulate_py(erased, fit, x0, omega, options);
      },
      py::arg("model"), py::arg("x0"), py::arg("omega"), py::arg("options"),
      "Low-level simulation with validated SimulateOptions; use quadcopter.simulate, which wraps the result.");
}

}  // namespace detail

/// The body of bind_simulate_part<Part>: def_simulate for this part's models, in list order.
template <std::size_t Part>
void def_simulate_part(py::module_& m) {
  static_assert(Part < kSimulateParts, "bind_simulate: part index out of range");
  constexpr std::size_t n = BoundModels::size;
  for_each_model_in<Part * n / kSimulateParts, (Part + 1) * n / kSimulateParts>(
      [&](auto bound) { detail::def_simulate<typename decltype(bound)::Model>(m); });
}

}  // namespace qcb
