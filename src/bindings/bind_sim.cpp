#include <cstddef>
#include <exception>
#include <limits>
#include <utility>
#include <vector>

#include "bind_simulate.hpp"

namespace qcb {
namespace {

using quadcopter::SolverStats;

py::dict stats_dict(const SolverStats& s) {
  py::dict d;
  quadcopter::for_each_stat([&](const char* name, long SolverStats::*field) { d[name] = s.*field; });
  return d;
}

std::size_t stat_count() {
  std::size_t n = 0;
  quadcopter::for_each_stat([&](const char*, long SolverStats::*) { ++n; });
  return n;
}

/// quadcopter.SolverStats: read-only attributes, and the read-only mapping interface
/// (stats["steps"], keys(), items(), dict(stats)) over the same fields.
void bind_solver_stats(py::module_& m) {
  py::class_<SolverStats> c(m, "SolverStats", R"doc(
What the integrator did during a run (``Trajectory.stats``): counts, zero for what the method does
not do (e.g. ``jac_evals`` for rk4). Fields: steps, rhs_evals, rhs_evals_jacobian, jac_evals, err_test_fails,
nonlin_iters, nonlin_conv_fails, lin_setups, root_evals, input_updates, reinits (see
``SolverStats.FIELDS``). Read as attributes (``stats.steps``) or as a read-only mapping
(``stats["steps"]``, ``dict(stats)``).
)doc");
  c.def(py::init<>());
  py::list fields;
  quadcopter::for_each_stat([&](const char* name, long SolverStats::*field) {
    c.def_readonly(name, field);
    fields.append(name);
  });
  c.attr("FIELDS") = py::tuple(fields);
  c.def("as_dict", &stats_dict, "The fields as a new dict.")
      .def("keys", [](const SolverStats& s) { return stats_dict(s).attr("keys")(); })
      .def("items", [](const SolverStats& s) { return stats_dict(s).attr("items")(); })
      .def("values", [](const SolverStats& s) { return stats_dict(s).attr("values")(); })
      .def("__len__", [](const SolverStats&) { return stat_count(); })
      .def("__iter__", [](const SolverStats& s) { return py::iter(stats_dict(s)); })
      .def("__contains__", [](const SolverStats& s, const py::object& k) { return stats_dict(s).contains(k); })
      .def("__getitem__", [](const SolverStats& s, const std::string& k) -> py::object {
        py::dict d = stats_dict(s);
        if (!d.contains(k)) throw py::key_error("SolverStats has no field '" + k + "'");
        return d[py::str(k)];  // a new reference, not an accessor into the local dict
      }, py::arg("name"))
      .def("__eq__", [](const SolverStats& a, const SolverStats& b) {
        bool eq = true;
        quadcopter::for_each_stat([&](const char*, long SolverStats::*f) { eq = eq && a.*f == b.*f; });
        return eq;
      }, py::is_operator())
      .def("__repr__", [](const SolverStats& s) {
        std::string r = "SolverStats(";
        bool first = true;
        quadcopter::for_each_stat([&](const char* name, long SolverStats::*f) {
          r += (first ? "" : ", ") + std::string(name) + "=" + std::to_string(s.*f);
          first = false;
        });
        return r + ")";
      })
      .def(py::pickle([](const SolverStats& s) { return py::tuple(stats_dict(s).attr("values")()); },
                      [](const py::tuple& t) {
                        SolverStats s;
                        std::size_t i = 0;
                        if (t.size() != stat_count())
                          throw py::value_error("SolverStats: wrong pickle state");
                        quadcopter::for_each_stat([&](const char*, long SolverStats::*f) { s.*f = t[i++].cast<long>(); });
                        return s;
                      }));
}

}  // namespace

namespace {
/// The Python exception of what an input threw (Status::input_error): a Python one as raised, a C++
/// one as pybind11 translates it when it leaves a bound function (its translators and the module's:
/// ValueError for std::invalid_argument, ...); None without one. GIL held.
py::object python_exception(const std::exception_ptr& e) {
  if (!e) return py::none();
  try {
    std::rethrow_exception(e);
  } catch (const py::error_already_set& err) {
    return err.value();
  } catch (...) {
    py::detail::try_translate_exceptions();  // sets the Python error, as for any bound call
  }
  const py::error_already_set fetched;  // takes the error just set
  return fetched.value();
}

template <int N>
py::tuple pack_trajectory(quadcopter::Trajectory<double, N, quadcopter::kInputSize>&& tr) {
  const std::string status = quadcopter::to_string(tr.status);
  py::list events;
  for (const auto& e : tr.events)
    events.append(py::make_tuple(e.index, e.name, e.t, e.direction, Eigen::Matrix<double, N, 1>(e.x)));
  return py::make_tuple(to_numpy(std::move(tr.t)), to_numpy(std::move(tr.x)), to_numpy(std::move(tr.u)),
                        status, tr.message, tr.steps, py::cast(tr.stats), events, python_exception(tr.error));
}
}  // namespace

py::tuple pack(quadcopter::Trajectory<double>&& tr) { return pack_trajectory(std::move(tr)); }
py::tuple pack(quadcopter::Trajectory<double, quadcopter::kQuaternionStateSize, quadcopter::kInputSize>&& tr) {
  return pack_trajectory(std::move(tr));
}
// The motored models: NewtonEuler and NewtonEulerQuaternion with the four rotor speeds appended.
py::tuple pack(quadcopter::Trajectory<double, quadcopter::kStateSize + 4, quadcopter::kInputSize>&& tr) {
  return pack_trajectory(std::move(tr));
}
py::tuple pack(quadcopter::Trajectory<double, quadcopter::kQuaternionStateSize + 4, quadcopter::kInputSize>&& tr) {
  return pack_trajectory(std::move(tr));
}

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

/// The state names an Event.crossing may watch: the 12-state models' and the quaternion model's
/// (their union); _simulate resolves the name again against the model it runs (resolve_crossings).
using QuaternionModel = quadcopter::NewtonEulerQuaternion<double>;

int state_index(const py::object& state) {
  if (py::isinstance<py::str>(state)) {
    const std::string name = state.cast<std::string>();
    for (int i = 0; i < quadcopter::kStateSize; ++i)
      if (name == quadcopter::kStateNames[static_cast<std::size_t>(i)]) return i;
    for (int i = 0; i < QuaternionModel::kStates; ++i)
      if (name == QuaternionModel::kStateNames[static_cast<std::size_t>(i)]) return i;
    std::string valid;
    for (const char* n : quadcopter::kStateNames) valid += (valid.empty() ? "" : ", ") + std::string(n);
    valid += "; NewtonEulerQuaternion: ";
    for (int i = 0; i < QuaternionModel::kStates; ++i)
      valid += (i == 0 ? "" : ", ") + std::string(QuaternionModel::kStateNames[static_cast<std::size_t>(i)]);
    throw py::value_error("unknown state name '" + name + "'; valid: " + valid);
  }
  if (py::isinstance<py::int_>(state)) {
    const int i = state.cast<int>();
    if (i < 0 || i >= QuaternionModel::kStates)
      throw py::value_error("state index " + std::to_string(i) + " is outside [0, " +
                            std::to_string(QuaternionModel::kStates) + ") (the simulated model's n_states is checked too)");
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
                                       QuaternionModel::kStates);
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
            if (a.ndim() == 1 && a.shape(0) == QuaternionModel::kStates)
              return e.event.g(t, to_vector<QuaternionModel::kStates>(x, "x"));
            if (e.event.state_index >= quadcopter::kStateSize)
              throw py::value_error("x must have shape (13,) for this event, got " + shape_of(a));
            return e.event.g(t, to_vector<12>(x, "x"));
          },
          py::arg("t"), py::arg("x"), "g(t, x), x of shape (12,) or (13,).")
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
