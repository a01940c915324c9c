#pragma once
// Aerodynamic forces and moments beyond the papers' linear drag: the formulation of RotorPy's
// Multirotor.compute_body_wrench (rotorpy 3.0, rotorpy/vehicles/multirotor.py), every term in the
// body frame (docs/aerodynamics.md has the equations and the tests):
//   v_a = R_WB^T (v_W - wind_W)                   body-frame airspeed
//   v_i = v_a + w_B x r_i                         local airspeed at rotor hub i (r_i = l (rx, ry, rz)_i)
//   D   = -|v_a| diag(c_Dx, c_Dy, c_Dz) v_a       parasitic drag, at the centre of mass
//   H_i = -w_i diag(k_d, k_d, k_z) v_i            rotor drag (H-force) and induced inflow, at hub i
//   L_i = k_h (v_ix^2 + v_iy^2) e3                translational lift, at hub i
//   M_i = -k_flap w_i (v_i x e3)                  blade-flapping moment
//   f_B = D + sum_i (H_i + L_i),  tau_B = sum_i r_i x (H_i + L_i) + M_i
// The rotors' thrust k w_i^2 and drag torque b w_i^2 are rotors.hpp's rotor_wrench; the linear drag
// diag(Ax, Ay, Az) of Luukkonen eq. (21) acts on the world-frame airspeed (rigid_body.hpp). Every
// coefficient defaults to 0, and a model evaluates these terms only when one is non-zero
// (has_aerodynamics, decided once at construction), so the papers' models cost nothing more.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "../params.hpp"
#include "../rotors.hpp"
#include "../scalar.hpp"
#include "../state.hpp"
#include "rigid_body.hpp"

namespace quadcopter {

/// True when a term of this file is switched on (some coefficient non-zero, in any batch lane).
template <class Scalar>
bool has_aerodynamics(const Params<Scalar>& p) noexcept {
  return !(is_zero(p.c_Dx) && is_zero(p.c_Dy) && is_zero(p.c_Dz) && is_zero(p.k_d) && is_zero(p.k_z) &&
           is_zero(p.k_h) && is_zero(p.k_flap));
}

/// The constant wind velocity of the parameters, world frame [m/s].
template <class Scalar>
Vector3<Scalar> wind_W(const Params<Scalar>& p) noexcept {
  return Vector3<Scalar>(p.wind_x, p.wind_y, p.wind_z);
}

/// A force [N] and a moment about the centre of mass [N m], both in the body frame.
template <class Scalar>
struct BodyWrench {
  Vector3<Scalar> f_B;
  Vector3<Scalar> tau_B;
};

/// Parasitic drag D = -|v_a| diag(c_D) v_a [N], body frame, for body-frame airspeed va_B [m/s].
/// |v_a| is taken as sqrt(|v_a|^2 + tiny) so that its derivative (AutoDiff Jacobians) is 0, not
/// NaN, at zero airspeed, where D is flat.
template <class Scalar>
Vector3<Scalar> parasitic_drag(const Params<Scalar>& p, const Vector3<Scalar>& va_B) noexcept {
  using std::sqrt;
  const Scalar speed = sqrt(va_B.squaredNorm() + Scalar(std::numeric_limits<double>::min()));
  return -speed * Vector3<Scalar>(p.c_Dx * va_B[0], p.c_Dy * va_B[1], p.c_Dz * va_B[2]);
}

/// The aerodynamic wrench of the file comment for body-frame airspeed va_B [m/s], body rates w_B
/// [rad/s] and rotor speeds omega [rad/s]. Branch-free.
template <class Scalar, class DU>
BodyWrench<Scalar> aerodynamic_wrench(const Params<Scalar>& p, const Vector3<Scalar>& va_B, const Vector3<Scalar>& w_B,
                                      const Eigen::MatrixBase<DU>& omega) noexcept {
  BodyWrench<Scalar> out{parasitic_drag(p, va_B), Vector3<Scalar>::Zero()};
  for (int i = 0; i < 4; ++i) {
    const Vector3<Scalar> r = rotor_position(p, i);
    const Vector3<Scalar> v = va_B + w_B.cross(r);
    const Scalar w = omega[i];
    const Vector3<Scalar> f(-w * p.k_d * v[0], -w * p.k_d * v[1], -w * p.k_z * v[2] + p.k_h * (v[0] * v[0] + v[1] * v[1]));
    out.f_B += f;
    // r x f plus the flapping moment -k_flap w (v x e3) = -k_flap w (v_y, -v_x, 0).
    out.tau_B += r.cross(f) + Vector3<Scalar>(-p.k_flap * w * v[1], p.k_flap * w * v[0], Scalar(0));
  }
  return out;
}

/// What a rigid-body model adds when has_aerodynamics(p): the acceleration f_W / m [m/s^2]
/// (world frame) and the moment tau_B [N m] (body frame), for attitude R_WB, world velocity v_W and
/// body rates w_B. With `omega` null (a model driven by a wrench, derivative_from_wrench: the rotor
/// speeds are unknown) only the parasitic drag acts; the rotor terms need each rotor's speed.
template <class Scalar>
struct AeroLoads {
  Vector3<Scalar> a_W;    ///< f_W / m [m/s^2], world frame
  Vector3<Scalar> tau_B;  ///< [N m], body frame
};
/// `wind` is the wind velocity [m/s], world frame (wind_W(p), or a time-varying wind's at this instant).
template <class Scalar, class OM>
AeroLoads<Scalar> aerodynamic_loads(const Params<Scalar>& p, const Matrix3<Scalar>& R_WB, const Vector3<Scalar>& v_W,
                                     const Vector3<Scalar>& w_B, const OM* omega, const Vector3<Scalar>& wind) noexcept {
  const Vector3<Scalar> va_B = R_WB.transpose() * (v_W - wind);
  const BodyWrench<Scalar> a = omega ? aerodynamic_wrench(p, va_B, w_B, *omega)
                                     : BodyWrench<Scalar>{parasitic_drag(p, va_B), Vector3<Scalar>::Zero()};
  return {(R_WB * a.f_B) / p.m, a.tau_B};
}

/// For the papers' own models (EulerLagrange, TangPhelps), which have a diagonal inertia and no
/// aerodynamics: throws std::invalid_argument naming what `p` switches on that `model` lacks
/// (`fixed_layout`: the model's rotor layout is its own; `no_wind`: it has no airspeed).
template <class Scalar>
void require_papers_physics(const Params<Scalar>& p, const char* model, bool fixed_layout, bool no_wind) {
  std::string what;
  if (has_inertia_products(p)) what = "products of inertia (Ixy, Ixz, Iyz)";
  else if (has_aerodynamics(p)) what = "aerodynamics (c_Dx, c_Dy, c_Dz, k_d, k_z, k_h, k_flap)";
  else if (no_wind && !(is_zero(p.wind_x) && is_zero(p.wind_y) && is_zero(p.wind_z))) what = "wind (wind_x, wind_y, wind_z)";
  else if (!is_zero(p.rotor_radius) || !is_zero(p.ground_stiffness))
    what = "ground (rotor_radius: ground effect, ground_stiffness: contact)";
  else if (fixed_layout) {
    const Params<double> d;
    for (std::size_t i = 0; i < 4; ++i)
      if (value_of(p.rx[i]) != d.rx[i] || value_of(p.ry[i]) != d.ry[i] || value_of(p.rz[i]) != d.rz[i] ||
          value_of(p.spin[i]) != d.spin[i])
        what = "rotor layouts other than its own (r1..r4, s1..s4)";
  }
  if (!what.empty())
    throw std::invalid_argument(std::string(model) + " is the paper's model and has no " + what +
                                "; NewtonEuler and NewtonEulerQuaternion have them");
}

}  // namespace quadcopter
