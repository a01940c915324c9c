#include <algorithm>
#include <cstddef>
#include <string>
#include <exception>
#include <limits>
#include <utility>
#include <vector>

#include "sim/bind_simulate.hpp"

namespace qcb {

namespace {

/// _simulate's overloads, part by part, so in the order of BoundModels.
template <std::size_t... Part>
void bind_simulate_parts(py::module_& m, std::index_sequence<Part...>) {
  (bind_simulate_part<Part>(m), ...);
}

/// SimulateOptions from simulate()'s keywords: every option converted and checked here, then
/// quadcopter::validate_options, once. None means "not given": the variable-step options given to a
/// fixed-step method are refused by name rather than ignored.
PySimulateOptions make_options(const py::object& t_final, const py::object& dt, const std::string& method,
                               const py::object& record_every, const py::object& rtol, const py::object& atol,
                               const py::object& max_steps, const py::object& max_step, const py::object& first_step,
                               const py::object& t_eval, const py::object& events, const py::object& jacobian,
                               const py::object& control_dt, const py::object& control) {
  PySimulateOptions o;
  quadcopter::SimulateOptions& opt = o.opt;
  opt.method = quadcopter::method_from_string(method);
  const bool variable = quadcopter::is_variable_step(opt.method);
  if (!variable) {
    std::string given;
    const std::pair<const char*, const py::object*> variable_only[] = {
        {"rtol", &rtol},         {"atol", &atol},     {"max_steps", &max_steps}, {"max_step", &max_step},
        {"first_step", &first_step}, {"t_eval", &t_eval}, {"events", &events},     {"jacobian", &jacobian}};
    for (const auto& [name, value] : variable_only)
      if (!value->is_none()) given += (given.empty() ? "" : ", ") + std::string(name);
    if (!given.empty())
      throw py::value_error(given + " apply only to the variable-step methods (rk45, cvode-bdf, cvode-adams), not to '" +
                            quadcopter::to_string(opt.method) + "'");
    if (dt.is_none())
      throw py::value_error(std::string("dt (the step) is required for the fixed-step method '") +
                            quadcopter::to_string(opt.method) + "'");
  }
  opt.t_final = real_number(t_final, "t_final");
  opt.dt = dt.is_none() ? 0.0 : real_number(dt, "dt");
  opt.record_every =
      static_cast<int>(integer_at_least(record_every, "record_every", 1, std::numeric_limits<int>::max()));
  if (!rtol.is_none()) opt.rtol = real_number(rtol, "rtol");
  if (!atol.is_none()) {
    if (PyBool_Check(atol.ptr())) throw py::value_error("atol must be a number or an array (one per state), got bool");
    const DoubleArray a = as_double_array(atol, "atol");
    if (a.ndim() == 0) {
      opt.atol = *a.data();
    } else if (a.ndim() == 1) {
      opt.atol_state.assign(a.data(), a.data() + a.shape(0));
    } else {
      throw py::value_error("atol must be a number or an array of shape (n_states,), got shape " + shape_of(a));
    }
  }
  if (!max_steps.is_none()) opt.max_steps = integer_at_least(max_steps, "max_steps", 1);
  if (!max_step.is_none()) opt.max_step = real_number(max_step, "max_step");
  if (!first_step.is_none()) opt.first_step = real_number(first_step, "first_step");
  if (!t_eval.is_none()) {
    const DoubleArray te = as_double_array(t_eval, "t_eval");
    if (te.ndim() != 1) throw py::value_error("t_eval must have shape (n,), got shape " + shape_of(te));
    // An empty vector means "not given" in C++ (the dt grid); only here can the two be told apart.
    if (te.shape(0) == 0) throw py::value_error("t_eval must hold at least one time (None: the dt grid), got []");
    opt.t_eval.assign(te.data(), te.data() + te.shape(0));
  }
  if (!events.is_none())
    for (const py::handle& e : events) {
      if (!py::isinstance<PyEvent>(e)) throw py::value_error("events must be quadcopter.Event objects");
      const PyEvent& pe = e.cast<const PyEvent&>();
      opt.events.push_back(pe.event);
      o.crossing_names.emplace_back(pe.state_name, pe.value);
      o.python_events = o.python_events || pe.python;
    }
  if (!jacobian.is_none()) {
    if (!quadcopter::is_cvode(opt.method))
      throw py::value_error(std::string("jacobian applies only to the CVODE methods, not to '") +
                            quadcopter::to_string(opt.method) + "'");
    opt.jacobian = quadcopter::jacobian_from_string(py::str(jacobian));
  }
  if (!control_dt.is_none()) opt.control_dt = real_number(control_dt, "control_dt");
  if (!control.is_none()) opt.control = quadcopter::control_mode_from_string(py::str(control));
  quadcopter::validate_options(opt);
  return o;
}

/// The state names an Event.crossing may watch: those of every bound model (bound_models.hpp), each
/// with its index in the first model that has it; _simulate resolves the name again against the
/// model it runs (resolve_crossings). And the largest state size, the bound of an index.
struct CrossingStates {
  std::vector<std::pair<std::string, int>> names;
  int max_states = 0;
};
const CrossingStates& crossing_states() {
  static const CrossingStates c = [] {
    CrossingStates out;
    for_each_model([&](auto bound) {
      using M = typename decltype(bound)::Model;
      out.max_states = std::max(out.max_states, int(M::kStates));
      if constexpr (quadcopter::has_state_names_v<M>) {  // an unnamed model's states are indices only
        for (int i = 0; i < M::kStates; ++i) {
          const std::string name = M::kStateNames[static_cast<std::size_t>(i)];
          bool known = false;
          for (const auto& n : out.names) known = known || n.first == name;
          if (!known) out.names.emplace_back(name, i);
        }
      }
    });
    return out;
  }();
  return c;
}

int state_index(const py::object& state) {
  const CrossingStates& states = crossing_states();
  if (py::isinstance<py::str>(state)) {
    const std::string name = state.cast<std::string>();
    std::string valid;
    for (const auto& n : states.names) {
      if (n.first == name) return n.second;
      valid += (valid.empty() ? "" : ", ") + n.first;
    }
    throw py::value_error("unknown state name '" + name + "'; valid (the models' STATE_NAMES): " + valid);
  }
  if (py::isinstance<py::int_>(state)) {
    const int i = state.cast<int>();
    if (i < 0 || i >= states.max_states)
      throw py::value_error("state index " + std::to_string(i) + " is outside [0, " + std::to_string(states.max_states) +
                            ") (the simulated model's n_states is checked too)");
    return i;
  }
  throw py::value_error("state must be a state name (e.g. 'z') or an index");
}

/// The name Event.crossing gives itself: the state's name (the index's 12-state name for an index below 12).
std::string state_label(const py::object& state, int i) {
  if (py::isinstance<py::str>(state)) return state.cast<std::string>();
  if (i < quadcopter::kStateSize) return quadcopter::kStateNames[static_cast<std::size_t>(i)];
  return "x[" + std::to_string(i) + "]";
}

int checked_direction(int d) {
  if (d < -1 || d > 1) throw py::value_error("direction must be -1, 0 or +1, got " + std::to_string(d));
  return d;
}

}  // namespace

/// g of an Event made from a Python callable, a named type so that the GC hooks of Event can find
/// the callable inside the std::function (Event::g.target<PyEventFn>()).
struct PyEventFn {
  py::object g;
  std::string label;
  double operator()(double t, const Event::StateRef& x) const {
    py::gil_scoped_acquire gil;
    const py::object r = g(t, to_numpy(State(x)));
    double v;
    try {
      v = r.cast<double>();
    } catch (const py::cast_error&) {
      throw py::value_error("event '" + label + "' must return a number, got " +
                            std::string(py::str(py::type::of(r).attr("__name__"))));
    }
    if (!std::isfinite(v)) {
      std::ostringstream os;
      os << "event '" << label << "' returned " << v << " at t = " << t << "; it must be finite";
      throw py::value_error(os.str());
    }
    return v;
  }
};

namespace {
/// A Schedule from array-likes, checked (the constructor and the unpickler).
Schedule make_schedule(const ArrayLike& times, const ArrayLike& speeds) {
  const DoubleArray t = as_double_array(times, "times");
  const DoubleArray s = as_double_array(speeds, "speeds");
  if (t.ndim() != 1) throw py::value_error("times must have shape (n,), got " + shape_of(t));
  if (s.ndim() != 2 || s.shape(1) != 4 || s.shape(0) != t.shape(0))
    throw py::value_error("speeds must have shape (" + std::to_string(t.shape(0)) + ", 4), got " + shape_of(s));
  std::vector<double> tv(t.data(), t.data() + t.shape(0));
  Schedule::Table table = Eigen::Map<const Schedule::Table>(s.data(), s.shape(0), 4);
  return Schedule(std::move(tv), std::move(table));
}
}  // namespace

void bind_sim(py::module_& m) {
  bind_solver_stats(m);
  m.attr("HAS_CVODE") = quadcopter::kHasCvode;

  py::class_<Schedule>(m, "Schedule", R"doc(
Piecewise-constant rotor speeds: ``speeds[i]`` applies on ``[times[i], times[i+1])`` and the last
row from ``times[-1]`` on (the first row also before ``times[0]``).

The variable-step methods stop exactly at every breakpoint and restart there when the speeds change.
Breakpoints within 64 eps (relative, at least 1) of each other are one breakpoint: the solver stops
at the first and applies the row in force after the last, so a row that lasts less than that is
skipped (as a fixed step of rk4 or euler skips it unless the step starts inside it).

Parameters
----------
times : array_like, shape (n,)
    Breakpoints [s], strictly increasing.
speeds : array_like, shape (n, 4)
    Rotor speeds [rad/s], finite and >= 0.
)doc")
      .def(py::init(&make_schedule), py::arg("times"), py::arg("speeds"))
      .def(py::pickle(
          [](const Schedule& s) {
            return py::make_tuple(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(s.times().data(), s.times().size())),
                                  s.speeds());
          },
          [](const py::tuple& t) {
            if (t.size() != 2) throw py::value_error("Schedule: bad pickle state (expected (times, speeds))");
            return make_schedule(t[0].cast<ArrayLike>(), t[1].cast<ArrayLike>());
          }))
      .def_property_readonly("times", [](const Schedule& s) {
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(s.times().data(), s.times().size()));
      }, "Breakpoints [s].")
      .def_property_readonly("speeds", [](const Schedule& s) { return s.speeds(); }, "Rotor speeds (n, 4) [rad/s].")
      .def("__call__", [](const Schedule& s, double t) { return Input(s(t)); }, py::arg("t"),
           "Rotor speeds in force at time t.");

  // The GC sees the callable an Event holds (tp_traverse), so that an Event whose g refers back to
  // its owner (self.event = Event(self.g)) is collected with it; tp_clear drops g.
  py::class_<PyEvent>(m, "Event", py::custom_type_setup([](PyHeapTypeObject* heap_type) {
    PyTypeObject* type = &heap_type->ht_type;
    type->tp_flags |= Py_TPFLAGS_HAVE_GC;
    type->tp_traverse = [](PyObject* self, visitproc visit, void* arg) {
      Py_VISIT(Py_TYPE(self));
      if (py::detail::is_holder_constructed(self))
        if (auto* f = py::cast<PyEvent&>(py::handle(self)).event.g.target<PyEventFn>()) Py_VISIT(f->g.ptr());
      return 0;
    };
    type->tp_clear = [](PyObject* self) {
      if (py::detail::is_holder_constructed(self)) py::cast<PyEvent&>(py::handle(self)).event.g = nullptr;
      return 0;
    };
  }), R"doc(
An event ``g(t, x) = 0`` for the variable-step methods (rk45, cvode-bdf, cvode-adams), located on
the solver's dense output (rk45) or by CVODE's root finding.

Parameters
----------
g : callable
    ``g(t, x) -> float`` with ``x`` of shape (n_states,) of the model simulated. Called from the integration loop (the GIL is held
    for the whole run); exceptions propagate.
name : str
    Reported in ``Trajectory.events`` and in the stop message.
direction : {-1, 0, +1}
    Only crossings where g decreases (-1) / increases (+1) through zero; 0: both.
terminal : bool
    Stop the run at the event (``Trajectory.status == "event"``); otherwise record it and go on.

See also ``Event.crossing`` (a state component reaching a value; evaluated in C++, GIL released).
)doc")
      .def(py::init([](const py::function& g, const std::string& name, int direction, bool terminal) {
             PyEvent pe;
             pe.python = true;
             pe.event.name = name.empty() ? std::string(py::str(py::getattr(g, "__name__", py::str("event")))) : name;
             pe.event.direction = checked_direction(direction);
             pe.event.terminal = terminal;
             pe.event.g = PyEventFn{g, pe.event.name};
             return pe;
           }),
           py::arg("g"), py::kw_only(), py::arg("name") = "", py::arg("direction") = 0, py::arg("terminal") = true)
      .def_static(
          "crossing",
          [](const py::object& state, double value, int direction, bool terminal, const std::string& name) {
            if (!std::isfinite(value)) throw py::value_error("value must be finite");
            const int i = state_index(state);
            PyEvent pe;
            std::ostringstream label;
            label << state_label(state, i) << " = " << value;
            pe.event = Event::crossing(name.empty() ? label.str() : name, i, value, checked_direction(direction), terminal,
                                       crossing_states().max_states);
            if (py::isinstance<py::str>(state)) pe.state_name = state.cast<std::string>();
            pe.value = value;
            return pe;
          },
          py::arg("state"), py::arg("value"), py::kw_only(), py::arg("direction") = 0, py::arg("terminal") = true,
          py::arg("name") = "", R"doc(
The event ``x[state] = value``, e.g. ground contact ``Event.crossing("z", 0.0, direction=-1)``.
``state`` is a state name (``STATE_NAMES`` of the model simulated, e.g. ``"qw"`` for
``NewtonEulerQuaternion``; resolved when the run starts, ValueError if the model has no such state)
or an index. Evaluated in C++.
)doc")
      .def_property_readonly("name", [](const PyEvent& e) { return e.event.name; })
      .def_property_readonly("direction", [](const PyEvent& e) { return e.event.direction; })
      .def_property_readonly("terminal", [](const PyEvent& e) { return e.event.terminal; })
      .def(
          "__call__",
          [](const PyEvent& e, double t, const ArrayLike& x) {
            const DoubleArray a = as_double_array(x, "x");
            if (a.ndim() != 1 || a.shape(0) <= e.event.state_index || a.shape(0) > crossing_states().max_states)
              throw py::value_error("x must be one state (n,) of a model, with n > " + std::to_string(e.event.state_index) +
                                    " for this event, got " + shape_of(a));
            require_finite(a.data(), a.size(), "x");
            return e.event.g(t, Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0)));
          },
          py::arg("t"), py::arg("x"), "g(t, x), x of shape (n_states,) of the model it watches.")
      .def("__repr__", [](const PyEvent& e) {
        std::ostringstream os;
        os << "Event(name='" << e.event.name << "', direction=" << e.event.direction
           << ", terminal=" << (e.event.terminal ? "True" : "False") << ")";
        return os.str();
      });

  py::list fixed, variable;
  for (const quadcopter::Method k : quadcopter::kMethods)
    (quadcopter::is_variable_step(k) ? variable : fixed).append(quadcopter::to_string(k));
  m.attr("FIXED_STEP_METHODS") = py::tuple(fixed);
  m.attr("VARIABLE_STEP_METHODS") = py::tuple(variable);
  m.attr("CONTROL_MODES") = py::make_tuple(quadcopter::to_string(quadcopter::ControlMode::sampled),
                                           quadcopter::to_string(quadcopter::ControlMode::continuous));

  py::class_<PySimulateOptions>(m, "SimulateOptions", R"doc(
Options of one ``simulate`` run, converted and validated once, in C++ (``quadcopter::SimulateOptions``
and ``validate_options``). ``simulate`` builds one from its keywords; build one yourself to check or
reuse a set of options. The parameters are ``simulate``'s (see there); None means "not given" (the
C++ default), and a variable-step option given to a fixed-step method is an error. Read-only.
)doc")
      .def(py::init(&make_options), py::kw_only(), py::arg("t_final"), py::arg("dt") = py::none(),
           py::arg("method") = "rk4", py::arg("record_every") = 1, py::arg("rtol") = py::none(),
           py::arg("atol") = py::none(), py::arg("max_steps") = py::none(), py::arg("max_step") = py::none(),
           py::arg("first_step") = py::none(), py::arg("t_eval") = py::none(), py::arg("events") = py::none(),
           py::arg("jacobian") = py::none(), py::arg("control_dt") = py::none(), py::arg("control") = py::none())
      .def_property_readonly("t_final", [](const PySimulateOptions& o) { return o.opt.t_final; })
      .def_property_readonly("dt", [](const PySimulateOptions& o) { return o.opt.dt; })
      .def_property_readonly("method", [](const PySimulateOptions& o) { return std::string(quadcopter::to_string(o.opt.method)); },
                             "The method's canonical name (\"cvode\" reads \"cvode-bdf\").")
      .def_property_readonly("variable_step", [](const PySimulateOptions& o) { return quadcopter::is_variable_step(o.opt.method); })
      .def_property_readonly("record_every", [](const PySimulateOptions& o) { return o.opt.record_every; })
      .def_property_readonly("rtol", [](const PySimulateOptions& o) { return o.opt.rtol; })
      .def_property_readonly("atol", [](const PySimulateOptions& o) -> py::object {
        if (o.opt.atol_state.empty()) return py::float_(o.opt.atol);
        return py::cast(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(o.opt.atol_state.data(),
                                                                           static_cast<Eigen::Index>(o.opt.atol_state.size()))));
      }, "A number, or one per state.")
      .def_property_readonly("max_steps", [](const PySimulateOptions& o) { return o.opt.max_steps; })
      .def_property_readonly("max_step", [](const PySimulateOptions& o) { return o.opt.max_step; })
      .def_property_readonly("first_step", [](const PySimulateOptions& o) { return o.opt.first_step; })
      .def_property_readonly("t_eval", [](const PySimulateOptions& o) {
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(o.opt.t_eval.data(), static_cast<Eigen::Index>(o.opt.t_eval.size())));
      })
      .def_property_readonly("n_events", [](const PySimulateOptions& o) { return o.opt.events.size(); })
      .def_property_readonly("jacobian", [](const PySimulateOptions& o) { return std::string(quadcopter::to_string(o.opt.jacobian)); })
      .def_property_readonly("control_dt", [](const PySimulateOptions& o) { return o.opt.control_dt; })
      .def_property_readonly("control", [](const PySimulateOptions& o) { return std::string(quadcopter::to_string(o.opt.control)); })
      .def("__repr__", [](const PySimulateOptions& o) {
        std::ostringstream os;
        os << "SimulateOptions(t_final=" << o.opt.t_final << ", dt=" << o.opt.dt << ", method='"
           << quadcopter::to_string(o.opt.method) << "', record_every=" << o.opt.record_every;
        if (quadcopter::is_variable_step(o.opt.method))
          os << ", rtol=" << o.opt.rtol << ", max_steps=" << o.opt.max_steps << ", events=" << o.opt.events.size();
        os << ", control='" << quadcopter::to_string(o.opt.control) << "', control_dt=" << o.opt.control_dt << ")";
        return os.str();
      });

  bind_simulate_parts(m, std::make_index_sequence<kSimulateParts>{});
}

}  // namespace qcb
