#pragma once
// Heuristic trajectory generation, Luukkonen (2011) section 5.1, eq. (28): a jounce (snap) profile
// made of sine pieces, integrated in closed form to jerk, acceleration, velocity and position.
//
//   accelerate, t in [0, 4b]:  f(t) =  a sin(pi t / b)                 0  <= t <= b
//                                     -a sin(pi t / (2b) - pi/2)       b  <= t <= 3b   (erratum E9)
//                                      a sin(pi t / b - 3 pi)          3b <= t <= 4b
//   coast for c seconds:       f = 0 (constant velocity)
//   decelerate, the mirror image -f over the next 4b seconds; then at rest.
//
// The printed middle piece -a sin(pi t / b - pi) is a full sine period and leaves the jerk at
// 4ab/pi (docs/errata.md, E9); with the half sine the jerk and acceleration return to zero at 4b,
// and the mirror image brings the vehicle to rest at 8b + c. The displacement is linear in a, so a
// plan for a given distance scales a (JounceAxis::for_displacement).
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "../state.hpp"

namespace quadcopter {

/// Position and its first four time derivatives along one axis, and the same in 3-D.
struct AxisDerivatives {
  double pos = 0, vel = 0, acc = 0, jerk = 0, snap = 0;
};
struct FlatOutput {
  Vector3<double> pos = Vector3<double>::Zero(), vel = Vector3<double>::Zero(), acc = Vector3<double>::Zero(),
                  jerk = Vector3<double>::Zero(), snap = Vector3<double>::Zero();
  double psi = 0, psi_dot = 0, psi_ddot = 0;  ///< desired yaw [rad] and its derivatives
};

/// One axis of the eq. (28) plan: starts at rest at p0 at time t0, ends at rest at t0 + 8b + c.
class JounceAxis {
 public:
  JounceAxis() = default;  ///< no motion
  /// a [m/s^4]: jounce amplitude (its sign sets the direction); b [s]: quarter length of the
  /// accelerating part; c [s]: coasting time at constant velocity.
  JounceAxis(double a, double b, double c, double t0 = 0.0, double p0 = 0.0) : a_(a), b_(b), c_(c), t0_(t0), p0_(p0) {
    if (!std::isfinite(a) || !(std::isfinite(b) && b > 0.0) || !(std::isfinite(c) && c >= 0.0) || !std::isfinite(t0) ||
        !std::isfinite(p0))
      throw std::invalid_argument("JounceAxis: need finite a, b > 0, c >= 0, finite t0 and p0 (got a = " +
                                  std::to_string(a) + ", b = " + std::to_string(b) + ", c = " + std::to_string(c) + ")");
    // Values at the piece boundaries, so that at() integrates only within its own piece.
    AxisDerivatives s{p0_, 0, 0, 0, 0};
    for (int i = 0; i < kPieces; ++i) {
      start_[static_cast<std::size_t>(i)] = s;
      s = within(i, piece_length(i), s);
    }
    end_ = s;
  }

  /// The plan of the same shape (b, c) that moves by `distance` [m].
  static JounceAxis for_displacement(double distance, double b, double c, double t0 = 0.0, double p0 = 0.0) {
    const double unit = JounceAxis(1.0, b, c).displacement();
    return JounceAxis(distance / unit, b, c, t0, p0);
  }

  double a() const noexcept { return a_; }
  double b() const noexcept { return b_; }
  double c() const noexcept { return c_; }
  double t0() const noexcept { return t0_; }
  double duration() const noexcept { return 8.0 * b_ + c_; }
  double t_end() const noexcept { return t0_ + duration(); }
  /// Final position minus start position [m].
  double displacement() const noexcept { return end_.pos - p0_; }
  /// Speed of the coasting phase [m/s].
  double cruise_velocity() const noexcept { return start_[3].vel; }
  /// The piece boundaries t0, t0 + b, t0 + 3b, ..., t_end [s], where the snap's derivative jumps
  /// (the snap itself is continuous: every piece starts and ends at phase 0 or pi); none for an
  /// axis that does not move.
  std::vector<double> breakpoints() const {
    std::vector<double> out;
    if (a_ == 0.0) return out;
    double t = t0_;
    out.push_back(t);
    for (int i = 0; i < kPieces; ++i) out.push_back(t += piece_length(i));
    return out;
  }

  /// Position and derivatives at time t (before t0: at rest at p0; after the end: at rest).
  AxisDerivatives at(double t) const noexcept {
    const double tau = t - t0_;
    if (!(tau > 0.0)) return {p0_, 0, 0, 0, 0};
    double ts = 0.0;
    for (int i = 0; i < kPieces; ++i) {
      const double len = piece_length(i);
      if (tau <= ts + len) return within(i, tau - ts, start_[static_cast<std::size_t>(i)]);
      ts += len;
    }
    return end_;
  }

 private:
  static constexpr int kPieces = 7;  // 3 accelerating, coast, 3 decelerating
  static constexpr double kPi = 3.14159265358979323846;
  double piece_length(int i) const noexcept { return i == 3 ? c_ : (i % 4 == 1 ? 2.0 * b_ : b_); }
  /// Piece i is f = A sin(w tau) in its local time tau (every piece starts at phase 0).
  void piece(int i, double& A, double& w) const noexcept {
    if (i == 3) { A = 0.0; w = 1.0; return; }
    const double sign = i < 3 ? 1.0 : -1.0;  // the mirror image decelerates
    const int j = i % 4;                     // 0, 1, 2 within the part
    A = sign * (j == 1 ? -a_ : a_);
    w = j == 1 ? kPi / (2.0 * b_) : kPi / b_;
  }
  /// Exact integration of f = A sin(w tau) from the piece's start values s0 over tau.
  AxisDerivatives within(int i, double tau, const AxisDerivatives& s0) const noexcept {
    double A, w;
    piece(i, A, w);
    const double sn = std::sin(w * tau), cs = std::cos(w * tau);
    const double w2 = w * w, w3 = w2 * w, w4 = w3 * w;
    // k-fold integrals of sin(w tau) from 0.
    const double I1 = (1.0 - cs) / w;
    const double I2 = tau / w - sn / w2;
    const double I3 = tau * tau / (2.0 * w) - (1.0 - cs) / w3;
    const double I4 = tau * tau * tau / (6.0 * w) - tau / w3 + sn / w4;
    AxisDerivatives s;
    s.snap = A * sn;
    s.jerk = s0.jerk + A * I1;
    s.acc = s0.acc + s0.jerk * tau + A * I2;
    s.vel = s0.vel + s0.acc * tau + s0.jerk * tau * tau / 2.0 + A * I3;
    s.pos = s0.pos + s0.vel * tau + s0.acc * tau * tau / 2.0 + s0.jerk * tau * tau * tau / 6.0 + A * I4;
    return s;
  }

  double a_ = 0.0, b_ = 1.0, c_ = 0.0, t0_ = 0.0, p0_ = 0.0;
  std::array<AxisDerivatives, kPieces> start_{};
  AxisDerivatives end_{};
};

/// A 3-D plan: one JounceAxis per world axis (x, y, z) and a constant yaw.
class JounceTrajectory {
 public:
  JounceTrajectory() = default;
  JounceTrajectory(const std::array<JounceAxis, 3>& axes, const Vector3<double>& start, double psi = 0.0)
      : axes_(axes), start_(start), psi_(psi) {
    if (!start.allFinite() || !std::isfinite(psi)) throw std::invalid_argument("JounceTrajectory: start and psi must be finite");
  }
  /// Straight-line plan from `from` to `to` starting at t0: every axis the same shape (b, c), its
  /// own amplitude, so the vehicle moves along the segment and stops at `to` at t0 + 8b + c.
  static JounceTrajectory line(const Vector3<double>& from, const Vector3<double>& to, double b, double c,
                               double t0 = 0.0, double psi = 0.0) {
    std::array<JounceAxis, 3> ax;
    for (int i = 0; i < 3; ++i) ax[static_cast<std::size_t>(i)] = JounceAxis::for_displacement(to[i] - from[i], b, c, t0, 0.0);
    return JounceTrajectory(ax, from, psi);
  }

  FlatOutput at(double t) const noexcept {
    FlatOutput f;
    for (int i = 0; i < 3; ++i) {
      const AxisDerivatives s = axes_[static_cast<std::size_t>(i)].at(t);
      f.pos[i] = start_[i] + s.pos;
      f.vel[i] = s.vel;
      f.acc[i] = s.acc;
      f.jerk[i] = s.jerk;
      f.snap[i] = s.snap;
    }
    f.psi = psi_;
    return f;
  }
  double t_end() const noexcept {
    double t = 0.0;
    for (const auto& a : axes_) t = std::max(t, a.t_end());
    return t;
  }
  /// Every axis's piece boundaries, sorted, without repeats [s].
  std::vector<double> breakpoints() const {
    std::vector<double> out;
    for (const auto& a : axes_) {
      const std::vector<double> b = a.breakpoints();
      out.insert(out.end(), b.begin(), b.end());
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
  Vector3<double> final_position() const noexcept {
    Vector3<double> p = start_;
    for (int i = 0; i < 3; ++i) p[i] += axes_[static_cast<std::size_t>(i)].displacement();
    return p;
  }
  const std::array<JounceAxis, 3>& axes() const noexcept { return axes_; }
  const Vector3<double>& start() const noexcept { return start_; }
  double psi() const noexcept { return psi_; }

 private:
  std::array<JounceAxis, 3> axes_{};
  Vector3<double> start_ = Vector3<double>::Zero();
  double psi_ = 0.0;
};

}  // namespace quadcopter
