// The results of a run as Python sees them: quadcopter.SolverStats (built from for_each_stat) and
// pack(), the tuple _simulate and _run_scenario return (samples, status, stats, events, and the
// Python exception an input threw). Split from bind_sim.cpp, which binds the options and inputs.
#include <cstddef>
#include <exception>
#include <string>
#include <utility>

#include "sim/bind_simulate.hpp"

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

}  // namespace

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
}  // namespace

py::tuple pack_parts(py::array t, py::array x, py::array u, quadcopter::Status status, const std::string& message,
                     long steps, const quadcopter::SolverStats& stats, py::list events, const std::exception_ptr& error) {
  return py::make_tuple(std::move(t), std::move(x), std::move(u), quadcopter::to_string(status), message, steps,
                        py::cast(stats), std::move(events), python_exception(error));
}

}  // namespace qcb
