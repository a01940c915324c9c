#pragma once
// Rotor geometry, spin directions and the maps between rotor speeds and (thrust, body torques),
// Luukkonen (2011) eq. (6)-(8) and its inverse eq. (24) generalised to any layout of four rotors
// with parallel axes along z_B (Params: rx, ry, rz in arm lengths l, spins s_i):
//   f_i = k w_i^2 along +z_B at r_i = l (rx_i, ry_i, rz_i)
//   T = sum_i f_i,   tau_B = sum_i r_i x (f_i e3) - b sum_i s_i w_i^2 e3
//     = (l sum_i ry_i f_i, -l sum_i rx_i f_i, -b sum_i s_i w_i^2)
// The drag torque b w_i^2 of a rotor acts on the body against its spin. The default layout is
// Luukkonen's "+" with the yaw sign fixed by one spin convention (docs/errata.md, E1/E2):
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
//   counter-clockwise, so tau_psi = b (w1^2 - w2^2 + w3^2 - w4^2): raising 1 and 3 yaws positively
//   (Luukkonen section 3). The "x" layout is the "+" turned by -45 deg about z_B (rotor 1 front
//   right, 2 back right, 3 back left, 4 front left), same spins. Derivation and tests:
//   docs/aerodynamics.md (layouts), tests/cpp/test_aerodynamics.cpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "params.hpp"
#include "state.hpp"

namespace quadcopter {

/// Spin direction of each rotor of the default layout about +z_B: +1 counter-clockwise seen from
/// above, -1 clockwise (Params::spin holds the layout's own).
inline constexpr int kRotorSpin[4] = {-1, +1, -1, +1};

/// The layout presets.
enum class RotorLayout { plus, x };

/// Sets the rotor positions (arm lengths) and spins of a preset; l, the arm length, is kept.
template <class Scalar>
void set_layout(Params<Scalar>& p, RotorLayout layout) noexcept {
  const double h = layout == RotorLayout::plus ? 1.0 : 0.70710678118654752440;  // 1/sqrt(2)
  const double px[4] = {1, 0, -1, 0}, py[4] = {0, -1, 0, 1};
  const double xx[4] = {h, -h, -h, h}, xy[4] = {-h, -h, h, h};
  for (std::size_t i = 0; i < 4; ++i) {
    p.rx[i] = Scalar(layout == RotorLayout::plus ? px[i] : xx[i]);
    p.ry[i] = Scalar(layout == RotorLayout::plus ? py[i] : xy[i]);
    p.rz[i] = Scalar(0);
    p.spin[i] = Scalar(kRotorSpin[i]);
  }
}

/// "+" or "x" -> the preset; std::invalid_argument otherwise.
inline RotorLayout rotor_layout_from_string(const std::string& name) {
  if (name == "+" || name == "plus") return RotorLayout::plus;
  if (name == "x" || name == "X") return RotorLayout::x;
  throw std::invalid_argument("unknown rotor layout '" + name + "': the presets are \"+\" and \"x\"");
}

/// Hub position of rotor i (0..3) in the body frame [m]: l (rx_i, ry_i, rz_i).
template <class Scalar>
Vector3<Scalar> rotor_position(const Params<Scalar>& p, int i) noexcept {
  const auto j = static_cast<std::size_t>(i);
  return Vector3<Scalar>(p.l * p.rx[j], p.l * p.ry[j], p.l * p.rz[j]);
}

/// Total thrust along +z_B [N] and body torques tau_B [N m].
template <class Scalar>
struct Wrench {
  Scalar thrust;
  Vector3<Scalar> tau_B;  // (tau_phi, tau_theta, tau_psi), body frame
};

/// The mixer M with [T, tau_phi, tau_theta, tau_psi]^T = M (w1^2, w2^2, w3^2, w4^2)^T, eq. (7)-(8)
/// for the layout: column i is (k, l k ry_i, -l k rx_i, -b s_i).
template <class Scalar>
Eigen::Matrix<Scalar, 4, 4> mixer_matrix(const Params<Scalar>& p) {
  const Scalar lk = p.l * p.k;
  Eigen::Matrix<Scalar, 4, 4> M;
  for (int i = 0; i < 4; ++i) {
    const auto j = static_cast<std::size_t>(i);
    M(0, i) = p.k;
    M(1, i) = lk * p.ry[j];
    M(2, i) = -lk * p.rx[j];
    M(3, i) = -p.b * p.spin[j];
  }
  return M;
}

/// Rotor speeds -> thrust and torques, eq. (6)-(8) for the layout (rotor inertia term I_M w_dot
/// omitted, as in the paper).
/// The same law on the squared speeds, with the thrust of rotor i from t_i (k t_i along z_B at hub
/// i) and its drag torque from q_i (b q_i): rotor_wrench passes w_i^2 for both; ground effect
/// (models/ground.hpp) passes gain_i w_i^2 for the thrust.
template <class Scalar>
QUADCOPTER_ALWAYS_INLINE Wrench<Scalar> rotor_wrench_of_squares(const Params<Scalar>& p, const Scalar (&t)[4], const Scalar (&q)[4]) noexcept {
  const auto& rx = p.rx;
  const auto& ry = p.ry;
  const auto& s = p.spin;
  Wrench<Scalar> out;
  out.thrust = p.k * (t[0] + t[1] + t[2] + t[3]);
  const Scalar lk = p.l * p.k;
  out.tau_B = Vector3<Scalar>(lk * (ry[0] * t[0] + ry[1] * t[1] + ry[2] * t[2] + ry[3] * t[3]),
                              -lk * (rx[0] * t[0] + rx[1] * t[1] + rx[2] * t[2] + rx[3] * t[3]),
                              -p.b * (s[0] * q[0] + s[1] * q[1] + s[2] * q[2] + s[3] * q[3]));
  return out;
}
template <class Scalar, class Derived>
QUADCOPTER_ALWAYS_INLINE Wrench<Scalar> rotor_wrench(const Params<Scalar>& p, const Eigen::MatrixBase<Derived>& omega) noexcept {
  const Scalar w2[4] = {omega[0] * omega[0], omega[1] * omega[1], omega[2] * omega[2], omega[3] * omega[3]};
  return rotor_wrench_of_squares(p, w2, w2);
}

/// Net rotor angular momentum about +z_B divided by I_M: sum_i s_i w_i (= -(w1 - w2 + w3 - w4) for
/// the default spins; Luukkonen's w_Gamma = w1 - w2 + w3 - w4 of eq. 11 is its negative).
template <class Scalar, class Derived>
QUADCOPTER_ALWAYS_INLINE Scalar rotor_spin_sum(const Params<Scalar>& p, const Eigen::MatrixBase<Derived>& omega) noexcept {
  return p.spin[0] * omega[0] + p.spin[1] * omega[1] + p.spin[2] * omega[2] + p.spin[3] * omega[3];
}

/// M^{-1}: column j is the squared rotor speeds per unit of thrust (j = 0) or of torque j.
/// Closed form (cofactors), so it also runs on AutoDiff scalars and the batch engine's lanes.
template <class Scalar>
Eigen::Matrix<Scalar, 4, 4> mixer_inverse(const Params<Scalar>& p) noexcept {
  return mixer_matrix(p).inverse();
}

/// Inverse map, eq. (24) generalised (the corrected yaw sign for the default layout): squared
/// rotor speeds giving thrust T and torques tau_B exactly, M^{-1} (T, tau_B). Entries may be
/// negative when the request is infeasible. Params::validate guarantees M is invertible.
template <class Scalar, class Derived>
RotorSpeeds<Scalar> squared_rotor_speeds(const Params<Scalar>& p, const Scalar& thrust,
                                         const Eigen::MatrixBase<Derived>& tau_B) noexcept {
  Eigen::Matrix<Scalar, 4, 1> wrench;
  wrench << thrust, Scalar(tau_B[0]), Scalar(tau_B[1]), Scalar(tau_B[2]);
  return mixer_inverse(p) * wrench;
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
