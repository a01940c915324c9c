#pragma once
// PD attitude-and-altitude stabilisation, Luukkonen (2011) section 4, eq. (23), Table 2 gains:
//   T        = (g + K_zD (z_dot_d - z_dot) + K_zP (z_d - z)) m / (C_phi C_theta)
//   tau_phi  = (K_phiD (phi_dot_d - phi_dot) + K_phiP (phi_d - phi)) I_xx       (likewise theta, psi)
// then rotor speeds by the best-feasible allocation of eq. (24) within the limits (allocation.hpp).
// The Euler-angle rates come from the body rates, eta_dot = W_eta^-1 w_B (eq. 4); desired rates are
// zero (hover); the yaw error is wrapped to [-pi, pi]. x and y are not controlled (the paper's
// point: they drift).
//
// pd_law / pd_rotor_speeds are the ONE copy of the law, templated on the scalar: PdController
// (double), the batch engine (batch/rollout.hpp, on SIMD lanes with each drone's own Params) and
// AutoDiff all evaluate this code.
#include <cmath>

#include "../params.hpp"
#include "../rotation.hpp"
#include "../scalar.hpp"
#include "allocation.hpp"
#include "controller.hpp"
#include "inversion.hpp"

namespace quadcopter {

/// Gains of eq. (23); the defaults are the paper's Table 2.
struct PdGains {
  double kz_p = 1.5, kz_d = 2.5;
  double kphi_p = 6.0, kphi_d = 1.75;
  double ktheta_p = 6.0, ktheta_d = 1.75;
  double kpsi_p = 6.0, kpsi_d = 1.75;
};

/// The list of PdGains fields: fn(name, field_of_g0, field_of_g1, ...) per gain, in order (for
/// validation, the bindings' keywords, repr and FIELDS).
template <class Fn, class G0, class... G>
constexpr void for_each_gain(Fn&& fn, G0&& g0, G&&... g) {
  fn("kz_p", g0.kz_p, g.kz_p...), fn("kz_d", g0.kz_d, g.kz_d...);
  fn("kphi_p", g0.kphi_p, g.kphi_p...), fn("kphi_d", g0.kphi_d, g.kphi_d...);
  fn("ktheta_p", g0.ktheta_p, g.ktheta_p...), fn("ktheta_d", g0.ktheta_d, g.ktheta_d...);
  fn("kpsi_p", g0.kpsi_p, g.kpsi_p...), fn("kpsi_d", g0.kpsi_d, g.kpsi_d...);
}

/// Set point of eq. (23): altitude z_d [m] and attitude eta_d = (phi_d, theta_d, psi_d) [rad];
/// the desired rates are zero.
struct PdSetpoint {
  double z_d = 0.0;
  Vector3<double> eta_d = Vector3<double>::Zero();
};

/// Thrust and torques of eq. (23) at state x, for any scalar (double, float, AutoDiff, lanes).
template <class Scalar>
ThrustTorques<Scalar> pd_law(const Params<Scalar>& p, const PdGains& k, const PdSetpoint& sp,
                             const StateVector<Scalar>& x) noexcept {
  const EulerTrig<Scalar> c(x.template segment<3>(idx::euler));
  const Vector3<Scalar> eta_dot = body_to_euler_rates(c).lazyProduct(x.template segment<3>(idx::body_rates));
  auto S = [](double v) { return Scalar(v); };
  ThrustTorques<Scalar> r;
  r.thrust = (p.g + S(k.kz_d) * (S(0) - x[idx::vz]) + S(k.kz_p) * (S(sp.z_d) - x[idx::z])) * p.m / (c.cphi * c.cth);
  r.tau_B[0] = (S(k.kphi_d) * (S(0) - eta_dot[0]) + S(k.kphi_p) * (S(sp.eta_d[0]) - x[idx::phi])) * p.Ixx;
  r.tau_B[1] = (S(k.ktheta_d) * (S(0) - eta_dot[1]) + S(k.ktheta_p) * (S(sp.eta_d[1]) - x[idx::theta])) * p.Iyy;
  r.tau_B[2] = (S(k.kpsi_d) * (S(0) - eta_dot[2]) + S(k.kpsi_p) * wrap_angle(Scalar(S(sp.eta_d[2]) - x[idx::psi]))) * p.Izz;
  return r;
}

/// eq. (23) then the best-feasible allocation: the rotor speeds the PD commands.
template <class Scalar>
RotorSpeeds<Scalar> pd_rotor_speeds(const Params<Scalar>& p, const PdGains& k, const PdSetpoint& sp,
                                    const StateVector<Scalar>& x) noexcept {
  const ThrustTorques<Scalar> r = pd_law(p, k, sp, x);
  return allocate_speeds(p, r.thrust, r.tau_B).omega;
}

class PdController final : public Controller {
 public:
  PdController(const Params<double>& p, const PdGains& gains = PdGains{}, double z_d = 0.0,
               const Vector3<double>& eta_d = Vector3<double>::Zero())
      : p_(p), k_(gains), sp_{z_d, eta_d} {
    p_.validate();
    for_each_gain([](const char* name, double v) {
      if (!std::isfinite(v)) throw std::invalid_argument(std::string("PdController: gain ") + name + " must be finite");
    }, k_);
    if (!std::isfinite(z_d) || !eta_d.allFinite())
      throw std::invalid_argument("PdController: the set point z_d, eta_d must be finite");
  }

  /// Thrust, torques and their allocation at (t, x); a pure function of its arguments.
  InversionResult command(double /*t*/, const State& x) const noexcept {
    const ThrustTorques<double> tt = pd_law(p_, k_, sp_, x);
    InversionResult r;
    r.eta = sp_.eta_d;
    r.thrust = tt.thrust;
    r.tau_B = tt.tau_B;
    r.allocation = allocate(p_, tt);
    return r;
  }
  Input compute(double /*t*/, const State& x) override { return pd_rotor_speeds(p_, k_, sp_, x); }

  const Params<double>& params() const noexcept { return p_; }
  const PdGains& gains() const noexcept { return k_; }
  const PdSetpoint& setpoint() const noexcept { return sp_; }
  double z_d() const noexcept { return sp_.z_d; }
  const Vector3<double>& eta_d() const noexcept { return sp_.eta_d; }

 private:
  Params<double> p_;
  PdGains k_;
  PdSetpoint sp_;
};

/// du/dx of the PD: AutoDiff of pd_rotor_speeds, the law compute() evaluates.
template <>
struct ControllerJacobian<PdController> {
  static constexpr bool available = true;
  template <class X>
  static bool eval(const PdController& c, double /*t*/, const X& x, Controller::InputJacobian& du_dx) {
    const Params<detail::ControllerAD> pa = c.params().cast<detail::ControllerAD>();
    return detail::autodiff_input_jacobian([&](const StateVector<detail::ControllerAD>& xa) {
      return pd_rotor_speeds(pa, c.gains(), c.setpoint(), xa);
    }, x, du_dx);
  }
};

}  // namespace quadcopter
