#pragma once
// Body-rate control: collective thrust and body rates (CTBR) in, rotor speeds out. The inner loop
// that a flight controller runs at the physics rate under an outer attitude or learning policy
// (the CTBR action space of quadcopter.envs):
//   tau_B = I (k_w o (w_cmd - w_B)) + w_B x (I w_B)
// i.e. feedback linearisation of Euler's equation (models/rigid_body.hpp, the full inertia tensor):
// without saturation and without the rotors' gyroscopic term each body rate follows its command
// as a first-order lag, d/dt (w_cmd - w_B) = -k_w o (w_cmd - w_B), time constant 1 / k_w. The
// thrust [N] along +z_B and the torques are then realised by the best-feasible allocation
// (allocation.hpp: thrust first, then roll/pitch, yaw given up first) within [0, omega_max].
//
// rate_law / rate_rotor_speeds are the ONE copy of the law, templated on the scalar: the batch
// engine (batch/rollout.hpp, on SIMD lanes with each drone's own Params) evaluates this code.
#include <cmath>
#include <stdexcept>
#include <string>

#include "../models/rigid_body.hpp"
#include "../params.hpp"
#include "../state.hpp"
#include "allocation.hpp"

namespace quadcopter {

/// Gains of the rate loop [1/s], one per body axis: the inverse time constants of the rate errors.
struct RateGains {
  Vector3<double> k_w = Vector3<double>(20.0, 20.0, 10.0);

  /// Throws std::invalid_argument unless every gain is finite and > 0.
  void validate() const {
    if (!(k_w.allFinite() && k_w.minCoeff() > 0.0))
      throw std::invalid_argument("RateGains: k_w must be finite and > 0 (each axis)");
  }
};

/// Thrust and body torques that drive the body rates w_B towards w_cmd (see the file comment).
template <class Scalar>
ThrustTorques<Scalar> rate_law(const Params<Scalar>& p, const RateGains& k, const Scalar& thrust,
                               const Vector3<Scalar>& w_cmd, const Vector3<Scalar>& w_B) noexcept {
  const Matrix3<Scalar> I = inertia_tensor(p);
  const Vector3<Scalar> acc = k.k_w.template cast<Scalar>().cwiseProduct(Vector3<Scalar>(w_cmd - w_B));
  const Vector3<Scalar> Iw = I.lazyProduct(w_B);
  ThrustTorques<Scalar> r;
  r.thrust = thrust;
  r.tau_B = I.lazyProduct(acc) + w_B.cross(Iw);
  return r;
}

/// rate_law, then the best-feasible allocation: the rotor speeds the rate loop commands.
template <class Scalar>
RotorSpeeds<Scalar> rate_rotor_speeds(const Params<Scalar>& p, const RateGains& k, const Scalar& thrust,
                                      const Vector3<Scalar>& w_cmd, const Vector3<Scalar>& w_B) noexcept {
  const ThrustTorques<Scalar> r = rate_law(p, k, thrust, w_cmd, w_B);
  return allocate_speeds(p, r.thrust, r.tau_B).omega;
}

}  // namespace quadcopter
