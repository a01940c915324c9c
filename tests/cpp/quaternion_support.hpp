#pragma once
// Shared setups of the quaternion-model tests (test_quaternion.cpp, test_quaternion_cvode.cpp).
#include <algorithm>
#include <cmath>

#include "test_support.hpp"

namespace qct {

using quadcopter::NewtonEulerQuaternion;
using QState = quadcopter::QuaternionStateVector<double>;
namespace qidx = quadcopter::qidx;

/// A free rigid body with three distinct principal moments (no gravity, drag or rotor inertia):
/// a torque-free tumble about all three axes, the intermediate one unstable.
inline Params<double> tumble_params() {
  Params<double> p = free_body_params();
  p.Ixx = 4e-3;
  p.Iyy = 6e-3;
  p.Izz = 9e-3;
  return p;
}

/// Tumbling from a generic attitude, spun mostly about the intermediate (y_B) axis.
inline QState tumble_state() {
  State x = State::Zero();
  x.segment<3>(quadcopter::idx::euler) << 0.3, -0.4, 0.8;
  x.segment<3>(quadcopter::idx::body_rates) << 0.2, 6.0, 0.3;
  return quadcopter::euler_to_quaternion_state(x);
}

/// Kinetic energy 1/2 w^T I w [J] and world-frame angular momentum R_WB I w_B [kg m^2/s].
inline double rotational_energy(const Params<double>& p, const QState& x) {
  const Eigen::Vector3d w = x.segment<3>(qidx::body_rates);
  return 0.5 * (p.Ixx * w[0] * w[0] + p.Iyy * w[1] * w[1] + p.Izz * w[2] * w[2]);
}
inline Eigen::Vector3d angular_momentum_W(const Params<double>& p, const QState& x) {
  const Eigen::Vector3d w = x.segment<3>(qidx::body_rates);
  const Eigen::Vector3d L_B(p.Ixx * w[0], p.Iyy * w[1], p.Izz * w[2]);
  return quadcopter::quaternion_rotation_WB(Eigen::Vector4d(x.segment<4>(qidx::quaternion))) * L_B;
}

/// Largest difference between a NewtonEuler and a NewtonEulerQuaternion trajectory on the same
/// sample times: the attitudes as rotation matrices (Euler angles may wrap), the rest component-wise.
template <class TE, class TQ>
double max_difference(const TE& te, const TQ& tq) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < te.x.rows(); ++i) {
    const State a = te.x.row(i).transpose();
    const QState b = tq.x.row(i).transpose();
    const Eigen::Vector3d eta = a.segment<3>(quadcopter::idx::euler);
    const Eigen::Vector4d q = b.segment<4>(qidx::quaternion);
    worst = std::max(worst, (quadcopter::rotation_WB(eta) - quadcopter::quaternion_rotation_WB(q)).lpNorm<Eigen::Infinity>());
    worst = std::max(worst, (a.segment<6>(0) - b.segment<6>(0)).lpNorm<Eigen::Infinity>());
    worst = std::max(worst, (a.segment<3>(quadcopter::idx::body_rates) - b.segment<3>(qidx::body_rates)).lpNorm<Eigen::Infinity>());
  }
  return worst;
}

/// | |q| - 1 | of a state.
inline double norm_error(const QState& x) { return std::abs(x.segment<4>(qidx::quaternion).norm() - 1.0); }

}  // namespace qct
