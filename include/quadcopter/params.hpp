#pragma once
// Physical parameters of the quadrotor, with units. Defaults are Luukkonen (2011), Table 1.
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "scalar.hpp"

namespace quadcopter {

template <class Scalar>
struct Params {
  Scalar m = Scalar(0.468);         ///< mass [kg]
  Scalar g = Scalar(9.81);          ///< gravitational acceleration [m/s^2]; 0 turns gravity off
  Scalar l = Scalar(0.225);         ///< arm length, rotor hub to centre of mass [m]
  Scalar k = Scalar(2.980e-6);      ///< lift constant: f_i = k w_i^2 [N s^2/rad^2]
  Scalar b = Scalar(1.140e-7);      ///< rotor drag-torque constant: tau_Mi = b w_i^2 [N m s^2/rad^2]
  Scalar I_M = Scalar(3.357e-5);    ///< rotor moment of inertia about its axis [kg m^2]; 0 turns the gyroscopic term off
  Scalar Ixx = Scalar(4.856e-3);    ///< body principal inertia about x_B [kg m^2]
  Scalar Iyy = Scalar(4.856e-3);    ///< body principal inertia about y_B [kg m^2]
  Scalar Izz = Scalar(8.801e-3);    ///< body principal inertia about z_B [kg m^2]
  Scalar Ax = Scalar(0.25);         ///< linear drag coefficient along x_W [kg/s]; eq. (21)
  Scalar Ay = Scalar(0.25);         ///< linear drag coefficient along y_W [kg/s]
  Scalar Az = Scalar(0.25);         ///< linear drag coefficient along z_W [kg/s]
  /// Rotor speed limit [rad/s]. The papers give none, so the default is unbounded.
  Scalar omega_max = Scalar(std::numeric_limits<double>::infinity());

  /// Throws std::invalid_argument naming the first field that is not physical.
  void validate() const {
    auto fail = [](const char* name, double v, const char* rule) {
      std::ostringstream os;
      os << "quadcopter::Params: " << name << " = " << v << " is invalid: it must be " << rule;
      throw std::invalid_argument(os.str());
    };
    auto positive = [&](const char* name, const Scalar& s) {
      const double v = value_of(s);
      if (!(std::isfinite(v) && v > 0.0)) fail(name, v, "finite and > 0");
    };
    auto non_negative = [&](const char* name, const Scalar& s) {
      const double v = value_of(s);
      if (!(std::isfinite(v) && v >= 0.0)) fail(name, v, "finite and >= 0");
    };
    positive("m [kg]", m);
    non_negative("g [m/s^2]", g);
    positive("l [m]", l);
    positive("k [N s^2/rad^2]", k);
    positive("b [N m s^2/rad^2]", b);
    non_negative("I_M [kg m^2]", I_M);
    positive("Ixx [kg m^2]", Ixx);
    positive("Iyy [kg m^2]", Iyy);
    positive("Izz [kg m^2]", Izz);
    non_negative("Ax [kg/s]", Ax);
    non_negative("Ay [kg/s]", Ay);
    non_negative("Az [kg/s]", Az);
    const double wmax = value_of(omega_max);
    if (!(wmax > 0.0)) fail("omega_max [rad/s]", wmax, "> 0 (may be +inf)");
    // Principal moments of a rigid body obey the triangle inequality.
    const double ix = value_of(Ixx), iy = value_of(Iyy), iz = value_of(Izz);
    const double tol = 1e-12 * (ix + iy + iz);
    if (ix + iy < iz - tol || iy + iz < ix - tol || iz + ix < iy - tol) {
      std::ostringstream os;
      os << "quadcopter::Params: inertias Ixx = " << ix << ", Iyy = " << iy << ", Izz = " << iz
         << " [kg m^2] violate the triangle inequality of a rigid body (each must be <= the sum "
            "of the other two)";
      throw std::invalid_argument(os.str());
    }
  }

  /// The same parameters in another scalar type (e.g. double -> float or -> AutoDiff).
  template <class T>
  Params<T> cast() const {
    Params<T> o;
    o.m = T(value_of(m));
    o.g = T(value_of(g));
    o.l = T(value_of(l));
    o.k = T(value_of(k));
    o.b = T(value_of(b));
    o.I_M = T(value_of(I_M));
    o.Ixx = T(value_of(Ixx));
    o.Iyy = T(value_of(Iyy));
    o.Izz = T(value_of(Izz));
    o.Ax = T(value_of(Ax));
    o.Ay = T(value_of(Ay));
    o.Az = T(value_of(Az));
    o.omega_max = T(value_of(omega_max));
    return o;
  }
};

}  // namespace quadcopter
