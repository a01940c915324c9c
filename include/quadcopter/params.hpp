#pragma once
// Physical parameters of the quadrotor, with units. Defaults are Luukkonen (2011), Table 1.
//
// The field list `for_each_param` below is the ONE place that enumerates the fields: validation,
// cast<T>(), the batch engine's lane packing, the Python class (constructor keywords, properties,
// repr, equality, pickling, Params.FIELDS) and the rollout parameter table all run on it. A new
// field is its member declaration plus one line in for_each_param.
#include <cmath>
#include <array>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "scalar.hpp"

namespace quadcopter {

/// What validate() requires of a field.
enum class ParamRule {
  positive,         ///< finite and > 0
  non_negative,     ///< finite and >= 0 (0 switches a term off)
  positive_or_inf,  ///< > 0, +inf allowed (an unbounded limit)
};

/// The field list's description of one field.
struct ParamInfo {
  const char* name;  ///< member and Python keyword
  const char* unit;  ///< SI unit
  ParamRule rule;
  const char* doc;   ///< one line
};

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
  /// Lowest rotor speed a motor turns at [rad/s] (WithMotors, models/motors.hpp).
  Scalar omega_min = Scalar(0);
  /// Motor time constant [s] of w_dot = (w_cmd - w) / tau_m (WithMotors only; the papers' rotors
  /// change speed instantly). Default: PX4 SIH's SIH_T_TAU, 0.05 s.
  Scalar tau_m = Scalar(0.05);

  /// Throws std::invalid_argument naming the first field that is not physical.
  void validate() const;

  /// The same parameters in another scalar type (e.g. double -> float or -> AutoDiff).
  template <class T>
  Params<T> cast() const;
};

/// THE field list. Calls fn(info, field_of_p0, field_of_p1, ...) once per field, in declaration
/// order, for one Params or several at once (of any scalar types, const or not), so that copying
/// between scalar types, comparing and packing need no list of their own.
template <class Fn, class P0, class... P>
constexpr void for_each_param(Fn&& fn, P0&& p0, P&&... p) {
  using R = ParamRule;
  fn(ParamInfo{"m", "kg", R::positive, "Mass."}, p0.m, p.m...);
  fn(ParamInfo{"g", "m/s^2", R::non_negative, "Gravitational acceleration; 0 turns gravity off."}, p0.g, p.g...);
  fn(ParamInfo{"l", "m", R::positive, "Arm length, rotor hub to centre of mass."}, p0.l, p.l...);
  fn(ParamInfo{"k", "N s^2/rad^2", R::positive, "Lift constant, f_i = k w_i^2."}, p0.k, p.k...);
  fn(ParamInfo{"b", "N m s^2/rad^2", R::positive, "Rotor drag-torque constant, tau_i = b w_i^2."}, p0.b, p.b...);
  fn(ParamInfo{"I_M", "kg m^2", R::non_negative, "Rotor moment of inertia; 0 turns the gyroscopic term off."},
     p0.I_M, p.I_M...);
  fn(ParamInfo{"Ixx", "kg m^2", R::positive, "Body principal inertia about x_B."}, p0.Ixx, p.Ixx...);
  fn(ParamInfo{"Iyy", "kg m^2", R::positive, "Body principal inertia about y_B."}, p0.Iyy, p.Iyy...);
  fn(ParamInfo{"Izz", "kg m^2", R::positive, "Body principal inertia about z_B."}, p0.Izz, p.Izz...);
  fn(ParamInfo{"Ax", "kg/s", R::non_negative, "Linear drag coefficient along x_W, eq. (21)."}, p0.Ax, p.Ax...);
  fn(ParamInfo{"Ay", "kg/s", R::non_negative, "Linear drag coefficient along y_W, eq. (21)."}, p0.Ay, p.Ay...);
  fn(ParamInfo{"Az", "kg/s", R::non_negative, "Linear drag coefficient along z_W, eq. (21)."}, p0.Az, p.Az...);
  fn(ParamInfo{"omega_max", "rad/s", R::positive_or_inf, "Rotor speed limit; +inf (the default) is unbounded."},
     p0.omega_max, p.omega_max...);
  fn(ParamInfo{"omega_min", "rad/s", R::non_negative, "Lowest rotor speed of a motor (models with motors)."},
     p0.omega_min, p.omega_min...);
  fn(ParamInfo{"tau_m", "s", R::positive, "Motor time constant, w_dot = (w_cmd - w) / tau_m (models with motors)."},
     p0.tau_m, p.tau_m...);
}

/// Number of fields in the list.
inline constexpr std::size_t kParamCount = [] {
  std::size_t n = 0;
  for_each_param([&n](const ParamInfo&, const double&) { ++n; }, Params<double>{});
  return n;
}();

/// The descriptions of the fields, in the order of the list.
inline constexpr std::array<ParamInfo, kParamCount> kParamInfos = [] {
  std::array<ParamInfo, kParamCount> out{};
  std::size_t i = 0;
  for_each_param([&](const ParamInfo& info, const double&) { out[i++] = info; }, Params<double>{});
  return out;
}();

/// Field i of the list (0 <= i < kParamCount), for tables of parameters (one column per field).
template <class Scalar>
Scalar& param_at(Params<Scalar>& p, std::size_t i) noexcept {
  Scalar* out = &p.m;
  std::size_t j = 0;
  for_each_param([&](const ParamInfo&, Scalar& v) { if (j++ == i) out = &v; }, p);
  return *out;
}
template <class Scalar>
const Scalar& param_at(const Params<Scalar>& p, std::size_t i) noexcept {
  return param_at(const_cast<Params<Scalar>&>(p), i);
}

/// Empty when `v` obeys the field's rule, else what it must be.
inline const char* param_rule_violation(ParamRule rule, double v) noexcept {
  switch (rule) {
    case ParamRule::positive: return std::isfinite(v) && v > 0.0 ? "" : "finite and > 0";
    case ParamRule::non_negative: return std::isfinite(v) && v >= 0.0 ? "" : "finite and >= 0";
    case ParamRule::positive_or_inf: return v > 0.0 ? "" : "> 0 (may be +inf)";
  }
  return "";
}

/// Throws std::invalid_argument when `v` breaks the rule of `info` (one field on its own).
inline void check_param(const ParamInfo& info, double v) {
  const char* rule = param_rule_violation(info.rule, v);
  if (*rule == '\0') return;
  std::ostringstream os;
  os << "quadcopter::Params: " << info.name << " [" << info.unit << "] = " << v << " is invalid: it must be "
     << rule;
  throw std::invalid_argument(os.str());
}

template <class Scalar>
void Params<Scalar>::validate() const {
  for_each_param([](const ParamInfo& info, const Scalar& s) { check_param(info, value_of(s)); }, *this);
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
  if (!(value_of(omega_min) <= value_of(omega_max))) {
    std::ostringstream os;
    os << "quadcopter::Params: omega_min = " << value_of(omega_min) << " rad/s is above omega_max = "
       << value_of(omega_max) << " rad/s";
    throw std::invalid_argument(os.str());
  }
}

template <class Scalar>
template <class T>
Params<T> Params<Scalar>::cast() const {
  Params<T> o;
  for_each_param([](const ParamInfo&, const Scalar& from, T& to) { to = T(value_of(from)); }, *this, o);
  return o;
}

/// Field-by-field equality (exact, as for doubles: NaN != NaN).
template <class Scalar>
bool operator==(const Params<Scalar>& a, const Params<Scalar>& b) noexcept {
  bool same = true;
  for_each_param([&same](const ParamInfo&, const Scalar& x, const Scalar& y) { same = same && x == y; }, a, b);
  return same;
}
template <class Scalar>
bool operator!=(const Params<Scalar>& a, const Params<Scalar>& b) noexcept {
  return !(a == b);
}

}  // namespace quadcopter
