#pragma once
// Trajectory inversion, Luukkonen (2011) section 5, eq. (25)-(27): from a desired acceleration,
// velocity and yaw to roll, pitch and thrust; from the angles' derivatives to the body torques of
// the Euler-Lagrange equations (20); then rotor speeds by allocation (eq. 24 within the limits).
//
//   d = xi_ddot + A (xi_dot - wind) / m                                     eq. (27), world frame
//   phi   = asin((d_x S_psi - d_y C_psi) / |d + g e3|)                      eq. (26), erratum E7
//   theta = atan((d_x C_psi + d_y S_psi) / (d_z + g))
//   T     = m (d + g e3) . R_WB(phi, theta, psi) e3
//   tau_B = I w_dot + w x (I w) + w_B x h_B,  w = W eta_dot               eq. (11); = eq. (20), E8
// tilt_thrust is templated on the scalar: on Jet2 it yields the angles' first and second time
// derivatives exactly. The rotor gyroscopic torque w_B x h_B depends on the rotor speeds being
// solved for; a short fixed-point iteration resolves it (I_M w is ~1e-4 of I w_B for these rates).
#include <cmath>

#include <unsupported/Eigen/AutoDiff>

#include "../models/rigid_body.hpp"
#include "../params.hpp"
#include "../rotation.hpp"
#include "allocation.hpp"
#include "jet.hpp"
#include "jounce.hpp"

namespace quadcopter {

namespace detail {
/// atan for every scalar of the laws (double, Jet2, AutoDiff): Eigen 3.4's AutoDiffScalar has no atan.
template <class S>
S arctan(const S& x) noexcept {
  using std::atan;
  return atan(x);
}
template <class D>
auto arctan(const Eigen::AutoDiffScalar<D>& x) {
  using P = Eigen::AutoDiffScalar<typename Eigen::internal::remove_all<D>::type::PlainObject>;
  const P a(x);
  using std::atan;
  return P(atan(a.value()), a.derivatives() / (1.0 + a.value() * a.value()));
}
}  // namespace detail

template <class S>
struct TiltThrust {
  S phi, theta, thrust;  ///< roll [rad], pitch [rad], total thrust [N]
};

/// eq. (26) with the norm of erratum E7: the attitude and thrust that produce the world-frame
/// specific force d + g e3 (d of eq. 27). Needs d_z + g > 0 (thrust upwards).
template <class S>
TiltThrust<S> tilt_thrust(const Params<double>& p, const S& dx, const S& dy, const S& dz, const S& psi) noexcept {
  using std::asin, std::cos, std::sin, std::sqrt;
  const S dzg = dz + S(p.g);
  const S sps = sin(psi), cps = cos(psi);
  const S norm = sqrt(dx * dx + dy * dy + dzg * dzg);
  TiltThrust<S> out;
  out.phi = asin((dx * sps - dy * cps) / norm);
  out.theta = detail::arctan(S((dx * cps + dy * sps) / dzg));
  const S sph = sin(out.phi), cph = cos(out.phi), sth = sin(out.theta), cth = cos(out.theta);
  out.thrust = S(p.m) * (dx * (sth * cps * cph + sps * sph) + dy * (sth * sps * cph - cps * sph) + dzg * cth * cph);
  return out;
}

/// Rigid-body torques tau_B [N m] that give the Euler-angle rates and accelerations, without the
/// rotor gyroscopic term: Euler's equation (11) solved for the torque, tau_B = I w_dot + w x (I w),
/// with w = W eta_dot and w_dot = W eta_ddot + W_dot eta_dot (body frame; the full inertia tensor).
/// For a diagonal I it equals eq. (20)'s W^-T (J eta_ddot + C eta_dot) with the generalised torques of
/// erratum E8 (tests/cpp/test_control.cpp checks both against the models).
inline Vector3<double> rigid_body_torques(const Params<double>& p, const Vector3<double>& eta,
                                          const Vector3<double>& eta_dot, const Vector3<double>& eta_ddot) {
  const Matrix3<double> W = euler_rates_to_body(eta);
  const Vector3<double> w = W * eta_dot;
  const Vector3<double> w_dot = W * eta_ddot + euler_rates_to_body_dot(eta, eta_dot) * eta_dot;
  const Matrix3<double> I = inertia_tensor(p);
  return I * w_dot + w.cross(I * w);
}

/// The command of a trajectory-following controller: attitude, rates, thrust and the allocation.
struct InversionResult {
  Vector3<double> eta = Vector3<double>::Zero();       ///< commanded (phi, theta, psi) [rad]
  Vector3<double> eta_dot = Vector3<double>::Zero();   ///< [rad/s]
  Vector3<double> eta_ddot = Vector3<double>::Zero();  ///< [rad/s^2]
  double thrust = 0.0;                                 ///< requested thrust [N]
  Vector3<double> tau_B = Vector3<double>::Zero();     ///< requested torques [N m], gyroscopic term included
  Allocation allocation;
};

/// Commanded angles and their derivatives for a flat output (position derivatives up to snap, yaw):
/// eq. (26)-(27) evaluated on jets of d, d_dot, d_ddot.
inline TiltThrust<Jet2<double>> tilt_thrust_jet(const Params<double>& p, const FlatOutput& f) noexcept {
  using J = Jet2<double>;
  J d[3];
  const double A[3] = {p.Ax, p.Ay, p.Az};
  const Vector3<double> drag = linear_drag_W(p, f.vel);  // on the airspeed; the wind is constant
  for (int i = 0; i < 3; ++i)
    d[i] = J(f.acc[i] + drag[i] / p.m, f.jerk[i] + A[i] * f.acc[i] / p.m, f.snap[i] + A[i] * f.jerk[i] / p.m);
  return tilt_thrust(p, d[0], d[1], d[2], J(f.psi, f.psi_dot, f.psi_ddot));
}

/// Rotor speeds for torques tau_rigid plus the gyroscopic term w_B x h_B(w), by fixed point.
inline Allocation allocate_with_gyroscopic(const Params<double>& p, double thrust, const Vector3<double>& tau_rigid,
                                           const Vector3<double>& w_B, Vector3<double>* tau_total = nullptr) {
  Allocation a = allocate(p, thrust, tau_rigid);
  Vector3<double> tau = tau_rigid;
  if (p.I_M != 0.0) {
    for (int it = 0; it < 4; ++it) {  // contraction factor ~ I_M |w_B| / (b w) << 1
      const double h = p.I_M * rotor_spin_sum(p, a.omega);
      tau = tau_rigid + Vector3<double>(w_B[1] * h, -w_B[0] * h, 0.0);  // w_B x (h e3)
      a = allocate(p, thrust, tau);
    }
  }
  if (tau_total) *tau_total = tau;
  return a;
}

/// Full open-loop inversion of a flat output (section 5.1): the rotor speeds that fly it.
inline InversionResult invert_flat_output(const Params<double>& p, const FlatOutput& f) {
  const TiltThrust<Jet2<double>> tt = tilt_thrust_jet(p, f);
  InversionResult r;
  r.eta << tt.phi.v, tt.theta.v, f.psi;
  r.eta_dot << tt.phi.d, tt.theta.d, f.psi_dot;
  r.eta_ddot << tt.phi.dd, tt.theta.dd, f.psi_ddot;
  r.thrust = tt.thrust.v;
  const Vector3<double> tau = rigid_body_torques(p, r.eta, r.eta_dot, r.eta_ddot);
  const Vector3<double> w_B = euler_rates_to_body(r.eta) * r.eta_dot;
  r.allocation = allocate_with_gyroscopic(p, r.thrust, tau, w_B, &r.tau_B);
  return r;
}

}  // namespace quadcopter
