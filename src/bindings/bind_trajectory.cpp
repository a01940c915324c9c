// Trajectory generation (Luukkonen 2011 eq. 28: JounceAxis, JounceTrajectory) and the wind
// (WindField, WindyNewtonEuler): what the plan-following controllers and the checkpoint flight use.
#include <quadcopter/control/jounce.hpp>
#include <quadcopter/models/wind.hpp>

#include "bind_model.hpp"
#include "bind_params.hpp"

namespace qcb {

py::dict flat_dict(const quadcopter::FlatOutput& f) {
  py::dict d;
  d["pos"] = Vec3(f.pos);
  d["vel"] = Vec3(f.vel);
  d["acc"] = Vec3(f.acc);
  d["jerk"] = Vec3(f.jerk);
  d["snap"] = Vec3(f.snap);
  d["psi"] = f.psi;
  d["psi_dot"] = f.psi_dot;
  d["psi_ddot"] = f.psi_ddot;
  return d;
}

namespace {

using quadcopter::JounceAxis;
using quadcopter::JounceTrajectory;

}  // namespace

void bind_trajectory(py::module_& m) {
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
      .def_property_readonly("breakpoints", &JounceAxis::breakpoints,
                             "Piece boundaries [s] (where the snap's derivative jumps); empty if it does not move.")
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
      .def_property_readonly("breakpoints", &JounceTrajectory::breakpoints,
                             "Every axis's piece boundaries [s], sorted (the controllers' stop_times()).")
      .def_property_readonly("final_position", [](const JounceTrajectory& j) { return Vec3(j.final_position()); })
      .def_property_readonly("axes", [](const JounceTrajectory& j) {
        return py::make_tuple(j.axes()[0], j.axes()[1], j.axes()[2]);
      });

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
}

}  // namespace qcb
