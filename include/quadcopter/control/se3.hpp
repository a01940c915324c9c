#pragma once
// Geometric tracking control on SE(3): Lee, Leok & McClamroch (2010), "Geometric tracking control of
// a quadrotor UAV on SE(3)", CDC, the controller RotorPy and crazyflow fly. Written in this engine's
// frames: world W with z up, thrust along +z_B (the paper's e3 points down, so its signs of g and of
// the thrust flip), R = R_WB, w_B the body rates.
//
// Position mode (the paper's eq. 15-16, gains normalised by the mass and the inertia as RotorPy's
// SE3Control, so one set of gains suits vehicles of any size):
//   e_x = xi - xi_d,  e_v = v - v_d                                           [world]
//   F   = m (a_d + g e3 - K_x e_x - K_v e_v) + diag(Ax, Ay, Az) v              [N, world]
//   f   = F . R e3                                                            thrust [N]
//   b3_c = F / |F|,  b2_c = b3_c x b1_d / |b3_c x b1_d|,  b1_d = (cos psi_d, sin psi_d, 0)
//   R_c = [b2_c x b3_c, b2_c, b3_c]
// Attitude (both modes; eq. 10-11 and 16):
//   e_R = 1/2 vee(R_c^T R - R^T R_c),   e_w = w_B - R^T R_c w_c               [body]
//   M   = J (-K_R e_R - K_w e_w) + w_B x J w_B - J (hat(w_B) R^T R_c w_c - R^T R_c w_c_dot)
// then rotor speeds by the best-feasible allocation (allocation.hpp). The drag term is this engine's
// addition: it cancels the model's linear drag (Luukkonen eq. 21; zero when Ax = Ay = Az = 0). The
// rotors' gyroscopic torque is not compensated (it needs the speeds being solved for).
//
// The feed-forward w_c, w_c_dot (desired-frame rates, R_c^T R_c_dot = hat(w_c)) are those of the
// reference alone, R_ff(t) built as R_c from F_ff = m (a_d + g e3) + diag(A) v_d: exact time
// derivatives of it from the reference's jerk, snap and yaw derivatives (reference_attitude below). With zero tracking error
// R_c = R_ff, so a drone on its reference stays there; the paper differentiates R_c with the
// feedback terms included, which needs the acceleration error: the difference vanishes on the
// reference and the feedback absorbs it elsewhere (documented in docs/motors-and-se3.md, tested).
//
// se3_attitude_torques and se3_position_command are the ONE copy of the law, templated on the
// scalar (double, float, AutoDiff for du/dx): Se3Controller evaluates them.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "../models/rigid_body.hpp"
#include "../params.hpp"
#include "../scalar.hpp"
#include "../state.hpp"
#include "../quaternion.hpp"
#include "../rotation.hpp"
#include "allocation.hpp"
#include "controller.hpp"
#include "jounce.hpp"

namespace quadcopter {

/// Gains of the SE(3) controller, normalised: K_x, K_v [1/s^2, 1/s] per world axis, K_R, K_w
/// [1/s^2, 1/s] per body axis. Defaults: RotorPy's SE3Control (rotorpy 3.0), for its Hummingbird.
struct Se3Gains {
  Vector3<double> k_x = Vector3<double>(6.5, 6.5, 15.0);
  Vector3<double> k_v = Vector3<double>(4.0, 4.0, 9.0);
  Vector3<double> k_R = Vector3<double>::Constant(544.0);
  Vector3<double> k_w = Vector3<double>::Constant(46.64);

  /// Throws std::invalid_argument unless every gain is finite and > 0.
  void validate() const {
    auto check = [](const Vector3<double>& g, const char* name) {
      if (!(g.allFinite() && g.minCoeff() > 0.0))
        throw std::invalid_argument(std::string("Se3Gains: ") + name + " must be finite and > 0 (each axis)");
    };
    check(k_x, "k_x"), check(k_v, "k_v"), check(k_R, "k_R"), check(k_w, "k_w");
  }
};

/// What the attitude loop tracks: R_c (world <- desired body), the thrust f [N] and the desired
/// frame's rates w_c [rad/s] and accelerations w_c_dot [rad/s^2], expressed in the desired frame.
template <class Scalar>
struct AttitudeCommand {
  Matrix3<Scalar> R_c = Matrix3<Scalar>::Identity();
  Scalar thrust = Scalar(0);
  Vector3<double> w_c = Vector3<double>::Zero();
  Vector3<double> w_c_dot = Vector3<double>::Zero();
};

/// vee of a skew-symmetric matrix: vee(hat(w)) = w.
template <class Scalar>
Vector3<Scalar> vee(const Matrix3<Scalar>& S) noexcept {
  return Vector3<Scalar>(S(2, 1), S(0, 2), S(1, 0));
}
/// hat(w) v = w x v.
template <class Scalar>
Matrix3<Scalar> hat(const Vector3<Scalar>& w) noexcept {
  Matrix3<Scalar> S;
  S << Scalar(0), -w[2], w[1], w[2], Scalar(0), -w[0], -w[1], w[0], Scalar(0);
  return S;
}

namespace detail {

/// A world vector and its first two time derivatives.
struct VecJet {
  Vector3<double> v = Vector3<double>::Zero(), d = Vector3<double>::Zero(), dd = Vector3<double>::Zero();
};
inline VecJet cross(const VecJet& a, const VecJet& b) noexcept {
  return {a.v.cross(b.v), a.d.cross(b.v) + a.v.cross(b.d), a.dd.cross(b.v) + 2.0 * a.d.cross(b.d) + a.v.cross(b.dd)};
}
/// u = a / |a| and its derivatives: u n = a with n = |a|, n_dot = u . a_dot, n_ddot = u_dot . a_dot + u . a_ddot.
inline VecJet normalized(const VecJet& a) noexcept {
  const double n = a.v.norm();
  VecJet u;
  u.v = a.v / n;
  const double nd = u.v.dot(a.d);
  u.d = (a.d - u.v * nd) / n;
  const double ndd = u.d.dot(a.d) + u.v.dot(a.dd);
  u.dd = (a.dd - 2.0 * u.d * nd - u.v * ndd) / n;
  return u;
}

/// b3 = F / |F| -> R = [b2 x b3, b2, b3] with b2 = b3 x b1_d / |.|, for any scalar; the branch
/// where F vanishes or b3 is parallel to b1_d (the heading is undefined) keeps `fallback_b3` /
/// rotates b1_d by 90 deg about z, so the command stays finite.
template <class Scalar>
Matrix3<Scalar> frame_from_thrust_direction(const Vector3<Scalar>& F, const Vector3<Scalar>& fallback_b3,
                                            const Scalar& psi) noexcept {
  using std::cos, std::sin, std::sqrt;
  const Scalar nF = sqrt(F.squaredNorm());
  const Vector3<Scalar> b3 = value_of(nF) > 1e-9 ? Vector3<Scalar>(F / nF) : fallback_b3;
  Vector3<Scalar> b1d(cos(psi), sin(psi), Scalar(0));
  Vector3<Scalar> b2 = b3.cross(b1d);
  Scalar n2 = sqrt(b2.squaredNorm());
  if (!(value_of(n2) > 1e-9)) {  // thrust horizontal along the heading: use the heading's normal
    b1d = Vector3<Scalar>(-sin(psi), cos(psi), Scalar(0));
    b2 = b3.cross(b1d);
    n2 = sqrt(b2.squaredNorm());
  }
  b2 /= n2;
  Matrix3<Scalar> R;
  R.col(0) = b2.cross(b3);
  R.col(1) = b2;
  R.col(2) = b3;
  return R;
}

}  // namespace detail

/// The reference's own attitude R_ff (R_c of F_ff = m (a_d + g e3) + diag(A) v_d and yaw psi_d) and its exact
/// desired-frame rates and accelerations: hat(w) = R^T R_dot, hat(w_dot) = R^T R_ddot - hat(w)^2.
/// Needs a nonzero F_ff (not free fall) and b3 not parallel to the heading.
inline AttitudeCommand<double> reference_attitude(const Params<double>& p, const FlatOutput& ref) {
  // F_ff = m (a_d + g e3) + A (v_d - wind): the force that flies the reference exactly, drag included.
  const Vector3<double> A(p.Ax, p.Ay, p.Az);
  detail::VecJet F;
  F.v = p.m * (ref.acc + Vector3<double>(0, 0, p.g)) + linear_drag_W(p, ref.vel);
  F.d = p.m * ref.jerk + A.cwiseProduct(ref.acc);
  F.dd = p.m * ref.snap + A.cwiseProduct(ref.jerk);
  AttitudeCommand<double> out;
  out.thrust = F.v.norm();
  if (!(out.thrust > 1e-9)) {  // free fall: no attitude is implied; hold the heading level
    out.R_c = detail::frame_from_thrust_direction<double>(Vector3<double>::UnitZ(), Vector3<double>::UnitZ(), ref.psi);
    return out;
  }
  const double c = std::cos(ref.psi), s = std::sin(ref.psi);
  detail::VecJet b1d;
  b1d.v = Vector3<double>(c, s, 0);
  b1d.d = ref.psi_dot * Vector3<double>(-s, c, 0);
  b1d.dd = ref.psi_ddot * Vector3<double>(-s, c, 0) - ref.psi_dot * ref.psi_dot * Vector3<double>(c, s, 0);
  const detail::VecJet b3 = detail::normalized(F);
  const detail::VecJet b2 = detail::normalized(detail::cross(b3, b1d));
  const detail::VecJet b1 = detail::cross(b2, b3);
  Matrix3<double> R, Rd, Rdd;
  R << b1.v, b2.v, b3.v;
  Rd << b1.d, b2.d, b3.d;
  Rdd << b1.dd, b2.dd, b3.dd;
  out.R_c = R;
  const Matrix3<double> W = R.transpose() * Rd;
  out.w_c = vee<double>(W);
  out.w_c_dot = vee<double>(Matrix3<double>(R.transpose() * Rdd - W * W));
  return out;
}

/// Body torques [N m] that make R = R_WB at body rates w_B track the command (eq. 16).
template <class Scalar>
Vector3<Scalar> se3_attitude_torques(const Params<Scalar>& p, const Se3Gains& k, const Matrix3<Scalar>& R,
                                     const Vector3<Scalar>& w_B, const AttitudeCommand<Scalar>& cmd) noexcept {
  const Matrix3<Scalar> RtRc = R.transpose() * cmd.R_c;
  const Vector3<Scalar> e_R = Scalar(0.5) * vee<Scalar>(Matrix3<Scalar>(RtRc.transpose() - RtRc));
  const Vector3<Scalar> w_ref = RtRc * cmd.w_c.template cast<Scalar>();  // w_c in the body frame
  const Vector3<Scalar> e_w = w_B - w_ref;
  const Matrix3<Scalar> J = inertia_tensor(p);  // the full tensor (diagonal in the papers)
  const Vector3<Scalar> acc = -k.k_R.template cast<Scalar>().cwiseProduct(e_R) -
                              k.k_w.template cast<Scalar>().cwiseProduct(e_w) -
                              (w_B.cross(w_ref) - RtRc * cmd.w_c_dot.template cast<Scalar>());
  return J * acc + w_B.cross(Vector3<Scalar>(J * w_B));
}

/// Position mode: thrust and R_c from the position and velocity errors against `ref`, with the
/// feed-forward rates of the reference's own attitude (`ff` = reference_attitude(p, ref)).
template <class Scalar>
AttitudeCommand<Scalar> se3_position_command(const Params<Scalar>& p, const Se3Gains& k, const FlatOutput& ref,
                                             const AttitudeCommand<double>& ff, const Vector3<Scalar>& xi,
                                             const Vector3<Scalar>& v, const Matrix3<Scalar>& R) noexcept {
  const Vector3<Scalar> e_x = xi - ref.pos.template cast<Scalar>();
  const Vector3<Scalar> e_v = v - ref.vel.template cast<Scalar>();
  const Vector3<Scalar> a = ref.acc.template cast<Scalar>() + Vector3<Scalar>(Scalar(0), Scalar(0), p.g) -
                            k.k_x.template cast<Scalar>().cwiseProduct(e_x) -
                            k.k_v.template cast<Scalar>().cwiseProduct(e_v);
  // + the model's linear drag (eq. 21) on the actual airspeed, cancelled exactly (0 without drag).
  const Vector3<Scalar> F = p.m * a + linear_drag_W(p, v);
  AttitudeCommand<Scalar> cmd;
  cmd.thrust = F.dot(R.col(2));
  cmd.R_c = detail::frame_from_thrust_direction<Scalar>(F, R.col(2), Scalar(ref.psi));
  cmd.w_c = ff.w_c;
  cmd.w_c_dot = ff.w_c_dot;
  return cmd;
}

/// Thrust and torques of the SE(3) law at (xi, v, R, w_B) against the reference.
template <class Scalar>
ThrustTorques<Scalar> se3_law(const Params<Scalar>& p, const Se3Gains& k, const FlatOutput& ref,
                              const AttitudeCommand<double>& ff, const Vector3<Scalar>& xi, const Vector3<Scalar>& v,
                              const Matrix3<Scalar>& R, const Vector3<Scalar>& w_B) noexcept {
  const AttitudeCommand<Scalar> cmd = se3_position_command(p, k, ref, ff, xi, v, R);
  return {cmd.thrust, se3_attitude_torques(p, k, R, w_B, cmd)};
}

/// A reference for the position mode: the flat output (position and its first four derivatives,
/// yaw and its first two) at time t. Virtual so that Python subclasses and the library's references
/// share one controller type. Each evaluation of the controller calls attitude(t) and, in the
/// position mode (attitude returned false), at(t) once.
class FlatReference {
 public:
  virtual ~FlatReference() = default;
  virtual FlatOutput at(double t) const = 0;
  /// Attitude mode: true and `cmd` (R_c, thrust, w_c, w_c_dot) when the reference commands the
  /// attitude itself at t (a flip), replacing the position loop; false (the default) otherwise.
  virtual bool attitude(double /*t*/, AttitudeCommand<double>& /*cmd*/) const { return false; }
  /// Times [s] where the reference is not smooth (switches between the modes); none by default.
  /// Se3Controller::stop_times passes them to the solver.
  virtual std::vector<double> breakpoints() const { return {}; }
};

/// Hold a position and a yaw [m, rad]: every derivative zero.
class HoverReference final : public FlatReference {
 public:
  explicit HoverReference(const Vector3<double>& position = Vector3<double>::Zero(), double yaw = 0.0) {
    if (!position.allFinite() || !std::isfinite(yaw))
      throw std::invalid_argument("HoverReference: position and yaw must be finite");
    ref_.pos = position;
    ref_.psi = yaw;
  }
  FlatOutput at(double) const override { return ref_; }

 private:
  FlatOutput ref_;
};

/// A figure-eight (Lissajous 1:2 lemniscate) at constant yaw, differentially flat and smooth:
///   x = c_x + a sin(w t),  y = c_y + (b / 2) sin(2 w t),  z = c_z,   w = 2 pi / period
/// with its derivatives in closed form up to the snap.
class LemniscateReference final : public FlatReference {
 public:
  LemniscateReference(const Vector3<double>& center, double a, double b, double period, double yaw = 0.0)
      : c_(center), a_(a), b_(b), w_(2.0 * M_PI / period), yaw_(yaw) {
    if (!center.allFinite() || !std::isfinite(a) || !std::isfinite(b) || !std::isfinite(yaw) ||
        !(std::isfinite(period) && period > 0.0))
      throw std::invalid_argument("LemniscateReference: need a finite center, a, b and yaw and a period > 0");
  }
  FlatOutput at(double t) const override {
    const double s1 = std::sin(w_ * t), c1 = std::cos(w_ * t), s2 = std::sin(2 * w_ * t), c2 = std::cos(2 * w_ * t);
    const double w = w_, w2 = 2 * w_, hb = 0.5 * b_;
    FlatOutput r;
    r.pos = c_ + Vector3<double>(a_ * s1, hb * s2, 0);
    r.vel = Vector3<double>(a_ * w * c1, hb * w2 * c2, 0);
    r.acc = Vector3<double>(-a_ * w * w * s1, -hb * w2 * w2 * s2, 0);
    r.jerk = Vector3<double>(-a_ * w * w * w * c1, -hb * w2 * w2 * w2 * c2, 0);
    r.snap = Vector3<double>(a_ * w * w * w * w * s1, hb * w2 * w2 * w2 * w2 * s2, 0);
    r.psi = yaw_;
    return r;
  }
  double period() const noexcept { return 2.0 * M_PI / w_; }

 private:
  Vector3<double> c_;
  double a_, b_, w_, yaw_;
};

/// A flip: hold `position` (yaw `yaw`), and over [t_start, t_start + duration] turn a full 360 deg
/// about the body axis `axis` (unit, body frame) in attitude mode, at thrust `thrust` [N]:
///   R_c(t) = Rz(yaw) Rot(axis, phi(s)),  phi = 2 pi (10 s^3 - 15 s^4 + 6 s^5),  s = (t - t_start) / duration
/// (rest to rest: phi_dot and phi_ddot vanish at both ends), w_c = phi_dot axis, w_c_dot = phi_ddot axis.
/// Then the position loop brings the drone back to `position`. The command jumps at both ends (the
/// flip's thrust against the position loop's): the attitude mode holds on [t_start, t_end), so that
/// a solver restarted at either end sees the command that follows it. About y_B it goes through
/// theta = 90 deg, where ZYX Euler angles are singular: a quaternion-attitude maneuver.
class FlipReference final : public FlatReference {
 public:
  FlipReference(const Vector3<double>& position, double t_start, double duration, double thrust,
                const Vector3<double>& axis = Vector3<double>::UnitY(), double yaw = 0.0)
      : hold_(position, yaw), t0_(t_start), T_(duration), thrust_(thrust), axis_(axis.normalized()), yaw_(yaw) {
    if (!std::isfinite(t_start) || !(std::isfinite(duration) && duration > 0.0) ||
        !(std::isfinite(thrust) && thrust >= 0.0) || !axis.allFinite() || !(axis.norm() > 0.0))
      throw std::invalid_argument(
          "FlipReference: need a finite t_start, duration > 0, thrust >= 0 and a nonzero finite axis");
  }
  FlatOutput at(double t) const override { return hold_.at(t); }
  bool attitude(double t, AttitudeCommand<double>& cmd) const override {
    const double s = (t - t0_) / T_;
    if (!(s >= 0.0 && s < 1.0)) return false;
    const double k = 2.0 * M_PI;
    const double phi = k * s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
    const double phi_d = k * 30.0 * s * s * (1.0 - s) * (1.0 - s) / T_;
    const double phi_dd = k * 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (T_ * T_);
    cmd.R_c = Eigen::AngleAxisd(yaw_, Vector3<double>::UnitZ()).toRotationMatrix() *
              Eigen::AngleAxisd(phi, axis_).toRotationMatrix();
    cmd.thrust = thrust_;
    cmd.w_c = phi_d * axis_;
    cmd.w_c_dot = phi_dd * axis_;
    return true;
  }
  double t_start() const noexcept { return t0_; }
  double duration() const noexcept { return T_; }
  std::vector<double> breakpoints() const override { return {t0_, t0_ + T_}; }

 private:
  HoverReference hold_;
  double t0_, T_, thrust_;
  Vector3<double> axis_;
  double yaw_;
};

/// R_WB of a state: ZYX Euler angles for the 12-state layout (state.hpp), the unit quaternion for
/// the 13-state one (NewtonEulerQuaternion: x y z vx vy vz qw qx qy qz p q r). Both layouts start
/// with position and velocity and end with the body rates.
template <class Derived>
Matrix3<typename Derived::Scalar> attitude_of(const Eigen::MatrixBase<Derived>& x) noexcept {
  static_assert(Derived::RowsAtCompileTime == kStateSize || Derived::RowsAtCompileTime == 13,
                "attitude_of: a 12-state (Euler-angle) or 13-state (quaternion) state");
  if constexpr (Derived::RowsAtCompileTime == kStateSize) return rotation_WB(x.template segment<3>(idx::euler));
  else return quaternion_rotation_WB(x.template segment<4>(6));
}

/// The SE(3) tracking controller (see the file comment): a pure function of (t, x), so it may run
/// continuously inside any integrator.
class Se3Controller final : public Controller {
 public:
  Se3Controller(const Params<double>& p, std::shared_ptr<const FlatReference> reference, const Se3Gains& gains = {})
      : p_(p), k_(gains), ref_(std::move(reference)) {
    p_.validate();
    k_.validate();
    if (!ref_) throw std::invalid_argument("Se3Controller: the reference is null");
  }

  /// Thrust and torques at (t, x) before the allocation; x is any state attitude_of understands.
  template <class X>
  ThrustTorques<typename X::Scalar> law(double t, const X& x) const {
    return law_with(p_.template cast<typename X::Scalar>(), t, x);
  }
  /// The rotor speeds: the law, then the best-feasible allocation.
  template <class X>
  RotorSpeeds<typename X::Scalar> rotor_speeds(double t, const X& x) const {
    using S = typename X::Scalar;
    const Params<S> p = p_.template cast<S>();  // once per evaluation, for the law and the allocation
    const ThrustTorques<S> tt = law_with(p, t, x);
    return allocate_speeds(p, tt.thrust, tt.tau_B).omega;
  }
  Input compute(double t, const State& x) override { return rotor_speeds(t, x); }
  /// Also callable on a quaternion-attitude state (NewtonEulerQuaternion) by simulate().
  using Controller::operator();
  Input operator()(double t, const QuaternionState& x) { return rotor_speeds(t, x); }
  bool accepts_quaternion_state() const override { return true; }
  std::vector<double> stop_times() const override { return ref_->breakpoints(); }
  Input compute_quaternion(double t, const QuaternionState& x) override { return rotor_speeds(t, x); }

  const Params<double>& params() const noexcept { return p_; }
  const Se3Gains& gains() const noexcept { return k_; }
  const std::shared_ptr<const FlatReference>& reference() const noexcept { return ref_; }

 private:
  template <class S, class X>
  ThrustTorques<S> law_with(const Params<S>& p, double t, const X& x) const {
    AttitudeCommand<double> att;
    if (ref_->attitude(t, att)) {  // attitude mode: the reference's own R_c and thrust
      AttitudeCommand<S> cmd;
      cmd.R_c = att.R_c.template cast<S>();
      cmd.thrust = S(att.thrust);
      cmd.w_c = att.w_c;
      cmd.w_c_dot = att.w_c_dot;
      return {cmd.thrust, se3_attitude_torques<S>(p, k_, attitude_of(x), Vector3<S>(x.template tail<3>()), cmd)};
    }
    const FlatOutput r = ref_->at(t);
    const AttitudeCommand<double> ff = reference_attitude(p_, r);
    return se3_law<S>(p, k_, r, ff, x.template segment<3>(idx::position), x.template segment<3>(idx::velocity),
                      attitude_of(x), x.template tail<3>());
  }

  Params<double> p_;
  Se3Gains k_;
  std::shared_ptr<const FlatReference> ref_;
};

/// du/dx of the SE(3) controller: AutoDiff of the same law, for either state layout (12 or 13).
template <>
struct ControllerJacobian<Se3Controller> {
  static constexpr bool available = true;
  template <class X, class J>
  static bool eval(const Se3Controller& c, double t, const X& x, J& du_dx) {
    return detail::autodiff_input_jacobian([&](const auto& xa) { return c.rotor_speeds(t, xa); }, x, du_dx);
  }
};

}  // namespace quadcopter
