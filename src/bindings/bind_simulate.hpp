#pragma once
// quadcopter._core._simulate: one overload per bound model type (bound_models.hpp). def_simulate
// instantiates simulate() for every input kind (a Schedule, a C++ or Python Controller, a Python
// callable, constant speeds) and so every method (euler, rk4, rk45, CVODE): the heaviest code of the
// module. It is compiled in bind_simulate_<k>.cpp, each for a contiguous part of BoundModels, so
// that the parts build in parallel; bind_sim.cpp registers them in list order (the overload order).
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <quadcopter/control/controller.hpp>
#include <quadcopter/sim/schedule.hpp>
#include <quadcopter/sim/simulate.hpp>

#include "bound_models.hpp"
#include "common.hpp"

namespace qcb {

using Schedule = quadcopter::Schedule<double>;
using Event = quadcopter::Event;

/// An event as Python sees it: the C++ Event plus whether g calls back into Python (then the GIL
/// must stay held during the run).
struct PyEvent {
  Event event;
  bool python = false;
};

/// (t, x, u, status, message, steps, stats, events) of a finished run; defined in bind_sim.cpp.
py::tuple pack(quadcopter::Trajectory<double>&& tr);

/// How many bind_simulate_<k>.cpp there are: part k binds the models of index
/// [k n / kSimulateParts, (k + 1) n / kSimulateParts) of the n in BoundModels.
inline constexpr std::size_t kSimulateParts = 2;

/// _simulate for part `Part` of BoundModels; defined in bind_simulate_<Part>.cpp.
template <std::size_t Part>
void bind_simulate_part(py::module_& m);

namespace detail {

/// The input of a run from Python, type-erased: a function pointer and its context. One simulate()
/// instantiation per model type then serves every input kind (a Schedule, constant speeds, a C++ or
/// Python controller, a Python callable) where a template per kind compiled five, each with every
/// method: most of the module's compile time. It costs one indirect call per input evaluation,
/// which a controller's virtual compute() costs anyway. Every 65,536 calls it checks for Ctrl-C,
/// so that a long run with the GIL released still answers it.
template <class MState>
struct ErasedInput {
  Input (*fn)(const void* ctx, double t, const MState& x);
  const void* ctx;
  long calls = 0;
  Input operator()(double t, const MState& x) {
    if ((++calls & 0xFFFF) == 0) {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    return fn(ctx, t, x);
  }
};
/// The same with breakpoints, for the piecewise-constant inputs (a Schedule's times; none for a
/// constant): the variable-step methods restart at them instead of sampling every control_dt.
template <class MState>
struct ErasedTimedInput : ErasedInput<MState> {
  const std::vector<double>* times;
  const std::vector<double>& breakpoints() const noexcept { return *times; }
};

/// Absolute tolerance: None (the default), a number, or one per state.
template <int N>
void set_atol(quadcopter::SimulateOptions& opt, const py::object& atol) {
  if (atol.is_none()) return;
  const DoubleArray a = as_double_array(atol, "atol");
  if (a.ndim() == 0) {
    opt.atol = *a.data();
  } else if (a.ndim() == 1 && a.shape(0) == N) {
    opt.atol_state.assign(a.data(), a.data() + N);
  } else {
    throw py::value_error("atol must be a number or an array of shape (" + std::to_string(N) + ",), got shape " +
                          shape_of(a));
  }
  auto check = [](double v, const std::string& what) {
    if (!(std::isfinite(v) && v > 0.0)) {
      std::ostringstream os;
      os << what << " = " << v << " must be finite and > 0";
      throw py::value_error(os.str());
    }
  };
  if (opt.atol_state.empty()) check(opt.atol, "atol");
  for (std::size_t i = 0; i < opt.atol_state.size(); ++i)
    check(opt.atol_state[i], "atol[" + std::to_string(i) + "]");
}

/// quadcopter._core._simulate for one model type (overloaded on the model's class).
template <class M>
void def_simulate(py::module_& m) {
  using MState = typename M::State;
  m.def(
      "_simulate",
      [](const M& model, const py::object& x0_obj, const py::object& omega, double t_final, double dt,
         const std::string& method, int record_every, double rtol, const py::object& atol, long max_steps,
         double max_step, double first_step, const py::object& t_eval, const py::object& events,
         const std::string& jacobian, double control_dt, const std::string& control) {
        quadcopter::SimulateOptions opt;
        opt.t_final = t_final;
        opt.dt = dt;
        opt.method = quadcopter::method_from_string(method);
        opt.record_every = record_every;
        opt.rtol = rtol;
        set_atol<M::kStates>(opt, atol);
        opt.max_steps = max_steps;
        opt.max_step = max_step;
        opt.first_step = first_step;
        opt.jacobian = quadcopter::jacobian_from_string(jacobian);
        opt.control_dt = control_dt;
        opt.control = quadcopter::control_mode_from_string(control);
        if (!t_eval.is_none()) {
          const DoubleArray te = as_double_array(t_eval, "t_eval");
          if (te.ndim() != 1) throw py::value_error("t_eval must have shape (n,), got " + shape_of(te));
          opt.t_eval.assign(te.data(), te.data() + te.shape(0));
        }
        bool python_events = false;
        if (!events.is_none())
          for (const py::handle& e : events) {
            if (!py::isinstance<PyEvent>(e)) throw py::value_error("events must be quadcopter.Event objects");
            const PyEvent& pe = e.cast<const PyEvent&>();
            opt.events.push_back(pe.event);
            python_events = python_events || pe.python;
          }
        const MState x0 = to_state<M>(x0_obj, "x0");
        quadcopter::validate_options(opt);
        quadcopter::validate_initial_state(model, x0);

        // The GIL is released unless Python code runs during the integration.
        auto run = [&](auto input, bool python) {
          quadcopter::Trajectory<double> tr;
          if (python || python_events) {
            tr = quadcopter::simulate(model, x0, input, opt);
          } else {
            py::gil_scoped_release nogil;
            tr = quadcopter::simulate(model, x0, input, opt);
          }
          return pack(std::move(tr));
        };
        using Feedback = ErasedInput<MState>;
        using Timed = ErasedTimedInput<MState>;
        if (py::isinstance<Schedule>(omega)) {
          const Schedule& sched = omega.cast<const Schedule&>();
          auto fn = [](const void* c, double t, const MState& x) -> Input {
            return (*static_cast<const Schedule*>(c))(t, x);
          };
          return run(Timed{{fn, &sched}, &sched.times()}, false);
        }
        if (py::isinstance<quadcopter::Controller>(omega)) {
          quadcopter::Controller& c = omega.cast<quadcopter::Controller&>();
          if (opt.control == quadcopter::ControlMode::continuous && !c.is_stateless())
            throw py::value_error("this controller has memory (is_stateless() is False): it must be sampled, not "
                                  "evaluated continuously at trial states; use control='sampled'");
          auto fn = [](const void* ctx, double t, const MState& x) -> Input {
            // compute() is not const (a controller may keep state); ctx points to the non-const c.
            return static_cast<quadcopter::Controller*>(const_cast<void*>(ctx))->compute(t, x);
          };
          // A Python subclass's compute runs with the GIL held; a C++ controller with it released.
          const bool python = static_cast<bool>(py::get_override(&c, "compute"));
          return run(Feedback{fn, &c}, python);
        }
        if (PyCallable_Check(omega.ptr())) {
          // The callable runs with the GIL held; its exceptions propagate unchanged.
          auto fn = [](const void* ctx, double t, const MState& x) -> Input {
            const py::object& f = *static_cast<const py::object*>(ctx);
            py::object r = f(t, to_numpy(MState(x)));
            return to_vector<4>(r, "omega(t, x) return value");
          };
          return run(Feedback{fn, &omega}, true);
        }
        const Input w = to_rotor_speeds(omega, model.params());
        static const std::vector<double> no_breakpoints;
        auto fn = [](const void* ctx, double, const MState&) -> Input { return *static_cast<const Input*>(ctx); };
        return run(Timed{{fn, &w}, &no_breakpoints}, false);
      },
      py::arg("model"), py::arg("x0"), py::arg("omega"), py::arg("t_final"), py::arg("dt"),
      py::arg("method") = "rk4", py::arg("record_every") = 1, py::kw_only(), py::arg("rtol") = 1e-6,
      py::arg("atol") = py::none(), py::arg("max_steps") = 1000000,
      py::arg("max_step") = std::numeric_limits<double>::infinity(), py::arg("first_step") = 0.0,
      py::arg("t_eval") = py::none(), py::arg("events") = py::none(), py::arg("jacobian") = "exact",
      py::arg("control_dt") = 0.0, py::arg("control") = "sampled",
      "Low-level simulation; use quadcopter.simulate, which validates the arguments and wraps the result.");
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
