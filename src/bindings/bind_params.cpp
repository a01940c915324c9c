#include "common.hpp"

namespace qcb {

void bind_params(py::module_& m) {
  const Params d;
  py::class_<Params> c(m, "Params", R"doc(
Physical parameters of the quadrotor (SI units). Defaults are Luukkonen (2011), Table 1.

Parameters
----------
m : float
    Mass [kg].
g : float
    Gravitational acceleration [m/s^2]; 0 turns gravity off.
l : float
    Arm length, rotor hub to centre of mass [m].
k : float
    Lift constant, f_i = k w_i^2 [N s^2/rad^2].
b : float
    Rotor drag-torque constant, tau_i = b w_i^2 [N m s^2/rad^2].
I_M : float
    Rotor moment of inertia about its axis [kg m^2]; 0 turns the gyroscopic term off.
Ixx, Iyy, Izz : float
    Principal moments of inertia of the body [kg m^2].
Ax, Ay, Az : float
    Linear drag coefficients along the world axes [kg/s], eq. (21).
omega_max : float
    Rotor speed limit [rad/s]; +inf (the default) means unbounded.

Raises
------
ValueError
    If a value is not physical (checked on construction and by ``validate()``).
)doc");
  c.def(py::init([](double m_, double g, double l, double k, double b, double I_M, double Ixx, double Iyy,
                    double Izz, double Ax, double Ay, double Az, double omega_max) {
          Params p;
          p.m = m_; p.g = g; p.l = l; p.k = k; p.b = b; p.I_M = I_M;
          p.Ixx = Ixx; p.Iyy = Iyy; p.Izz = Izz; p.Ax = Ax; p.Ay = Ay; p.Az = Az;
          p.omega_max = omega_max;
          p.validate();
          return p;
        }),
        py::kw_only(), py::arg("m") = d.m, py::arg("g") = d.g, py::arg("l") = d.l, py::arg("k") = d.k,
        py::arg("b") = d.b, py::arg("I_M") = d.I_M, py::arg("Ixx") = d.Ixx, py::arg("Iyy") = d.Iyy,
        py::arg("Izz") = d.Izz, py::arg("Ax") = d.Ax, py::arg("Ay") = d.Ay, py::arg("Az") = d.Az,
        py::arg("omega_max") = d.omega_max);
  c.def_readwrite("m", &Params::m, "Mass [kg].")
      .def_readwrite("g", &Params::g, "Gravitational acceleration [m/s^2].")
      .def_readwrite("l", &Params::l, "Arm length [m].")
      .def_readwrite("k", &Params::k, "Lift constant [N s^2/rad^2].")
      .def_readwrite("b", &Params::b, "Rotor drag-torque constant [N m s^2/rad^2].")
      .def_readwrite("I_M", &Params::I_M, "Rotor moment of inertia [kg m^2].")
      .def_readwrite("Ixx", &Params::Ixx, "Body inertia about x_B [kg m^2].")
      .def_readwrite("Iyy", &Params::Iyy, "Body inertia about y_B [kg m^2].")
      .def_readwrite("Izz", &Params::Izz, "Body inertia about z_B [kg m^2].")
      .def_readwrite("Ax", &Params::Ax, "Linear drag coefficient along x_W [kg/s].")
      .def_readwrite("Ay", &Params::Ay, "Linear drag coefficient along y_W [kg/s].")
      .def_readwrite("Az", &Params::Az, "Linear drag coefficient along z_W [kg/s].")
      .def_readwrite("omega_max", &Params::omega_max, "Rotor speed limit [rad/s].")
      .def("validate", &Params::validate, "Raise ValueError naming the first non-physical field.")
      .def("to_dict", [](const Params& p) {
        py::dict o;
        o["m"] = p.m; o["g"] = p.g; o["l"] = p.l; o["k"] = p.k; o["b"] = p.b; o["I_M"] = p.I_M;
        o["Ixx"] = p.Ixx; o["Iyy"] = p.Iyy; o["Izz"] = p.Izz; o["Ax"] = p.Ax; o["Ay"] = p.Ay;
        o["Az"] = p.Az; o["omega_max"] = p.omega_max;
        return o;
      }, "All fields as a dict (name -> value in SI units).")
      .def("__copy__", [](const Params& p) { return p; })
      .def("__deepcopy__", [](const Params& p, py::dict) { return p; }, py::arg("memo"))
      .def(py::pickle([](const Params& p) {
             return py::make_tuple(p.m, p.g, p.l, p.k, p.b, p.I_M, p.Ixx, p.Iyy, p.Izz, p.Ax, p.Ay, p.Az,
                                   p.omega_max);
           },
           [](const py::tuple& t) {
             if (t.size() != 13) throw py::value_error("Params: bad pickle state");
             Params p;
             double* f[] = {&p.m, &p.g, &p.l, &p.k, &p.b, &p.I_M, &p.Ixx, &p.Iyy, &p.Izz,
                            &p.Ax, &p.Ay, &p.Az, &p.omega_max};
             for (int i = 0; i < 13; ++i) *f[i] = t[i].cast<double>();
             p.validate();
             return p;
           }))
      .def("__eq__", [](const Params& a, const Params& b) {
        return a.m == b.m && a.g == b.g && a.l == b.l && a.k == b.k && a.b == b.b && a.I_M == b.I_M &&
               a.Ixx == b.Ixx && a.Iyy == b.Iyy && a.Izz == b.Izz && a.Ax == b.Ax && a.Ay == b.Ay &&
               a.Az == b.Az && a.omega_max == b.omega_max;
      }, py::arg("other"))
      .def("__repr__", [](const Params& p) {
        std::ostringstream os;
        os.precision(6);
        os << "Params(m=" << p.m << ", g=" << p.g << ", l=" << p.l << ", k=" << p.k << ", b=" << p.b
           << ", I_M=" << p.I_M << ", Ixx=" << p.Ixx << ", Iyy=" << p.Iyy << ", Izz=" << p.Izz
           << ", Ax=" << p.Ax << ", Ay=" << p.Ay << ", Az=" << p.Az << ", omega_max=" << p.omega_max << ")";
        return os.str();
      });
}

}  // namespace qcb
