// quadcopter.Controller: the base class every controller derives from, its trampoline for Python
// subclasses (PyController) and controller_jacobian, the du/dx that simulate's closed loop uses.
// Registered before every controller class (bind_control.cpp, bind_lqr.cpp derive from it).
// The controller headers (not the umbrella header: common.hpp says why); each brings its
// ControllerJacobian, which input_jacobian below must see.
#include <quadcopter/control/lqr.hpp>
#include <quadcopter/control/pd.hpp>
#include <quadcopter/control/se3.hpp>
#include <quadcopter/control/trajectory_tracking.hpp>

#include "bound_models.hpp"
#include "common.hpp"

namespace qcb {
namespace {

using quadcopter::Controller;

/// Python subclasses of quadcopter.Controller: compute(t, x) is overridden in Python.
class PyController : public Controller {
 public:
  Input compute(double t, const State& x) override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const Controller*>(this), "compute");
    if (!f) throw py::type_error("quadcopter.Controller subclasses must define compute(self, t, x)");
    return to_vector<4>(f(t, to_numpy(State(x))), "compute(t, x) return value");
  }
  void reset() override { PYBIND11_OVERRIDE(void, Controller, reset, ); }
  bool is_stateless() const override { PYBIND11_OVERRIDE(bool, Controller, is_stateless, ); }
  std::vector<double> stop_times() const override { PYBIND11_OVERRIDE(std::vector<double>, Controller, stop_times, ); }
  /// A Python jacobian(t, x) returning du/dx (4, 12), or None (then simulate differences compute).
  bool python_jacobian(double t, const State& x, InputJacobian& du_dx) const {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const Controller*>(this), "jacobian");
    if (!f) return false;
    py::object r = f(t, to_numpy(State(x)));
    if (r.is_none()) return false;
    du_dx = to_vector_matrix<4, 12>(r, "jacobian(t, x) return value");
    return true;
  }
};

}  // namespace

/// du/dx of any bound controller: the library's, exactly (quadcopter::input_jacobian: AutoDiff,
/// compiled here once for every bound controller type); a Python subclass through its jacobian(t, x).
bool controller_jacobian(const Controller& c, double t, const quadcopter::StateVector<double>& x,
                         Controller::InputJacobian& du_dx) {
  if (auto* p = dynamic_cast<const quadcopter::PdController*>(&c)) return quadcopter::input_jacobian(*p, t, x, du_dx);
  if (auto* p = dynamic_cast<const quadcopter::FeedforwardController*>(&c))
    return quadcopter::input_jacobian(*p, t, x, du_dx);
  if (auto* p = dynamic_cast<const quadcopter::IntegratedPdController*>(&c))
    return quadcopter::input_jacobian(*p, t, x, du_dx);
  if (auto* p = dynamic_cast<const quadcopter::Se3Controller*>(&c)) return quadcopter::input_jacobian(*p, t, x, du_dx);
  bool found = false, ok = false;
  for_each_model([&](auto bound) {
    using B = decltype(bound);
    if constexpr (B::kLqrClass != nullptr) {
      if (auto* p = dynamic_cast<const quadcopter::LqrController<typename B::Model>*>(&c)) {
        found = true;
        ok = quadcopter::input_jacobian(*p, t, x, du_dx);
      }
    }
  });
  if (found) return ok;
  if (auto* p = dynamic_cast<const PyController*>(&c)) return p->python_jacobian(t, x, du_dx);
  return false;  // CheckpointController: it has memory, and is never run continuously
}

void bind_controller(py::module_& m) {
  py::class_<Controller, PyController>(m, "Controller", R"doc(
Base class of every controller: ``compute(t, x) -> omega`` (rotor speeds [rad/s], shape (4,)).

Subclass it in Python and override ``compute`` (and ``reset`` / ``is_stateless`` if it has memory);
``simulate`` calls it from the integration loop. The C++ controllers (``PdController``,
``FeedforwardController``, ``IntegratedPdController``, ``CheckpointController``, ``LqrController``)
derive from it too and run entirely in C++ (the GIL is released); they are final (subclassing one
raises TypeError), since ``simulate`` would run their C++ law and ignore a Python override:
subclass ``Controller`` and call one of them from ``compute`` instead.
)doc")
      .def(py::init<>())
      .def(
          "compute", [](Controller& c, double t, const ArrayLike& x) { return Input(c.compute(t, to_vector<12>(x, "x"))); },
          py::arg("t"), py::arg("x"), "Rotor speeds [rad/s] at time t [s] in state x (12,).")
      .def(
          "__call__", [](Controller& c, double t, const ArrayLike& x) { return Input(c.compute(t, to_vector<12>(x, "x"))); },
          py::arg("t"), py::arg("x"))
      .def("reset", &Controller::reset, "Back to the initial internal state (controllers with memory).")
      .def("is_stateless", &Controller::is_stateless,
           "True when compute depends only on (t, x), so that it may run with control='continuous'.")
      .def("stop_times", &Controller::stop_times, R"doc(
Times [s] where ``compute`` is not smooth in t: the piece boundaries of a ``FeedforwardController``'s
or ``IntegratedPdController``'s plan, the breakpoints of an ``Se3Controller``'s reference (a flip's
start and end). With ``control="continuous"`` the variable-step methods stop and restart there
instead of stepping across a kink. A Python subclass may override it (a list of floats); the
default has none.
)doc")
      .def("accepts_quaternion_state", &Controller::accepts_quaternion_state,
           "True when the controller also flies quaternion-attitude states (NewtonEulerQuaternion, 13 states; "
           "Se3Controller); the others take the 12-state (Euler-angle) layout only.")
      .def(
          "jacobian",
          [](const Controller& c, double t, const ArrayLike& x) -> py::object {
            // A Python subclass reaching the base (super().jacobian) has none: not its own override again.
            if (dynamic_cast<const PyController*>(&c) != nullptr) return py::none();
            Controller::InputJacobian J;
            if (!controller_jacobian(c, t, to_vector<12>(x, "x"), J)) return py::none();
            return to_numpy(Eigen::Matrix<double, 4, 12, Eigen::RowMajor>(J));
          },
          py::arg("t"), py::arg("x"), R"doc(
du/dx of ``compute`` at (t, x): the derivative of the rotor speeds with respect to the state, shape
(4, 12), or None when the controller has none.

The C++ controllers differentiate their own law exactly (automatic differentiation; at a saturating
rotor, the derivative of the active branch). A Python subclass may override it (return the (4, 12)
array, or None). ``simulate(..., control="continuous")`` with a CVODE method uses it for the exact
Newton matrix of the closed loop, and differences ``compute`` where it is None.
)doc");
}

}  // namespace qcb
