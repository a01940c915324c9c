#pragma once
// Newton-Euler quadrotor model with a unit-quaternion attitude: the motion of NewtonEuler
// (the same rotor wrench, drag, gravity, Euler's equation with the gyroscopic term: rigid_body.hpp)
// without the ZYX singularity. State (13):
//   x = [ xi_W (3) | v_W (3) | q = (qw, qx, qy, qz) (4) | w_B (3) ]
// q is a unit Hamilton quaternion, scalar first, with v_W = R_WB(q) v_B (quaternion.hpp).
//   xi_dot = v_W
//   v_W_dot = -g e3 + (T/m) R_WB(q) e3 - (1/m) diag(Ax, Ay, Az) (v_W - wind_W) + R_WB f_aero / m
//   q_dot = 1/2 q (x) (0, w_B) + k_n (1 - |q|^2) q                          (docs/quaternion.md)
//   I w_B_dot = tau_B + tau_aero - w_B x (I w_B) - w_B x h_B                eq. (11), E2
// with the layout, full inertia tensor, wind and aerodynamics of NewtonEuler (aerodynamics.hpp).
// The second term of q_dot is zero on the unit sphere and makes it attracting off it
// (d/dt (1 - |q|^2) = -2 k_n |q|^2 (1 - |q|^2)): the stabilisation the CVODE methods rely on, as
// they own their state between restarts. R_WB(q) is evaluated in its homogeneous form over |q|^2,
// so the forces see the attitude q / |q| even before a projection (normalize_state). Everything but
// the attitude is the skeleton it shares with NewtonEuler (rigid_body_model.hpp).
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../params.hpp"
#include "../quaternion.hpp"
#include "../rotors.hpp"
#include "../scalar.hpp"
#include "../state.hpp"
#include "aerodynamics.hpp"
#include "ground.hpp"
#include "rigid_body.hpp"
#include "rigid_body_model.hpp"

namespace quadcopter {

/// Index of every component of the quaternion model's state: x[qidx::qw].
namespace qidx {
inline constexpr int x = 0, y = 1, z = 2;
inline constexpr int vx = 3, vy = 4, vz = 5;
inline constexpr int qw = 6, qx = 7, qy = 8, qz = 9;
inline constexpr int p = 10, q = 11, r = 12;
inline constexpr int position = 0, velocity = 3, quaternion = 6, body_rates = 10;
}  // namespace qidx

inline constexpr int kQuaternionStateSize = 13;

template <class Scalar>
using QuaternionStateVector = Eigen::Matrix<Scalar, kQuaternionStateSize, 1>;

/// The attitude policy of NewtonEulerQuaternion (rigid_body_model.hpp): the quaternion q at
/// qidx::quaternion and |q|^2, read once per evaluation. R_WB(q) is evaluated in its homogeneous
/// form over |q|^2, so the forces see the attitude q / |q| even before a projection.
template <class Scalar_>
struct QuaternionAttitude {
  using Scalar = Scalar_;
  using State = QuaternionStateVector<Scalar>;
  static constexpr int kSize = 4;
  static constexpr std::array<const char*, kQuaternionStateSize> kStateNames = {
      "x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "p", "q", "r"};
  static_assert(qidx::quaternion == 6 && qidx::body_rates == 10, "QuaternionAttitude: the skeleton's layout");
  /// k_n [1/s] of the norm-stabilising term: |q|^2 - 1 decays at rate 2 k_n. Small against
  /// 1/h for any usable step (no stiffness, RK4 stable for h < 1.39 s) and large enough that
  /// CVODE's own state stays within 100 rtol of |q| = 1 over a 100 s tumble
  /// (tests/cpp/test_quaternion_cvode.cpp; measured values in docs/quaternion.md).
  static constexpr double kNormGain = 1.0;

  Scalar qw, qx, qy, qz, n2;  // q and |q|^2

  template <class DX>
  explicit QuaternionAttitude(const Eigen::MatrixBase<DX>& x) noexcept
      : qw(x[qidx::qw]), qx(x[qidx::qx]), qy(x[qidx::qy]), qz(x[qidx::qz]), n2(qw * qw + qx * qx + qy * qy + qz * qz) {}

  /// Thrust direction z_B^W = R_WB(q) e3 (third column, homogeneous form over |q|^2).
  Triple<Scalar> z_B_W() const noexcept {
    const Scalar inv = Scalar(1) / n2;
    const Scalar zx = Scalar(2) * (qx * qz + qw * qy) * inv, zy = Scalar(2) * (qy * qz - qw * qx) * inv;
    return {zx, zy, (qw * qw - qx * qx - qy * qy + qz * qz) * inv};
  }
  Matrix3<Scalar> R_WB() const noexcept { return quaternion_rotation_WB(Quaternion<Scalar>(qw, qx, qy, qz)); }

  /// q_dot = 1/2 q (x) (0, w_B) (body rates: right multiplication) + k_n (1 - |q|^2) q.
  std::array<Scalar, kSize> rates(const Scalar& p, const Scalar& q, const Scalar& r) const noexcept {
    const Scalar kn = Scalar(kNormGain) * (Scalar(1) - n2), h(0.5);
    return {h * (-qx * p - qy * q - qz * r) + kn * qw, h * (qw * p + qy * r - qz * q) + kn * qx,
            h * (qw * q + qz * p - qx * r) + kn * qy, h * (qw * r + qx * q - qy * p) + kn * qz};
  }

  /// The third row of R_WB(q) (homogeneous form): the world z components of x_B, y_B, z_B.
  template <class DX>
  static Triple<Scalar> z_W_B(const Eigen::MatrixBase<DX>& x) noexcept {
    const Scalar w = x[qidx::qw], a = x[qidx::qx], b = x[qidx::qy], c = x[qidx::qz];  // q = (w, a, b, c)
    const Scalar two = Scalar(2) / (w * w + a * a + b * b + c * c);
    return {two * (a * c - w * b), two * (b * c + w * a), Scalar(0.5) * two * (w * w - a * a - b * b + c * c)};
  }
  /// (cos(psi/2), 0, 0, sin(psi/2)): a rotation by psi about z_W.
  static void set_level(State& x, const Scalar& psi) noexcept {
    using std::cos;
    using std::sin;
    x[qidx::qw] = cos(psi / Scalar(2));
    x[qidx::qz] = sin(psi / Scalar(2));
  }
};

template <class Scalar_>
class NewtonEulerQuaternion : public RigidBodyModel<NewtonEulerQuaternion<Scalar_>, QuaternionAttitude<Scalar_>> {
  using Skeleton = RigidBodyModel<NewtonEulerQuaternion<Scalar_>, QuaternionAttitude<Scalar_>>;

 public:
  using typename Skeleton::State;
  using Skeleton::kStateNames;
  using Skeleton::kStates;
  /// k_n [1/s] of the norm-stabilising term (QuaternionAttitude::kNormGain).
  static constexpr double kNormGain = QuaternionAttitude<Scalar_>::kNormGain;
  /// Largest | |q| - 1 | validate_state accepts (a quaternion typed to 7 digits passes).
  static constexpr double kNormTolerance = 1e-6;

  /// Validates the parameters (std::invalid_argument on a non-physical value).
  explicit NewtonEulerQuaternion(const Params<Scalar_>& params = Params<Scalar_>{}) : Skeleton(params) {}

  /// Throws std::invalid_argument for a non-finite state or a quaternion whose norm differs from 1
  /// by more than kNormTolerance (the zero quaternion included); the message says which.
  void validate_state(const State& x) const { check_state_vector(x); }
  /// The same check without a model (the conversions' bindings use it).
  static void check_state_vector(const State& x) {
    for (int i = 0; i < kStates; ++i)
      if (!std::isfinite(static_cast<double>(value_of(x[i])))) {
        std::ostringstream os;
        os << "state component " << kStateNames[static_cast<std::size_t>(i)] << " = "
           << static_cast<double>(value_of(x[i])) << " is not finite";
        throw std::invalid_argument(os.str());
      }
    double n2 = 0.0;
    for (int i = qidx::qw; i <= qidx::qz; ++i) n2 += static_cast<double>(value_of(x[i])) * static_cast<double>(value_of(x[i]));
    const double n = std::sqrt(n2);
    if (!(std::abs(n - 1.0) <= kNormTolerance)) {
      std::ostringstream os;
      os.precision(17);
      os << "the attitude quaternion (qw, qx, qy, qz) = (" << static_cast<double>(value_of(x[qidx::qw])) << ", "
         << static_cast<double>(value_of(x[qidx::qx])) << ", " << static_cast<double>(value_of(x[qidx::qy])) << ", "
         << static_cast<double>(value_of(x[qidx::qz])) << ") has norm " << n << (n == 0.0 ? " (no attitude)" : "")
         << "; it must be a unit quaternion (| |q| - 1 | <= " << kNormTolerance << "): divide it by its norm";
      throw std::invalid_argument(os.str());
    }
  }

  /// Projects the quaternion onto the unit sphere, q <- q / |q| (a zero or non-finite q is left
  /// as it is: check_state stops a run on a non-finite state). Branch-free (if_less), so that on
  /// the batch lanes every drone decides for itself.
  void normalize_state(State& x) const noexcept {
    using std::sqrt;
    const Scalar_ n = sqrt(x.template segment<4>(qidx::quaternion).squaredNorm());
    const Scalar_ one(1), inf(std::numeric_limits<double>::infinity());
    x.template segment<4>(qidx::quaternion) /= if_less(Scalar_(0), n, if_less(n, inf, n, one), one);
  }
};

/// NewtonEuler's state (ZYX Euler angles) -> NewtonEulerQuaternion's: the same position, velocity
/// and body rates, q = euler_to_quaternion(eta) (same R_WB).
template <class Derived>
QuaternionStateVector<typename Derived::Scalar> euler_to_quaternion_state(const Eigen::MatrixBase<Derived>& x12) noexcept {
  using S = typename Derived::Scalar;
  QuaternionStateVector<S> x;
  x.template segment<6>(0) = x12.template segment<6>(0);
  x.template segment<4>(qidx::quaternion) = euler_to_quaternion(Vector3<S>(x12.template segment<3>(idx::euler)));
  x.template segment<3>(qidx::body_rates) = x12.template segment<3>(idx::body_rates);
  return x;
}

/// NewtonEulerQuaternion's state -> NewtonEuler's: eta = quaternion_to_euler(q) (any non-zero q;
/// q and -q give the same state). At theta = +-90 deg the result is on NewtonEuler's singularity.
template <class Derived>
StateVector<typename Derived::Scalar> quaternion_to_euler_state(const Eigen::MatrixBase<Derived>& x13) noexcept {
  using S = typename Derived::Scalar;
  StateVector<S> x;
  x.template segment<6>(0) = x13.template segment<6>(0);
  x.template segment<3>(idx::euler) = quaternion_to_euler(Quaternion<S>(x13.template segment<4>(qidx::quaternion)));
  x.template segment<3>(idx::body_rates) = x13.template segment<3>(qidx::body_rates);
  return x;
}

}  // namespace quadcopter
