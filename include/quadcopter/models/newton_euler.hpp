#pragma once
// Newton-Euler quadrotor model, Luukkonen (2011) section 2.1 with the drag of section 2.3.
//   xi_dot  = v_W
//   v_W_dot = -g e3 + (T/m) R_WB e3 - (1/m) diag(Ax, Ay, Az) (v_W - wind_W) + R_WB f_aero / m   eq. (10), (21)
//   eta_dot = W_eta^{-1} w_B                                              eq. (4)
//   I w_B_dot = tau_B + tau_aero - w_B x (I w_B) - w_B x h_B,  h_B = I_M sum_i s_i w_i e3   eq. (11)
// with h_B the rotors' angular momentum in the body frame (spins s_i from rotors.hpp). The sign of
// the gyroscopic term follows from that spin convention and differs from the printed eq. (11);
// see docs/errata.md (E2). Beyond the paper, all 0 by default: the rotor layout, a full inertia
// tensor, a constant wind and RotorPy's aerodynamics (f_aero, tau_aero: aerodynamics.hpp).
// Everything but the attitude is the skeleton it shares with NewtonEulerQuaternion
// (rigid_body_model.hpp); here are the ZYX Euler angles eta = (phi, theta, psi).
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "../params.hpp"
#include "../rotation.hpp"
#include "../state.hpp"
#include "rigid_body.hpp"
#include "rigid_body_model.hpp"

namespace quadcopter {

/// The attitude policy of NewtonEuler (rigid_body_model.hpp): ZYX Euler angles eta at idx::euler,
/// their sines and cosines computed once per evaluation.
template <class Scalar_>
struct ZyxEulerAttitude {
  using Scalar = Scalar_;
  using State = StateVector<Scalar>;
  static constexpr int kSize = 3;
  static constexpr std::array<const char*, kStateSize> kStateNames = ::quadcopter::kStateNames;
  static_assert(idx::euler == 6 && idx::body_rates == 9, "ZyxEulerAttitude: the skeleton's layout");

  EulerTrig<Scalar> c;

  template <class DX>
  explicit ZyxEulerAttitude(const Eigen::MatrixBase<DX>& x) noexcept : c(x.template segment<3>(idx::euler)) {}

  /// z_B^W, the third column of R_WB (eq. 3).
  Triple<Scalar> z_B_W() const noexcept {
    return {c.cpsi * c.sth * c.cphi + c.spsi * c.sphi, c.spsi * c.sth * c.cphi - c.cpsi * c.sphi, c.cth * c.cphi};
  }
  Matrix3<Scalar> R_WB() const noexcept { return rotation_WB(c); }

  /// eq. (4): eta_dot = W_eta^{-1} w_B; singular where cos(theta) = 0.
  std::array<Scalar, kSize> rates(const Scalar& p, const Scalar& q, const Scalar& r) const noexcept {
    const Scalar s = c.sphi * q + c.cphi * r;  // shared by the first and last rows
    return {p + s * c.sth / c.cth, c.cphi * q - c.sphi * r, s / c.cth};
  }

  /// The third row of R_WB (eq. 3): the world z components of x_B, y_B, z_B.
  template <class DX>
  static Triple<Scalar> z_W_B(const Eigen::MatrixBase<DX>& x) noexcept {
    const EulerTrig<Scalar> t(x.template segment<3>(idx::euler));
    return {-t.sth, t.cth * t.sphi, t.cth * t.cphi};
  }
  static void set_level(State& x, const Scalar& psi) noexcept { x[idx::psi] = psi; }
};

template <class Scalar_>
class NewtonEuler : public RigidBodyModel<NewtonEuler<Scalar_>, ZyxEulerAttitude<Scalar_>> {
  using Skeleton = RigidBodyModel<NewtonEuler<Scalar_>, ZyxEulerAttitude<Scalar_>>;

 public:
  using typename Skeleton::State;

  /// Validates the parameters (std::invalid_argument on a non-physical value).
  explicit NewtonEuler(const Params<Scalar_>& params = Params<Scalar_>{}) : Skeleton(params) {}

  /// Signed distance from the ZYX singularity, cos(theta): the attitude is undefined where it is 0,
  /// and a sign change between two states means a step went across it.
  static double singularity_measure(const State& x) noexcept {
    using std::cos;
    return cos(value_of(x[idx::theta]));
  }
  static constexpr const char* kSingularityName = "pitch reached the ZYX Euler singularity (theta = +-90 deg)";
};

}  // namespace quadcopter
