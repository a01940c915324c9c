// Trajectory generation (control/jounce.hpp, Luukkonen 2011 eq. 28): JounceAxis, JounceTrajectory, the
// plans the plan-following controllers (bind_control.cpp) follow.
#include <quadcopter/control/jounce.hpp>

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

void bind_jounce(py::module_& m) {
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
}

}  // namespace qcb
