#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "bind_simulate.hpp"

namespace qcb {
namespace {

py::dict stats_dict(const quadcopter::SolverStats& s) {
  py::dict d;
  d["steps"] = s.steps;
  d["rhs_evals"] = s.rhs_evals;
  d["rhs_evals_jacobian"] = s.rhs_evals_jacobian;
  d["jac_evals"] = s.jac_evals;
  d["err_test_fails"] = s.err_test_fails;
  d["nonlin_iters"] = s.nonlin_iters;
  d["nonlin_conv_fails"] = s.nonlin_conv_fails;
  d["lin_setups"] = s.lin_setups;
  d["root_evals"] = s.root_evals;
  d["input_updates"] = s.input_updates;
  d["reinits"] = s.reinits;
  return d;
}

}  // namespace

py::tuple pack(quadcopter::Trajectory<double>&& tr) {
  const std::string status = quadcopter::to_string(tr.status);
  py::list events;
  for (const auto& e : tr.events)
    events.append(py::make_tuple(e.index, e.name, e.t, e.direction, State(e.x)));
  py::dict stats = stats_dict(tr.stats);
  return py::make_tuple(to_numpy(std::move(tr.t)), to_numpy(std::move(tr.x)), to_numpy(std::move(tr.u)),
                        status, tr.message, tr.steps, stats, events);
}

namespace {

/// _simulate's overloads, part by part, so in the order of BoundModels.
template <std::size_t... Part>
void bind_simulate_parts(py::module_& m, std::index_sequence<Part...>) {
  (bind_simulate_part<Part>(m), ...);
}

int state_index(const py::object& state) {
  if (py::isinstance<py::str>(state)) {
    const std::string name = state.cast<std::string>();
    for (int i = 0; i < quadcopter::kStateSize; ++i)
      if (name == quadcopter::kStateNames[i]) return i;
    std::string valid;
    for (const char* n : quadcopter::kStateNames) valid += (valid.empty() ? "" : ", ") + std::string(n);
    throw py::value_error("unknown state name '" + name + "'; valid: " + valid);
  }
  if (py::isinstance<py::int_>(state)) {
    const int i = state.cast<int>();
    if (i < 0 || i >= quadcopter::kStateSize)
      throw py::value_error("state index " + std::to_string(i) + " is outside [0, 12)");
    return i;
  }
  throw py::value_error("state must be a state name (e.g. 'z') or an index");
}

int checked_direction(int d) {
  if (d < -1 || d > 1) throw py::value_error("direction must be -1, 0 or +1, got " + std::to_string(d));
  return d;
}

}  // namespace

void bind_sim(py::module_& m) {
  m.attr("HAS_CVODE") = quadcopter::kHasCvode;

  py::class_<Schedule>(m, "Schedule", R"doc(
Piecewise-constant rotor speeds: ``speeds[i]`` applies on ``[times[i], times[i+1])`` and the last
row from ``times[-1]`` on (the first row also before ``times[0]``).

The variable-step methods stop exactly at every breakpoint and restart there when the speeds change.

Parameters
----------
times : array_like, shape (n,)
    Breakpoints [s], strictly increasing.
speeds : array_like, shape (n, 4)
    Rotor speeds [rad/s], finite and >= 0.
)doc")
      .def(py::init([](const py::object& times, const py::object& speeds) {
             const DoubleArray t = as_double_array(times, "times");
             const DoubleArray s = as_double_array(speeds, "speeds");
             if (t.ndim() != 1) throw py::value_error("times must have shape (n,), got " + shape_of(t));
             if (s.ndim() != 2 || s.shape(1) != 4 || s.shape(0) != t.shape(0))
               throw py::value_error("speeds must have shape (" + std::to_string(t.shape(0)) + ", 4), got " +
                                     shape_of(s));
             std::vector<double> tv(t.data(), t.data() + t.shape(0));
             Schedule::Table table = Eigen::Map<const Schedule::Table>(s.data(), s.shape(0), 4);
             return Schedule(std::move(tv), std::move(table));
           }),
           py::arg("times"), py::arg("speeds"))
      .def_property_readonly("times", [](const Schedule& s) {
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(s.times().data(), s.times().size()));
      }, "Breakpoints [s].")
      .def_property_readonly("speeds", [](const Schedule& s) { return s.speeds(); }, "Rotor speeds (n, 4) [rad/s].")
      .def("__call__", [](const Schedule& s, double t) { return Input(s(t)); }, py::arg("t"),
           "Rotor speeds in force at time t.");

  py::class_<PyEvent>(m, "Event", R"doc(
An event ``g(t, x) = 0`` for the variable-step methods (rk45, cvode-bdf, cvode-adams), located on
the solver's dense output (rk45) or by CVODE's root finding.

Parameters
----------
g : callable
    ``g(t, x) -> float`` with ``x`` of shape (12,). Called from the integration loop (the GIL is held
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
             const std::string label = pe.event.name;
             pe.event.g = [g, label](double t, const Event::StateRef& x) -> double {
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
             };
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
            label << quadcopter::kStateNames[i] << " = " << value;
            pe.event = Event::crossing(name.empty() ? label.str() : name, i, value, checked_direction(direction), terminal);
            return pe;
          },
          py::arg("state"), py::arg("value"), py::kw_only(), py::arg("direction") = 0, py::arg("terminal") = true,
          py::arg("name") = "", R"doc(
The event ``x[state] = value``, e.g. ground contact ``Event.crossing("z", 0.0, direction=-1)``.
``state`` is a name of ``STATE_NAMES`` or an index. Evaluated in C++.
)doc")
      .def_property_readonly("name", [](const PyEvent& e) { return e.event.name; })
      .def_property_readonly("direction", [](const PyEvent& e) { return e.event.direction; })
      .def_property_readonly("terminal", [](const PyEvent& e) { return e.event.terminal; })
      .def(
          "__call__",
          [](const PyEvent& e, double t, const py::object& x) { return e.event.g(t, to_vector<12>(x, "x")); },
          py::arg("t"), py::arg("x"), "g(t, x).")
      .def("__repr__", [](const PyEvent& e) {
        std::ostringstream os;
        os << "Event(name='" << e.event.name << "', direction=" << e.event.direction
           << ", terminal=" << (e.event.terminal ? "True" : "False") << ")";
        return os.str();
      });

  bind_simulate_parts(m, std::make_index_sequence<kSimulateParts>{});
}

}  // namespace qcb
