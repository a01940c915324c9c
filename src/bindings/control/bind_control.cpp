// Controllers (Luukkonen 2011 sections 4-5; the LQR is in bind_lqr.cpp), their commands, allocation
// and the tilt/thrust inversion. The Controller base is in bind_controller.cpp, the plans the
// controllers follow in bind_jounce.cpp; both are registered first.
#include <quadcopter/control/rate.hpp>
#include <quadcopter/control/trajectory_tracking.hpp>

#include "bind_params.hpp"

namespace qcb {
namespace {

using quadcopter::Controller;
using quadcopter::JounceTrajectory;

py::tuple saturation_names(unsigned s) {
  py::list l;
  if (s & quadcopter::kSaturatedThrust) l.append("thrust");
  if (s & quadcopter::kSaturatedRoll) l.append("roll");
  if (s & quadcopter::kSaturatedPitch) l.append("pitch");
  if (s & quadcopter::kSaturatedYaw) l.append("yaw");
  return py::tuple(l);
}

/// Allocation and ControllerCommand: typed, read-only results (numpy arrays are copies).
void bind_commands(py::module_& m) {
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
  bind_commands(m);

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

  py::class_<quadcopter::FeedforwardController, Controller> ff(m, "FeedforwardController", py::is_final(), R"doc(
Luukkonen (2011) section 5.1: open-loop inversion of a plan (eq. 25-27 with erratum E7, the drag on
the airspeed; torques from Euler's equation with the full inertia tensor, eq. 20 with erratum E8 for a
diagonal one; the rotor gyroscopic term included) -- rotor speeds as a function of time.
)doc");
  ff.def(py::init<const Params&, JounceTrajectory>(), py::arg("params"), py::arg("plan"));
  ff.def_property_readonly("plan", &quadcopter::FeedforwardController::plan, "The plan it inverts.");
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
  ipd.def_property_readonly("plan", &quadcopter::IntegratedPdController::plan, "The plan it follows.");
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
      "rate_control",
      [](const Params& p, double thrust, const ArrayLike& w_cmd, const ArrayLike& w_B, const ArrayLike& k_w) {
        quadcopter::RateGains gains;
        gains.k_w = to_vector<3>(k_w, "k_w");
        gains.validate();  // std::invalid_argument: ValueError
        const quadcopter::ThrustTorques<double> r = quadcopter::rate_law(
            p, gains, to_finite(thrust, "thrust"), Vec3(to_vector<3>(w_cmd, "w_cmd")), Vec3(to_vector<3>(w_B, "w_B")));
        const quadcopter::Allocation a = quadcopter::allocate(p, r);
        // Finite rates can still overflow the torques (w x I w) or their squared rotor speeds: refuse
        // them, as allocate does, rather than return the zero speeds of a non-finite request.
        if (!r.tau_B.allFinite() || !a.omega.allFinite())
          throw py::value_error("rate_control: the rates overflow the torques or the squared rotor speeds (eq. 24) "
                                "in double precision; command rates the rotors can follow");
        return a;
      },
      py::arg("params"), py::arg("thrust"), py::arg("w_cmd"), py::arg("w_B"),
      py::arg("k_w") = py::make_tuple(quadcopter::RateGains{}.k_w[0], quadcopter::RateGains{}.k_w[1],
                                      quadcopter::RateGains{}.k_w[2]),  // the C++ default, one definition
      R"doc(
The body-rate loop (collective thrust and body rates, CTBR; include/quadcopter/control/rate.hpp) of
one drone: torques ``tau_B = I k_w o (w_cmd - w_B) + w_B x I w_B`` for thrust [N], commanded rates
w_cmd (3,) and body rates w_B (3,) [rad/s], then their best-feasible allocation (``allocate``). The
same law ``rollout(ctbr=...)`` runs in the loop of every drone.

Returns
-------
Allocation
    ``omega`` (4,) [rad/s] and what was delivered (see ``allocate``).

Raises
------
ValueError
    A non-finite input, a gain k_w (3,) that is not finite and > 0, or rates so large that the
    torques or their squared rotor speeds overflow a double.
)doc");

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
}

}  // namespace qcb
