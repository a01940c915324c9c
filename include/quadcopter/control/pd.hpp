#pragma once
// PD attitude-and-altitude stabilisation, Luukkonen (2011) section 4, eq. (23), Table 2 gains:
//   T        = (g + K_zD (z_dot_d - z_dot) + K_zP (z_d - z)) m / (C_phi C_theta)
//   tau_phi  = (K_phiD (phi_dot_d - phi_dot) + K_phiP (phi_d - phi)) I_xx       (likewise theta, psi)
// then rotor speeds by eq. (24) within the limits (allocation.hpp). The Euler-angle rates come
// from the body rates, eta_dot = W_eta^-1 w_B (eq. 4); desired rates are zero (hover); the yaw
// error is wrapped to [-pi, pi]. x and y are not controlled (the paper's point: they drift).
#include <cmath>

#include "../params.hpp"
#include "../rotation.hpp"
#include "allocation.hpp"
#include "controller.hpp"
#include "inversion.hpp"

namespace quadcopter {

struct PdGains {  // Table 2
  double kz_p = 1.5, kz_d = 2.5;
  double kphi_p = 6.0, kphi_d = 1.75;
  double ktheta_p = 6.0, ktheta_d = 1.75;
  double kpsi_p = 6.0, kpsi_d = 1.75;
};

inline double wrap_angle(double a) noexcept { return std::remainder(a, 6.283185307179586476925286766559); }

class PdController final : public Controller {
 public:
  PdController(const Params<double>& p, const PdGains& gains = PdGains{}, double z_d = 0.0,
               const Vector3<double>& eta_d = Vector3<double>::Zero())
      : p_(p), k_(gains), z_d_(z_d), eta_d_(eta_d) {
    p_.validate();
  }

  /// Thrust, torques and their allocation at (t, x); a pure function of its arguments.
  InversionResult command(double /*t*/, const State& x) const noexcept {
    const Vector3<double> eta = x.segment<3>(idx::euler);
    const EulerTrig<double> c(eta);
    const Vector3<double> eta_dot = body_to_euler_rates(c) * x.segment<3>(idx::body_rates);
    InversionResult r;
    r.eta = eta_d_;
    r.thrust = (p_.g + k_.kz_d * (0.0 - x[idx::vz]) + k_.kz_p * (z_d_ - x[idx::z])) * p_.m / (c.cphi * c.cth);
    r.tau_B << (k_.kphi_d * (0.0 - eta_dot[0]) + k_.kphi_p * (eta_d_[0] - eta[0])) * p_.Ixx,
        (k_.ktheta_d * (0.0 - eta_dot[1]) + k_.ktheta_p * (eta_d_[1] - eta[1])) * p_.Iyy,
        (k_.kpsi_d * (0.0 - eta_dot[2]) + k_.kpsi_p * wrap_angle(eta_d_[2] - eta[2])) * p_.Izz;
    r.allocation = allocate(p_, r.thrust, r.tau_B);
    return r;
  }
  Input compute(double t, const State& x) override { return command(t, x).allocation.omega; }

  const Params<double>& params() const noexcept { return p_; }
  const PdGains& gains() const noexcept { return k_; }
  double z_d() const noexcept { return z_d_; }
  const Vector3<double>& eta_d() const noexcept { return eta_d_; }

 private:
  Params<double> p_;
  PdGains k_;
  double z_d_;
  Vector3<double> eta_d_;
};

}  // namespace quadcopter
