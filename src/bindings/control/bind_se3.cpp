// The geometric SE(3) tracking controller (control/se3.hpp): Se3Gains, the flat references (the
// library's and Python subclasses of FlatReference) and Se3Controller.
#include <memory>

#include <quadcopter/control/se3.hpp>

#include "bind_params.hpp"
#include "common.hpp"

namespace qcb {

namespace {

using quadcopter::AttitudeCommand;
using quadcopter::Controller;
using quadcopter::FlatOutput;
using quadcopter::FlatReference;
using Mat3 = Eigen::Matrix3d;

/// A mapping with the keys of flat_dict (missing keys: zero) -> FlatOutput, every entry finite.
FlatOutput to_flat_output(const py::handle& obj) {
  if (!py::isinstance<py::dict>(obj))
    throw py::value_error("FlatReference.at(t) must return a dict with keys pos, vel, acc, jerk, snap (3,), "
                          "psi, psi_dot, psi_ddot (missing ones are zero)");
  const py::dict d = py::reinterpret_borrow<py::dict>(obj);
  for (const auto& item : d) {
    const std::string k = py::str(item.first);
    if (k != "pos" && k != "vel" && k != "acc" && k != "jerk" && k != "snap" && k != "psi" && k != "psi_dot" &&
        k != "psi_ddot")
      throw py::value_error("FlatReference.at(t): unknown key '" + k + "'");
  }
  FlatOutput f;
  auto vec = [&](const char* k, Vec3& out) {
    if (d.contains(k)) out = to_vector<3>(d[k], k);
  };
  auto num = [&](const char* k, double& out) {
    if (d.contains(k)) out = to_finite(d[k].cast<double>(), k);
  };
  vec("pos", f.pos), vec("vel", f.vel), vec("acc", f.acc), vec("jerk", f.jerk), vec("snap", f.snap);
  num("psi", f.psi), num("psi_dot", f.psi_dot), num("psi_ddot", f.psi_ddot);
  return f;
}

/// Python subclasses of FlatReference: at(t) (required) and attitude(t) (optional: None or a dict
/// R_c (3, 3), thrust, w_c (3,), w_c_dot (3,)). The GIL is taken for each call (the integration
/// loop may run without it).
class PyFlatReference : public FlatReference {
 public:
  FlatOutput at(double t) const override {
    py::gil_scoped_acquire gil;
    const py::function f = py::get_override(static_cast<const FlatReference*>(this), "at");
    if (!f) throw py::type_error("FlatReference subclasses must override at(t)");
    return to_flat_output(f(t));
  }
  bool attitude(double t, AttitudeCommand<double>& cmd) const override {
    py::gil_scoped_acquire gil;
    const py::function f = py::get_override(static_cast<const FlatReference*>(this), "attitude");
    if (!f) return false;
    const py::object r = f(t);
    if (r.is_none()) return false;
    if (!py::isinstance<py::dict>(r))
      throw py::value_error("FlatReference.attitude(t) must return None or a dict with R_c, thrust, w_c, w_c_dot");
    const py::dict d = py::reinterpret_borrow<py::dict>(r);
    if (!d.contains("R_c") || !d.contains("thrust"))
      throw py::value_error("FlatReference.attitude(t): the dict needs R_c (3, 3) and thrust [N]");
    const Mat3 R = d["R_c"].cast<Mat3>();
    if (!R.allFinite() || (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
        R.determinant() < 0.0)
      throw py::value_error("FlatReference.attitude(t): R_c must be a rotation matrix (orthonormal, det +1)");
    cmd.R_c = R;
    cmd.thrust = to_finite(d["thrust"].cast<double>(), "thrust");
    cmd.w_c = d.contains("w_c") ? to_vector<3>(d["w_c"], "w_c") : Vec3::Zero();
    cmd.w_c_dot = d.contains("w_c_dot") ? to_vector<3>(d["w_c_dot"], "w_c_dot") : Vec3::Zero();
    return true;
  }
  std::vector<double> breakpoints() const override { PYBIND11_OVERRIDE(std::vector<double>, FlatReference, breakpoints, ); }
};

py::object attitude_dict(const FlatReference& r, double t) {
  AttitudeCommand<double> c;
  if (!r.attitude(t, c)) return py::none();
  py::dict d;
  d["R_c"] = Mat3(c.R_c);
  d["thrust"] = c.thrust;
  d["w_c"] = Vec3(c.w_c);
  d["w_c_dot"] = Vec3(c.w_c_dot);
  return std::move(d);
}

}  // namespace

void bind_se3(py::module_& m) {
  using quadcopter::Se3Gains;
  py::class_<Se3Gains>(m, "Se3Gains", R"doc(
Gains of the SE(3) controller, normalised by the mass and the inertia (as RotorPy's SE3Control, whose
defaults they are): ``k_x`` [1/s^2] and ``k_v`` [1/s] per world axis, ``k_R`` [1/s^2] and ``k_w``
[1/s] per body axis. Each is a number (every axis) or 3 values, finite and > 0.
)doc")
      .def(py::init([](const py::object& k_x, const py::object& k_v, const py::object& k_R, const py::object& k_w) {
             Se3Gains g;
             auto set = [](const py::object& o, Vec3& out, const char* name) {
               if (o.is_none()) return;
               out = PyFloat_Check(o.ptr()) || PyLong_Check(o.ptr()) ? Vec3::Constant(o.cast<double>())
                                                                    : Vec3(to_vector<3>(o, name));
             };
             set(k_x, g.k_x, "k_x"), set(k_v, g.k_v, "k_v"), set(k_R, g.k_R, "k_R"), set(k_w, g.k_w, "k_w");
             g.validate();
             return g;
           }),
           py::kw_only(), py::arg("k_x") = py::none(), py::arg("k_v") = py::none(), py::arg("k_R") = py::none(),
           py::arg("k_w") = py::none())
      .def_property_readonly("k_x", [](const Se3Gains& g) { return Vec3(g.k_x); }, "Position gains [1/s^2].")
      .def_property_readonly("k_v", [](const Se3Gains& g) { return Vec3(g.k_v); }, "Velocity gains [1/s].")
      .def_property_readonly("k_R", [](const Se3Gains& g) { return Vec3(g.k_R); }, "Attitude gains [1/s^2].")
      .def_property_readonly("k_w", [](const Se3Gains& g) { return Vec3(g.k_w); }, "Rate gains [1/s].")
      .def("__repr__", [](const Se3Gains& g) {
        auto v = [](const Vec3& a) { return std::string(py::repr(py::make_tuple(a[0], a[1], a[2]))); };
        return "Se3Gains(k_x=" + v(g.k_x) + ", k_v=" + v(g.k_v) + ", k_R=" + v(g.k_R) + ", k_w=" + v(g.k_w) + ")";
      });

  py::class_<FlatReference, PyFlatReference, std::shared_ptr<FlatReference>>(m, "FlatReference", R"doc(
What ``Se3Controller`` tracks. Subclass it in Python and override ``at(t)``, returning a dict with
``pos``, ``vel``, ``acc``, ``jerk``, ``snap`` (3,) [m, m/s, ...] and ``psi``, ``psi_dot``,
``psi_ddot`` [rad, rad/s, rad/s^2] (missing keys are zero). Optionally override ``attitude(t)``:
None (position mode) or a dict ``R_c`` (3, 3), ``thrust`` [N], ``w_c``, ``w_c_dot`` (3,) that commands
the attitude directly (a flip). The library's references: ``HoverReference``,
``LemniscateReference``, ``FlipReference``.
)doc")
      .def(py::init<>())
      // super().at / super().attitude from a Python subclass must not dispatch back into it.
      .def("at", [](const FlatReference& r, double t) {
             if (dynamic_cast<const PyFlatReference*>(&r))
               throw py::type_error("FlatReference.at is abstract: a subclass overrides it without calling super()");
             return flat_dict(r.at(t));
           }, py::arg("t"), "The flat output at time t [s], as a dict.")
      .def("attitude", [](const FlatReference& r, double t) -> py::object {
             if (dynamic_cast<const PyFlatReference*>(&r)) return py::none();  // the base: position mode
             return attitude_dict(r, t);
           }, py::arg("t"),
           "None (position mode) or the attitude command at t, as a dict (R_c, thrust, w_c, w_c_dot).")
      .def("breakpoints", &FlatReference::breakpoints,
           "Times [s] where the reference is not smooth (a mode switch; FlipReference: its start and end); "
           "Se3Controller.stop_times() returns them. A subclass may override it; none by default.");

  py::class_<quadcopter::HoverReference, FlatReference, std::shared_ptr<quadcopter::HoverReference>>(
      m, "HoverReference", py::is_final(), "Hold ``position`` (3,) [m] at yaw ``yaw`` [rad].")
      .def(py::init([](const ArrayLike& position, double yaw) {
             return std::make_shared<quadcopter::HoverReference>(to_vector<3>(position, "position"), yaw);
           }),
           py::arg("position") = py::make_tuple(0.0, 0.0, 0.0), py::arg("yaw") = 0.0);

  py::class_<quadcopter::LemniscateReference, FlatReference, std::shared_ptr<quadcopter::LemniscateReference>>(
      m, "LemniscateReference", py::is_final(), R"doc(
A figure-eight at constant yaw, ``x = c_x + a sin(w t)``, ``y = c_y + (b/2) sin(2 w t)``, ``z = c_z``,
``w = 2 pi / period``, with its derivatives up to the snap in closed form.
)doc")
      .def(py::init([](const ArrayLike& center, double a, double b, double period, double yaw) {
             return std::make_shared<quadcopter::LemniscateReference>(to_vector<3>(center, "center"), a, b, period, yaw);
           }),
           py::arg("center") = py::make_tuple(0.0, 0.0, 1.0), py::arg("a") = 1.0, py::arg("b") = 1.0,
           py::arg("period") = 6.0, py::arg("yaw") = 0.0)
      .def_property_readonly("period", &quadcopter::LemniscateReference::period, "Period [s].");

  py::class_<quadcopter::FlipReference, FlatReference, std::shared_ptr<quadcopter::FlipReference>>(
      m, "FlipReference", py::is_final(), R"doc(
Hold ``position``, and over [t_start, t_start + duration] turn a full 360 deg about the body axis
``axis`` (default y_B: through theta = 90 deg, where Euler angles are singular) in attitude mode at
thrust ``thrust`` [N]. The angle follows a quintic from rest to rest. Afterwards the position loop
brings the drone back.
)doc")
      .def(py::init([](const ArrayLike& position, double t_start, double duration, double thrust, const ArrayLike& axis,
                       double yaw) {
             return std::make_shared<quadcopter::FlipReference>(to_vector<3>(position, "position"), t_start, duration,
                                                                thrust, to_vector<3>(axis, "axis"), yaw);
           }),
           py::arg("position"), py::arg("t_start"), py::arg("duration"), py::arg("thrust"),
           py::arg("axis") = py::make_tuple(0.0, 1.0, 0.0), py::arg("yaw") = 0.0)
      .def_property_readonly("t_start", &quadcopter::FlipReference::t_start, "Start of the flip [s].")
      .def_property_readonly("duration", &quadcopter::FlipReference::duration, "Length of the flip [s].");

  using quadcopter::Se3Controller;
  py::class_<Se3Controller, Controller>(m, "Se3Controller", py::is_final(), R"doc(
Geometric tracking on SE(3), Lee, Leok & McClamroch (2010), in this engine's z-up frames, with the
reference's exact feed-forward rates, drag compensation and the best-feasible allocation. A pure
function of (t, x): runs sampled or continuously with every method. See docs/motors-and-se3.md.

Parameters
----------
params : Params
    The controller's model of the vehicle.
reference : FlatReference
    What to track (``HoverReference``, ``LemniscateReference``, ``FlipReference`` or a subclass).
gains : Se3Gains, optional
    RotorPy's defaults.
)doc")
      .def(py::init([](const Params& p, std::shared_ptr<FlatReference> ref, const Se3Gains& g) {
             if (!ref) throw py::value_error("Se3Controller: reference must be a FlatReference, not None");
             return Se3Controller(p, std::move(ref), g);
           }),
           py::arg("params"), py::arg("reference"), py::arg("gains") = Se3Gains{}, py::keep_alive<1, 3>())
      .def_property_readonly("params", [](const Se3Controller& c) { return frozen_params(c.params()); },
                             "The controller's Params (read-only).")
      .def_property_readonly("gains", &Se3Controller::gains, "Its Se3Gains.")
      .def_property_readonly("reference", [](const Se3Controller& c) {
        return std::const_pointer_cast<FlatReference>(c.reference());
      }, "Its FlatReference.")
      .def(
          "law",
          [](const Se3Controller& c, double t, const ArrayLike& x) {
            const auto tt = c.law(to_finite(t, "t"), to_state(x));
            return py::make_tuple(tt.thrust, Vec3(tt.tau_B));
          },
          py::arg("t"), py::arg("x"), "Thrust [N] and body torques tau_B (3,) [N m] before the allocation.");
}

}  // namespace qcb
