#pragma once
// Rotor geometry, spin directions and the maps between rotor speeds and (thrust, body torques),
// Luukkonen (2011) eq. (6)-(8) and its inverse eq. (24), with the yaw sign fixed by one spin
// convention (docs/errata.md, E1/E2):
//
//            x_B (front)
//              ^
//          (1) CW
//              |
//  (4) CCW ----+---- (2) CCW     -> -y_B ; y_B points left, z_B up (out of the page)
//              |
//          (3) CW
//
//   rotor 1 at (+l, 0, 0), rotor 2 at (0, -l, 0), rotor 3 at (-l, 0, 0), rotor 4 at (0, +l, 0).
//   Rotors 1 and 3 spin clockwise seen from above (angular momentum along -z_B), 2 and 4
//   counter-clockwise. Each rotor's drag torque b w_i^2 acts on the body against its spin, so
//   tau_psi = b (w1^2 - w2^2 + w3^2 - w4^2): raising 1 and 3 yaws positively (Luukkonen section 3).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "params.hpp"
#include "state.hpp"

namespace quadcopter {

/// Spin direction of each rotor about +z_B: +1 counter-clockwise seen from above, -1 clockwise.
inline constexpr int kRotorSpin[4] = {-1, +1, -1, +1};

/// Total thrust along +z_B [N] and body torques tau_B [N m].
template <class Scalar>
struct Wrench {
  Scalar thrust;
  Vector3<Scalar> tau_B;  // (tau_phi, tau_theta, tau_psi), body frame
};

/// The mixer M with [T, tau_phi, tau_theta, tau_psi]^T = M (w1^2, w2^2, w3^2, w4^2)^T, eq. (7)-(8).
template <class Scalar>
Eigen::Matrix<Scalar, 4, 4> mixer_matrix(const Params<Scalar>& p) {
  const Scalar k = p.k, lk = p.l * p.k, b = p.b, z(0);
  Eigen::Matrix<Scalar, 4, 4> M;
  M << k, k, k, k,
      z, -lk, z, lk,
      -lk, z, lk, z,
      b, -b, b, -b;
  return M;
}

/// Rotor speeds -> thrust and torques, eq. (6)-(8) (rotor inertia term I_M w_dot omitted, as in the paper).
template <class Scalar, class Derived>
Wrench<Scalar> rotor_wrench(const Params<Scalar>& p, const Eigen::MatrixBase<Derived>& omega) noexcept {
  const Scalar w1 = omega[0] * omega[0], w2 = omega[1] * omega[1];
  const Scalar w3 = omega[2] * omega[2], w4 = omega[3] * omega[3];
  Wrench<Scalar> out;
  out.thrust = p.k * (w1 + w2 + w3 + w4);
  const Scalar lk = p.l * p.k;
  out.tau_B << lk * (w4 - w2), lk * (w3 - w1), p.b * (w1 - w2 + w3 - w4);
  return out;
}

/// Net rotor angular momentum about +z_B divided by I_M: sum_i spin_i w_i = -(w1 - w2 + w3 - w4).
/// Luukkonen's w_Gamma = w1 - w2 + w3 - w4 (eq. 11) is its negative.
template <class Derived>
typename Derived::Scalar rotor_spin_sum(const Eigen::MatrixBase<Derived>& omega) noexcept {
  return -omega[0] + omega[1] - omega[2] + omega[3];
}

/// Inverse map, eq. (24) with the corrected yaw sign: squared rotor speeds giving thrust T and
/// torques tau_B exactly. Entries may be negative when the request is infeasible.
template <class Scalar, class Derived>
RotorSpeeds<Scalar> squared_rotor_speeds(const Params<Scalar>& p, const Scalar& thrust,
                                         const Eigen::MatrixBase<Derived>& tau_B) noexcept {
  const Scalar a = thrust / (Scalar(4) * p.k);
  const Scalar rp = tau_B[0] / (Scalar(2) * p.k * p.l);
  const Scalar rt = tau_B[1] / (Scalar(2) * p.k * p.l);
  const Scalar ry = tau_B[2] / (Scalar(4) * p.b);
  RotorSpeeds<Scalar> w2;
  w2 << a - rt + ry, a - rp - ry, a + rt + ry, a + rp - ry;
  return w2;
}

/// Rotor speeds for (T, tau_B); throws std::domain_error naming the rotor if the request needs a
/// negative squared speed or a speed above omega_max (best-feasible allocation is a separate step).
/// The inverse map's own round-off is not infeasibility: a squared speed within 16 eps of the
/// largest |w_i^2| below 0 (a stopped rotor, e.g. w^2 = -7e-15) is 0, and one as close above
/// omega_max^2 is omega_max (tests/python/test_properties.py, the stopped-rotor round trip).
template <class Scalar, class Derived>
RotorSpeeds<Scalar> rotor_speeds(const Params<Scalar>& p, const Scalar& thrust,
                                 const Eigen::MatrixBase<Derived>& tau_B) {
  using std::sqrt;
  const RotorSpeeds<Scalar> w2 = squared_rotor_speeds(p, thrust, tau_B);
  const double wmax = value_of(p.omega_max);
  double largest = 0.0;
  for (int i = 0; i < 4; ++i) largest = std::max(largest, std::abs(value_of(w2[i])));
  const double eps16 = 16.0 * std::numeric_limits<double>::epsilon();
  const double low = -eps16 * largest, high = (1.0 + eps16) * wmax * wmax;
  RotorSpeeds<Scalar> w;
  for (int i = 0; i < 4; ++i) {
    const double v = value_of(w2[i]);
    if (!(v >= low) || !(v <= high)) {
      std::ostringstream os;
      os << "rotor_speeds: infeasible request T = " << value_of(thrust) << " N, tau = ("
         << value_of(tau_B[0]) << ", " << value_of(tau_B[1]) << ", " << value_of(tau_B[2])
         << ") N m: rotor " << (i + 1) << " would need w^2 = " << v << " rad^2/s^2, outside [0, "
         << wmax * wmax << "]";
      throw std::domain_error(os.str());
    }
    if (v <= 0.0) w[i] = Scalar(0);
    else if (v >= wmax * wmax) w[i] = p.omega_max;
    else w[i] = sqrt(w2[i]);
  }
  return w;
}

/// Rotor speed of hover, w_h = sqrt(m g / (4 k)) [rad/s].
template <class Scalar>
Scalar hover_speed(const Params<Scalar>& p) noexcept {
  using std::sqrt;
  return sqrt(p.m * p.g / (Scalar(4) * p.k));
}

}  // namespace quadcopter
