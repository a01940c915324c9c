#pragma once
// A state estimator for software-in-the-loop flights (issue 14): a complementary filter that fuses
// the IMU (sensors.hpp) with a position/velocity sensor, giving the 13-state estimate (position,
// velocity, unit quaternion, body rates) a controller can fly on instead of the truth. docs/sensors.md.
//
// Attitude: Mahony's explicit complementary filter with gyro-bias estimation (Mahony, Hamel and
// Pflimlin 2008), driven by the gyroscope and corrected by two directions:
//   w_c = w_meas - b + k_acc (a_B x v_B) + k_vel R^T (z_W x dv),     b_dot = -k_bias (a_B x v_B + ...)
//   q_dot = 1/2 q (x) (0, w_c)
// a_B = f_meas / |f_meas| the measured "up" (the specific force of a drone at rest), v_B = R^T e3 the
// estimate's; dv = v_meas - v_est, the velocity innovation, and z_W = R e3 the estimated thrust axis:
// a tilt error makes the predicted thrust accelerate the estimate away from the measurement, so the
// thrust axis is turned towards dv. The second term is what a quadrotor needs: in flight its specific
// force is the thrust (plus drag) along z_B whatever the tilt, so the first term only levels the
// estimate at rest or in slow flight (k_acc small), the velocity term corrects it in flight.
// Translation: strapdown integration of the measured specific force, a_W = R f_meas - g e3, with
// each position/velocity reading pulling the estimate: p += k_pos T (p_meas - p), v += k_v T (v_meas
// - v) (T the reading's period). Readings are fused when they arrive; their latency is not undone
// (keep it small against 1 / k_pos).
// Heading (optional: a magnetometer, sensors.hpp): the measured field rotated into the world frame by
// the estimate, h = R m_meas, and the reference field m_W, both projected onto the horizontal plane
// and normalised, give w_c += k_mag R^T (h_xy x m_W_xy): a rotation about z_W only, so that the
// heading correction never turns the tilt (a tilt error does reach the heading, by about e tan I
// through the field's inclination I), and the bias integrator sees it too: with it the z gyro bias
// is observable. Each reading's correction holds until the next one (as the velocity innovation's):
// call correct_heading at the magnetometer's rate.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "../quaternion.hpp"
#include "sensors.hpp"

namespace quadcopter::sensors {

struct EstimatorGains {
  double k_acc = 0.05;    ///< [rad/s]: the accelerometer's levelling (Mahony's k_P), small in flight
  double k_vel = 0.5;     ///< [rad/m]: the velocity innovation's tilt correction (per m/s of innovation)
  double k_bias = 0.2;    ///< [1/s]: the gyro-bias integrator (Mahony's k_I), >= 0
  double k_pos = 4.0;     ///< [1/s]: the position reading's pull on the position
  double k_v = 4.0;       ///< [1/s]: the velocity reading's pull on the velocity
  double k_mag = 1.0;     ///< [rad/s]: the magnetometer's heading correction (correct_heading)
};

/// The complementary filter. Not a dynamics: a stateful object the flight loop advances.
class ComplementaryEstimator {
 public:
  using State13 = Eigen::Matrix<double, 13, 1>;

  /// Starts at `x0` (x y z vx vy vz qw qx qy qz p q r, the quaternion of unit norm), gravity g.
  ComplementaryEstimator(const EstimatorGains& gains, const State13& x0, double g = 9.81) : k_(gains), g_(g) {
    auto ok = [](double v) { return std::isfinite(v) && v >= 0.0; };
    if (!(ok(k_.k_acc) && ok(k_.k_vel) && ok(k_.k_bias) && ok(k_.k_pos) && ok(k_.k_v) && ok(k_.k_mag)))
      throw std::invalid_argument("sensors::ComplementaryEstimator: every gain must be finite and >= 0");
    if (!(std::isfinite(g) && g >= 0.0)) throw std::invalid_argument("sensors::ComplementaryEstimator: g must be >= 0");
    if (!x0.allFinite() || std::abs(x0.segment<4>(6).norm() - 1.0) > 1e-6)
      throw std::invalid_argument("sensors::ComplementaryEstimator: x0 must be finite with a unit quaternion");
    p_ = x0.segment<3>(0), v_ = x0.segment<3>(3), q_ = x0.segment<4>(6), w_ = x0.segment<3>(10);
  }

  /// One IMU sample `imu`, `dt` [s] after the previous one: the attitude and the translation move on.
  void predict(const ImuReading& imu, double dt) {
    if (!(std::isfinite(dt) && dt > 0.0)) throw std::invalid_argument("sensors::ComplementaryEstimator: dt must be > 0");
    const Matrix3d R = quaternion_rotation_WB(q_);
    Vector3d e = Vector3d::Zero();  // the directions' error, body frame
    const double fn = imu.accel.norm();
    if (fn > 1e-9) e += k_.k_acc * (imu.accel / fn).cross(R.transpose() * Vector3d::UnitZ());
    e += pending_ + pending_heading_;  // the last readings' shares (correct(), correct_heading()), until the next
    bias_ -= k_.k_bias * e * dt;
    w_ = imu.gyro - bias_;
    const Vector3d wc = w_ + e;
    // q <- q (x) exp(wc dt / 2): exact for a constant rate over the sample.
    const double angle = wc.norm() * dt;
    Eigen::Vector4d dq(1.0, 0.0, 0.0, 0.0);
    if (angle > 0.0) {
      const Vector3d axis = wc / wc.norm();
      dq << std::cos(0.5 * angle), std::sin(0.5 * angle) * axis;
    }
    q_ = quaternion_product(q_, dq).normalized();
    // Strapdown: the specific force in the world frame (with the attitude of the sample's start) less gravity.
    const Vector3d a_W = R * imu.accel - Vector3d(0.0, 0.0, g_);
    p_ += v_ * dt + 0.5 * dt * dt * a_W;
    v_ += a_W * dt;
  }

  /// One position/velocity reading, `period` [s] after the previous one (the fraction of the
  /// innovation each takes: k T, at most 1).
  void correct(const PositionReading& r, double period) {
    if (!(std::isfinite(period) && period > 0.0))
      throw std::invalid_argument("sensors::ComplementaryEstimator: period must be > 0");
    const Vector3d dv = r.velocity - v_;
    const Matrix3d R = quaternion_rotation_WB(q_);
    pending_ = k_.k_vel * R.transpose() * (R.col(2).cross(dv));
    p_ += std::min(1.0, k_.k_pos * period) * (r.position - p_);
    v_ += std::min(1.0, k_.k_v * period) * dv;
  }

  /// One magnetometer reading m_B [gauss] (body frame) of the world field `field_W` (its horizontal part
  /// not zero): the heading correction until the next reading. A reading whose horizontal part, in the
  /// estimate's world frame, vanishes (pointing along z_W) carries no heading and is skipped.
  void correct_heading(const Vector3d& m_B, const Vector3d& field_W) {
    if (!(m_B.allFinite() && field_W.allFinite() && field_W.head<2>().norm() > 0.0))
      throw std::invalid_argument("sensors::ComplementaryEstimator: the field reading and field_W must be finite, "
                                  "field_W with a horizontal part");
    const Matrix3d R = quaternion_rotation_WB(q_);
    const Vector3d m_W = R * m_B;
    const double hn = m_W.head<2>().norm();
    if (!(hn > 1e-9 * m_B.norm())) {  // no heading in it: the last reading's correction must not go on
      pending_heading_.setZero();
      return;
    }
    const Vector3d h(m_W[0] / hn, m_W[1] / hn, 0.0);
    const Vector3d ref = Vector3d(field_W[0], field_W[1], 0.0).normalized();
    pending_heading_ = k_.k_mag * R.transpose() * h.cross(ref);  // about z_W: the sine of the heading error
  }

  /// The estimate: x y z vx vy vz qw qx qy qz p q r (body rates: the gyro less the estimated bias).
  State13 state() const {
    State13 x;
    x << p_, v_, q_, w_;
    return x;
  }
  Vector3d gyro_bias() const noexcept { return bias_; }
  const EstimatorGains& gains() const noexcept { return k_; }

 private:
  EstimatorGains k_;
  double g_;
  Vector3d p_, v_, w_, bias_ = Vector3d::Zero(), pending_ = Vector3d::Zero(), pending_heading_ = Vector3d::Zero();
  Eigen::Vector4d q_;
};

}  // namespace quadcopter::sensors
