// Controllers (Luukkonen 2011 sections 4-5, LQR), trajectory generation, allocation, the wind
// field and the extra model types the scenarios need (bind_scenarios.cpp binds the scenarios).
#include <quadcopter/quadcopter.hpp>

#include "bind_model.hpp"
#include "bind_params.hpp"
#include "bound_models.hpp"

namespace qcb {
namespace {

using quadcopter::Controller;
using quadcopter::JounceAxis;
using quadcopter::JounceTrajectory;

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

namespace {

py::tuple saturation_names(unsigned s) {
  py::list l;
  if (s & quadcopter::kSaturatedThrust) l.append("thrust");
  if (s & quadcopter::kSaturatedRoll) l.append("roll");
  if (s & quadcopter::kSaturatedPitch) l.append("pitch");
  if (s & quadcopter::kSaturatedYaw) l.append("yaw");
  return py::tuple(l);
}

/// Allocation and ControllerCommand: typed, read-only results (numpy arrays are copies).
void bind_results(py::module_& m) {
  using quadcopter::Allocation;
  py::class_<Allocation>(m, "Allocation", R"doc(
Result of ``allocate`` (and of a controller's command): best feasible rotor speeds and what they deliver.

Attributes
----------
omega : numpy.ndarray (4,)
    Rotor speeds [rad/s] within [0, omega_max].
thrust : float
    Thrust delivered [N].
tau_B : numpy.ndarray (3,)
    Body torques delivered [N m].
tilt_scale, yaw_scale : float
    Fractions in [0, 1] of the requested roll/pitch and yaw torques delivered.
saturated : tuple of str
    The commands not met in full: "thrust", "roll", "pitch", "yaw".
feasible : bool
    No command saturated.
)doc")
      .def_property_readonly("omega", [](const Allocation& a) { return Input(a.omega); })
      .def_property_readonly("thrust", [](const Allocation& a) { return a.thrust; })
      .def_property_readonly("tau_B", [](const Allocation& a) { return Vec3(a.tau_B); })
      .def_property_readonly("tilt_scale", [](const Allocation& a) { return a.tilt_scale; })
      .def_property_readonly("yaw_scale", [](const Allocation& a) { return a.yaw_scale; })
      .def_property_readonly("saturated", [](const Allocation& a) { return saturation_names(a.saturated); })
      .def_property_readonly("feasible", &Allocation::feasible)
      .def("__repr__", [](const Allocation& a) {
        std::ostringstream os;
        os << "Allocation(omega=[" << a.omega[0] << ", " << a.omega[1] << ", " << a.omega[2] << ", " << a.omega[3]
           << "], thrust=" << a.thrust << ", saturated=" << std::string(py::repr(saturation_names(a.saturated)))
           << ")";
        return os.str();
      });
  using Cmd = quadcopter::InversionResult;
  py::class_<Cmd>(m, "ControllerCommand", R"doc(
A controller's full command at (t, x) (``controller.command(t, x)``).

Attributes
----------
eta, eta_dot, eta_ddot : numpy.ndarray (3,)
    Commanded (phi, theta, psi) [rad] and their rates [rad/s] and accelerations [rad/s^2].
thrust : float
    Requested thrust [N].
tau_B : numpy.ndarray (3,)
    Requested body torques [N m].
allocation : Allocation
    The rotor speeds realising it within the limits, and what they deliver.
)doc")
      .def_property_readonly("eta", [](const Cmd& r) { return Vec3(r.eta); })
      .def_property_readonly("eta_dot", [](const Cmd& r) { return Vec3(r.eta_dot); })
      .def_property_readonly("eta_ddot", [](const Cmd& r) { return Vec3(r.eta_ddot); })
      .def_property_readonly("thrust", [](const Cmd& r) { return r.thrust; })
      .def_property_readonly("tau_B", [](const Cmd& r) { return Vec3(r.tau_B); })
      .def_property_readonly("allocation", [](const Cmd& r) { return r.allocation; })
      .def("__repr__", [](const Cmd& r) {
        std::ostringstream os;
        os << "ControllerCommand(thrust=" << r.thrust << ", tau_B=[" << r.tau_B[0] << ", " << r.tau_B[1] << ", "
           << r.tau_B[2] << "], saturated=" << std::string(py::repr(saturation_names(r.allocation.saturated)))
           << ")";
        return os.str();
      });
}

py::dict flat_dict(const quadcopter::FlatOutput& f) {
  py::dict d;
  d["pos"] = Vec3(f.pos);
  d["vel"] = Vec3(f.vel);
  d["acc"] = Vec3(f.acc);
  d["jerk"] = Vec3(f.jerk);
  d["snap"] = Vec3(f.snap);
  d["psi"] = f.psi;
  return d;
}
/// ValueError for the C++ constructors' std::invalid_argument is automatic (pybind11 maps it).
template <class C>
void def_compute(py::class_<C, Controller>& c) {
  c.def(
      "command", [](const C& self, double t, const ArrayLike& x) { return self.command(t, to_state(x)); },
      py::arg("t"), py::arg("x"),
      "The full command at (t, x) as a ControllerCommand: commanded angles ``eta``, rates, ``thrust``, "
      "``tau_B`` and the ``allocation`` (rotor speeds, delivered thrust and torques, which commands "
      "``saturated``).");
}

}  // namespace

void bind_control(py::module_& m) {
  bind_results(m);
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

  // PdGains from its field list (control/pd.hpp, for_each_gain): keywords, properties, repr, FIELDS.
  using quadcopter::PdGains;
  py::class_<PdGains> gains(m, "PdGains", "Gains of eq. (23); Luukkonen's Table 2 by default (keyword arguments).");
  py::tuple gain_names(8);
  int gi = 0;
  quadcopter::for_each_gain([&](const char* name, double&) { gain_names[gi++] = name; }, PdGains{});
  gains.attr("FIELDS") = gain_names;
  gains.def(py::init([](const py::kwargs& kw) {
                PdGains g;
                std::size_t used = 0;
                quadcopter::for_each_gain([&](const char* name, double& v) {
                  if (kw.contains(name)) v = to_finite(kw[name].cast<double>(), name), ++used;
                }, g);
                if (used != kw.size())
                  throw py::type_error("PdGains: unknown keyword; the gains are " + std::string(py::str(
                                           py::module_::import("quadcopter._core").attr("PdGains").attr("FIELDS"))));
                return g;
              }),
              "PdGains(**gains): any of FIELDS by keyword, the rest Table 2.");
  quadcopter::for_each_gain([&](const char* name, double&) {
    const std::string key = name;
    gains.def_property(
        name,
        [key](const PdGains& g) {
          double out = 0.0;
          quadcopter::for_each_gain([&](const char* n, const double& v) { if (key == n) out = v; }, g);
          return out;
        },
        [key](PdGains& g, double value) {
          quadcopter::for_each_gain([&](const char* n, double& v) { if (key == n) v = to_finite(value, n); }, g);
        });
  }, PdGains{});
  gains.def("__repr__", [](const PdGains& g) {
    std::ostringstream os;
    const char* sep = "PdGains(";
    quadcopter::for_each_gain([&](const char* name, const double& v) { os << sep << name << "=" << v, sep = ", "; }, g);
    os << ")";
    return os.str();
  });
  gains.def(py::pickle(
      [](const PdGains& g) {
        py::list v;
        quadcopter::for_each_gain([&](const char*, const double& x) { v.append(x); }, g);
        return py::tuple(v);
      },
      [](const py::tuple& t) {
        if (t.size() != 8) throw py::value_error("PdGains: bad pickle state (expected 8 gains)");
        PdGains g;
        std::size_t i = 0;
        quadcopter::for_each_gain([&](const char* name, double& v) { v = to_finite(t[i++].cast<double>(), name); }, g);
        return g;
      }));
  gains.def("__eq__", [](const PdGains& a, const PdGains& b) {
    bool same = true;
    quadcopter::for_each_gain([&](const char*, const double& x, const double& y) { same = same && x == y; }, a, b);
    return same;
  }, py::arg("other"), py::is_operator());

  py::class_<quadcopter::PdController, Controller> pd(m, "PdController", py::is_final(), R"doc(
PD stabilisation of altitude and attitude, Luukkonen (2011) eq. (23) with the inverse rotor map
eq. (24) inside the rotor limits (``allocate``). x and y are not controlled.

Parameters
----------
params : Params
    The controller's model of the vehicle.
gains : PdGains, optional
    Table 2 by default.
z_d : float
    Desired altitude [m].
eta_d : array_like (3,)
    Desired (phi, theta, psi) [rad].
)doc");
  pd.def(py::init([](const Params& p, const quadcopter::PdGains& g, double z_d, const ArrayLike& eta_d) {
           return quadcopter::PdController(p, g, to_finite(z_d, "z_d"), to_vector<3>(eta_d, "eta_d"));
         }),
         py::arg("params") = Params{}, py::arg("gains") = quadcopter::PdGains{}, py::arg("z_d") = 0.0,
         py::arg("eta_d") = py::make_tuple(0.0, 0.0, 0.0));
  pd.def_property_readonly(
        "params", [](const quadcopter::PdController& c) { return frozen_params(c.params()); },
        "The controller's Params (read-only).")
      .def_property_readonly("gains", &quadcopter::PdController::gains, "Its PdGains.")
      .def_property_readonly("z_d", &quadcopter::PdController::z_d, "Desired altitude [m].")
      .def_property_readonly("eta_d", [](const quadcopter::PdController& c) { return Vec3(c.eta_d()); },
                             "Desired (phi, theta, psi) [rad].")
      .def(py::pickle(
          [](const quadcopter::PdController& c) {
            return py::make_tuple(Params(c.params()), c.gains(), c.z_d(), Vec3(c.eta_d()));
          },
          [](const py::tuple& t) {
            if (t.size() != 4) throw py::value_error("PdController: bad pickle state (expected 4 items)");
            return quadcopter::PdController(t[0].cast<Params>(), t[1].cast<quadcopter::PdGains>(),
                                            to_finite(t[2].cast<double>(), "z_d"), t[3].cast<Vec3>());
          }));
  def_compute(pd);

  py::class_<JounceAxis>(m, "JounceAxis", R"doc(
One axis of Luukkonen's eq. (28) jounce plan (with erratum E9): accelerate over 4b, coast c, the
mirror image to stop; from rest at p0 at time t0 to rest at t0 + 8b + c.

Parameters
----------
a : float
    Jounce amplitude [m/s^4] (its sign sets the direction).
b : float
    Quarter length of the accelerating part [s], > 0.
c : float
    Coasting time [s], >= 0.
t0, p0 : float
    Start time [s] and position [m].
)doc")
      .def(py::init<double, double, double, double, double>(), py::arg("a"), py::arg("b"), py::arg("c"),
           py::arg("t0") = 0.0, py::arg("p0") = 0.0)
      .def_static("for_displacement", &JounceAxis::for_displacement, py::arg("distance"), py::arg("b"), py::arg("c"),
                  py::arg("t0") = 0.0, py::arg("p0") = 0.0, "The plan of shape (b, c) that moves by distance [m].")
      .def(
          "at",
          [](const JounceAxis& a, double t) {
            const auto d = a.at(t);
            return py::make_tuple(d.pos, d.vel, d.acc, d.jerk, d.snap);
          },
          py::arg("t"), "(position, velocity, acceleration, jerk, snap) at time t.")
      .def_property_readonly("a", &JounceAxis::a)
      .def_property_readonly("b", &JounceAxis::b)
      .def_property_readonly("c", &JounceAxis::c)
      .def_property_readonly("t0", &JounceAxis::t0)
      .def_property_readonly("t_end", &JounceAxis::t_end)
      .def_property_readonly("displacement", &JounceAxis::displacement)
      .def_property_readonly("cruise_velocity", &JounceAxis::cruise_velocity);

  py::class_<JounceTrajectory>(m, "JounceTrajectory", R"doc(
A 3-D plan: one ``JounceAxis`` per world axis (x, y, z) from ``start``, constant yaw ``psi``.
)doc")
      .def(py::init([](const std::vector<JounceAxis>& axes, const ArrayLike& start, double psi) {
             if (axes.size() != 3) throw py::value_error("axes must be 3 JounceAxis objects (x, y, z)");
             return JounceTrajectory({axes[0], axes[1], axes[2]}, to_vector<3>(start, "start"), to_finite(psi, "psi"));
           }),
           py::arg("axes"), py::arg("start") = py::make_tuple(0.0, 0.0, 0.0), py::arg("psi") = 0.0)
      .def_static(
          "line",
          [](const ArrayLike& from, const ArrayLike& to, double b, double c, double t0, double psi) {
            return JounceTrajectory::line(to_vector<3>(from, "from"), to_vector<3>(to, "to"), b, c, t0, psi);
          },
          py::arg("start"), py::arg("end"), py::arg("b") = 0.5, py::arg("c") = 1.0, py::arg("t0") = 0.0,
          py::arg("psi") = 0.0, "Straight plan from start to end, every axis of shape (b, c).")
      .def("at", [](const JounceTrajectory& j, double t) { return flat_dict(j.at(t)); }, py::arg("t"),
           "Planned pos, vel, acc, jerk, snap (each (3,)) and psi at time t.")
      .def_property_readonly("t_end", &JounceTrajectory::t_end)
      .def_property_readonly("final_position", [](const JounceTrajectory& j) { return Vec3(j.final_position()); })
      .def_property_readonly("axes", [](const JounceTrajectory& j) {
        return py::make_tuple(j.axes()[0], j.axes()[1], j.axes()[2]);
      });

  py::class_<quadcopter::FeedforwardController, Controller> ff(m, "FeedforwardController", py::is_final(), R"doc(
Luukkonen (2011) section 5.1: open-loop inversion of a plan (eq. 25-27 with erratum E7, torques by
eq. 20 with erratum E8, the rotor gyroscopic term included) -- rotor speeds as a function of time.
)doc");
  ff.def(py::init<const Params&, JounceTrajectory>(), py::arg("params"), py::arg("plan"));
  def_compute(ff);

  using IG = quadcopter::IntegratedPdGains;
  py::class_<IG>(m, "IntegratedPdGains", "Gains of eq. (29)-(30) per axis / angle; Luukkonen's Table 3 by default.")
      .def(py::init<>())
      .def_readwrite("kp", &IG::kp)
      .def_readwrite("kd", &IG::kd)
      .def_readwrite("kdd", &IG::kdd)
      .def_readwrite("katt_p", &IG::katt_p)
      .def_readwrite("katt_d", &IG::katt_d)
      .def("__repr__", [](const IG& g) {
        auto v = [](const Vec3& x) {
          std::ostringstream os;
          os << "(" << x[0] << ", " << x[1] << ", " << x[2] << ")";
          return os.str();
        };
        return "IntegratedPdGains(kp=" + v(g.kp) + ", kd=" + v(g.kd) + ", kdd=" + v(g.kdd) + ", katt_p=" + v(g.katt_p) +
               ", katt_d=" + v(g.katt_d) + ")";
      });
  py::class_<quadcopter::IntegratedPdController, Controller> ipd(m, "IntegratedPdController", py::is_final(), R"doc(
Luukkonen (2011) section 5.2: the trajectory inversion with d from a PD on position, eq. (29) (the
measured acceleration eliminated through eq. 27: erratum E10), and the attitude PD of eq. (30).
)doc");
  ipd.def(py::init<const Params&, JounceTrajectory, const IG&>(), py::arg("params"), py::arg("plan"),
          py::arg("gains") = IG{});
  def_compute(ipd);

  using CC = quadcopter::CheckpointController;
  py::class_<CC, Controller>(m, "CheckpointController", py::is_final(), R"doc(
Luukkonen (2011) Fig. 14: fly through checkpoints with the section 5.1 feedforward, replanning from
the actual position whenever a leg's plan ends (to the next checkpoint if within ``radius``, else to
the same one). Has memory: use it sampled (the default), and ``reset()`` before reusing it.
``simulate`` updates this object (``legs``, ``reached`` after the run) and so runs it in one call
at a time: a second concurrent ``simulate`` with it (another thread) raises RuntimeError.
)doc")
      .def(py::init([](const Params& p, const ArrayLike& checkpoints, double b, double c, double radius, int max_legs) {
             const DoubleArray a = as_double_array(checkpoints, "checkpoints");
             if (a.ndim() != 2 || a.shape(1) != 3 || a.shape(0) < 1)
               throw py::value_error("checkpoints must have shape (n, 3) with n >= 1, got " + shape_of(a));
             std::vector<Vec3> cps;
             for (py::ssize_t i = 0; i < a.shape(0); ++i) cps.emplace_back(a.at(i, 0), a.at(i, 1), a.at(i, 2));
             return CC(p, std::move(cps), CC::Options{b, c, radius, max_legs});
           }),
           py::arg("params"), py::arg("checkpoints"), py::kw_only(), py::arg("b") = 0.5, py::arg("c") = 1.0,
           py::arg("radius") = 0.25, py::arg("max_legs") = 100)
      .def_property_readonly("legs", [](const CC& c) {
        py::list l;
        for (const auto& g : c.legs()) l.append(py::make_tuple(g.t0, Vec3(g.from), Vec3(g.to), g.target));
        return l;
      }, "Every leg planned: (t0, from, to, checkpoint index).")
      .def_property_readonly("reached", &CC::reached, "All checkpoints reached.")
      .def_property_readonly("checkpoints_reached", &CC::checkpoints_reached)
      .def_property_readonly("arrival_time", &CC::arrival_time, "When the destination was found reached [s] (NaN before).")
      .def_property_readonly("arrival_position", [](const CC& c) { return Vec3(c.arrival_position()); });

  m.def(
      "allocate",
      [](const Params& p, double thrust, const ArrayLike& tau_B) {
        const Vec3 tau = to_vector<3>(tau_B, "tau_B");
        const quadcopter::Allocation a = quadcopter::allocate(p, to_finite(thrust, "thrust"), tau);
        // A finite request can still overflow the squared speeds of eq. (24) (s = T / 4k, ...), and
        // then the speeds are not finite: refuse it rather than return them.
        if (!a.omega.allFinite()) {
          std::ostringstream os;
          os << "allocate: thrust = " << thrust << " N and tau_B = (" << tau[0] << ", " << tau[1] << ", " << tau[2]
             << ") N m overflow the squared rotor speeds (eq. 24) in double precision; request a wrench the "
                "rotors can deliver";
          throw py::value_error(os.str());
        }
        return a;
      },
      py::arg("params"), py::arg("thrust"), py::arg("tau_B"), R"doc(
Best feasible rotor speeds for thrust [N] and body torques tau_B (3,) [N m] within [0, omega_max]:
thrust clipped first, then roll/pitch scaled together, yaw scaled last (given up first).

Returns
-------
Allocation
    ``omega`` (4,), delivered ``thrust`` and ``tau_B``, ``tilt_scale`` and ``yaw_scale`` in [0, 1],
    ``saturated``: the names of the commands not met in full ("thrust", "roll", "pitch", "yaw").

Raises
------
ValueError
    A non-finite thrust or tau_B, or a request so large that its squared rotor speeds (eq. 24)
    overflow a double (e.g. thrust = 1e308 N): the speeds would not be finite.
)doc");
  m.def(
      "tilt_thrust",
      [](const Params& p, const ArrayLike& d, double psi) {
        const Vec3 v = to_vector<3>(d, "d");
        const auto r = quadcopter::tilt_thrust(p, v[0], v[1], v[2], to_finite(psi, "psi"));
        return py::make_tuple(r.phi, r.theta, r.thrust);
      },
      py::arg("params"), py::arg("d"), py::arg("psi"),
      "eq. (26) with erratum E7: (phi, theta, thrust) producing d (eq. 27, world frame) at yaw psi.");

  py::class_<quadcopter::WindField>(m, "WindField", R"doc(
A seeded random horizontal force field F(x, y) [N] (mean plus four spatial modes): the unmodelled
forces of the checkpoint flight. Use ``WindField.random``; the same seed gives the same field.
)doc")
      .def_static("random", &quadcopter::WindField::random, py::arg("seed"), py::arg("mean_force"),
                  py::arg("gust_force"), py::arg("wavelength") = 4.0)
      .def("force", [](const quadcopter::WindField& w, double x, double y) { return Eigen::Vector2d(w.force(x, y)); },
           py::arg("x"), py::arg("y"), "Force (2,) [N] at (x, y), world frame.")
      .def(py::pickle(
          // The field itself (mean, then each mode's amplitude, direction, wavevector, phase): 26 floats.
          [](const quadcopter::WindField& w) {
            py::list v;
            v.append(w.mean[0]), v.append(w.mean[1]);
            for (std::size_t k = 0; k < quadcopter::WindField::kModes; ++k) {
              v.append(w.amplitude[k]);
              v.append(w.direction[k][0]), v.append(w.direction[k][1]);
              v.append(w.wavevector[k][0]), v.append(w.wavevector[k][1]);
              v.append(w.phase[k]);
            }
            return py::tuple(v);
          },
          [](const py::tuple& t) {
            constexpr std::size_t kSize = 2 + 6 * quadcopter::WindField::kModes;
            if (t.size() != kSize) throw py::value_error("WindField: bad pickle state (expected 26 floats)");
            std::size_t i = 0;
            auto next = [&] { return to_finite(t[i++].cast<double>(), "WindField state"); };
            quadcopter::WindField w;
            w.mean[0] = next(), w.mean[1] = next();
            for (std::size_t k = 0; k < quadcopter::WindField::kModes; ++k) {
              w.amplitude[k] = next();
              w.direction[k][0] = next(), w.direction[k][1] = next();
              w.wavevector[k][0] = next(), w.wavevector[k][1] = next();
              w.phase[k] = next();
            }
            return w;
          }));

  using Windy = quadcopter::WindyNewtonEuler<double>;
  py::class_<Windy> wm(m, "WindyNewtonEuler", "NewtonEuler with a WindField force on the translational dynamics.");
  wm.def(py::init<const Params&, const quadcopter::WindField&>(), py::arg("params"), py::arg("wind"))
      .def_property_readonly("wind", &Windy::wind)
      .def(py::pickle([](const Windy& w) { return py::make_tuple(Params(w.params()), w.wind()); },
                      [](const py::tuple& t) {
                        if (t.size() != 2) throw py::value_error("WindyNewtonEuler: bad pickle state");
                        return Windy(t[0].cast<Params>(), t[1].cast<quadcopter::WindField>());
                      }));
  def_model_api<false>(wm);

  using Linear = quadcopter::LinearModel<double>;
  py::class_<Linear> lm(m, "LinearModel", R"doc(
x_dot = A (x - x_ref) + B (v - v_h), v = omega or omega**2 (``squared_inputs``), v_h at hover:
a linear(ised) model run through the same integrators, controllers and plots.
)doc");
  lm.def(py::init([](const ArrayLike& A, const ArrayLike& B, bool squared, const Params& p) {
           return Linear(to_vector_matrix<12, 12>(A, "A"), to_vector_matrix<12, 4>(B, "B"),
                         squared ? quadcopter::InputKind::squared_rotor_speeds : quadcopter::InputKind::rotor_speeds, p);
         }),
         py::arg("A"), py::arg("B"), py::arg("squared_inputs") = false, py::arg("params") = Params{})
      .def_property_readonly("A", [](const Linear& l) { return Eigen::MatrixXd(l.A()); })
      .def_property_readonly("B", [](const Linear& l) { return Eigen::MatrixXd(l.B()); })
      .def(py::pickle(
          [](const Linear& l) {
            return py::make_tuple(Eigen::MatrixXd(l.A()), Eigen::MatrixXd(l.B()),
                                  l.input_kind() == quadcopter::InputKind::squared_rotor_speeds, Params(l.params()),
                                  State(l.reference_state()));
          },
          [](const py::tuple& t) {
            if (t.size() != 5) throw py::value_error("LinearModel: bad pickle state");
            return Linear(to_vector_matrix<12, 12>(py::object(t[0]), "A"),
                          to_vector_matrix<12, 4>(py::object(t[1]), "B"),
                          t[2].cast<bool>() ? quadcopter::InputKind::squared_rotor_speeds
                                            : quadcopter::InputKind::rotor_speeds,
                          t[3].cast<Params>(), t[4].cast<State>());
          }));
  def_model_api<false>(lm);
}

}  // namespace qcb
