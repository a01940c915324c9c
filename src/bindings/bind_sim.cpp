#include "common.hpp"

namespace qcb {
namespace {

using Schedule = quadcopter::Schedule<double>;

/// Wraps an input source so that a long run with the GIL released still answers Ctrl-C.
template <class Fn>
struct Interruptible {
  Fn fn;
  long calls = 0;
  template <class S>
  Input operator()(double t, const S& x) {
    if ((++calls & 0xFFFF) == 0) {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    return fn(t, x);
  }
};

py::tuple pack(quadcopter::Trajectory<double>&& tr) {
  const std::string status = quadcopter::to_string(tr.status);
  return py::make_tuple(to_numpy(std::move(tr.t)), to_numpy(std::move(tr.x)), to_numpy(std::move(tr.u)),
                        status, tr.message, tr.steps);
}

/// quadcopter._core._simulate for one model type (overloaded on the model's class).
template <class M>
void def_simulate(py::module_& m) {
  using MState = typename M::State;
  m.def(
      "_simulate",
      [](const M& model, const py::object& x0_obj, const py::object& omega, double t_final, double dt,
         const std::string& method, int record_every) {
        quadcopter::SimulateOptions opt;
        opt.t_final = t_final;
        opt.dt = dt;
        opt.method = quadcopter::method_from_string(method);
        opt.record_every = record_every;
        const MState x0 = to_state<M>(x0_obj, "x0");
        quadcopter::validate_options(opt);
        quadcopter::validate_initial_state(model, x0);

        if (py::isinstance<Schedule>(omega)) {
          const Schedule& sched = omega.cast<const Schedule&>();
          quadcopter::Trajectory<double> tr;
          {
            py::gil_scoped_release nogil;
            tr = quadcopter::simulate(model, x0, Interruptible<const Schedule&>{sched}, opt);
          }
          return pack(std::move(tr));
        }
        if (PyCallable_Check(omega.ptr())) {
          // The callable runs with the GIL held; its exceptions propagate unchanged.
          auto fn = [&](double t, const MState& x) -> Input {
            py::object r = omega(t, to_numpy(MState(x)));
            return to_vector<4>(r, "omega(t, x) return value");
          };
          return pack(quadcopter::simulate(model, x0, fn, opt));
        }
        const Input w = to_rotor_speeds(omega, model.params());
        auto constant = [w](double, const MState&) { return w; };
        quadcopter::Trajectory<double> tr;
        {
          py::gil_scoped_release nogil;
          tr = quadcopter::simulate(model, x0, Interruptible<decltype(constant)>{constant}, opt);
        }
        return pack(std::move(tr));
      },
      py::arg("model"), py::arg("x0"), py::arg("omega"), py::arg("t_final"), py::arg("dt"),
      py::arg("method") = "rk4", py::arg("record_every") = 1,
      "Low-level fixed-step simulation; use quadcopter.simulate, which wraps the result.");

}

}  // namespace

void bind_sim(py::module_& m) {
  py::class_<Schedule>(m, "Schedule", R"doc(
Piecewise-constant rotor speeds: ``speeds[i]`` applies on ``[times[i], times[i+1])`` and the last
row from ``times[-1]`` on (the first row also before ``times[0]``).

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

  def_simulate<Model>(m);

  const quadcopter::OpenLoopSteps d;
  m.def(
      "luukkonen_open_loop_schedule",
      [](const Params& p, double climb, double roll, double pitch, double yaw) {
        return quadcopter::luukkonen_open_loop_schedule(p, {climb, roll, pitch, yaw});
      },
      py::arg("params") = Params{}, py::kw_only(), py::arg("climb") = d.climb, py::arg("roll") = d.roll,
      py::arg("pitch") = d.pitch, py::arg("yaw") = d.yaw, R"doc(
Rotor-speed schedule of Luukkonen (2011) section 3: eight 0.25 s phases around hover (climb and stop,
roll and stop, pitch and stop, yaw and stop), then hover. The steps [rad/s] are this engine's choice
(the paper prints none), tuned to its reported outcomes.
)doc");
}

}  // namespace qcb
