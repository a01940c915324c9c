#pragma once
// Closing the loop on sensors (issue 14): a Controller that flies another one on the estimated state.
// At each of its samples (simulate's sampled control, every control_dt = the IMU's period) it
//   1. reads the IMU from the truth of the model at (t, x, u_held) (imu_truth: the specific force of
//      the model's own derivative, the body rates of x),
//   2. advances the complementary filter (estimator.hpp) by the time since its last sample,
//   3. reads the position sensor, and the magnetometer if it has one, when their periods are due and
//      fuses the readings,
//   4. asks the inner controller for the command at the estimate (13 states, or their Euler angles
//      for a 12-state controller), and holds it until the next sample.
// It has memory (is_stateless() false): simulate must sample it. The estimate of every sample is kept
// (history()) so that a run can be compared with its truth.
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "../control/controller.hpp"
#include "../quaternion.hpp"
#include "estimator.hpp"
#include "sensors.hpp"

namespace quadcopter::sensors {

class SensedController final : public Controller {
 public:
  using State13 = ComplementaryEstimator::State13;

  /// The models it flies: a rigid body (RigidBody reads its state) of 12 (Euler-angle) or 13
  /// (quaternion) states, driven by rotor speeds (no motor states).
  template <class Model>
  static constexpr bool flies_v = is_rigid_body_v<Model> && (Model::kStates == 12 || Model::kStates == 13);

  /// `model`: the model being flown (NewtonEuler or NewtonEulerQuaternion, or either WithWind),
  /// whose derivative gives the IMU's truth. `inner` is borrowed: it must outlive this controller.
  /// With a `magnetometer`, the heading is corrected too (the yaw is observable).
  template <class Model>
  SensedController(const Model& model, Controller& inner, const ImuSpec& imu, const PositionSpec& position,
                   const EstimatorGains& gains, const std::optional<MagnetometerSpec>& magnetometer = std::nullopt)
      : inner_(inner), imu_(imu), position_(position), gains_(gains), g_(model.params().g),
        quaternion_state_(Model::kStates == 13), hover_(model.hover_input()), held_(hover_) {
    static_assert(flies_v<Model>,
                  "SensedController: a 12-state (Euler-angle) or 13-state (quaternion) rigid-body model");
    truth_ = [model](double t, const double* x, const Input& u) {
      const typename Model::State xs = Eigen::Map<const typename Model::State>(x);
      return imu_truth(model, t, xs, u);
    };
    ComplementaryEstimator(gains_, unit_quaternion_state(), g_);  // refuses bad gains now, not at the first sample
    if (magnetometer) magnetometer_.emplace(*magnetometer);
  }

  Input compute(double t, const State& x) override { return step(t, x.data(), euler_to_quaternion_state(x)); }
  bool accepts_quaternion_state() const override { return quaternion_state_; }
  Input compute_quaternion(double t, const QuaternionState& x) override { return step(t, x.data(), x); }
  bool is_stateless() const override { return false; }
  std::vector<double> stop_times() const override { return inner_.stop_times(); }
  void reset() override {
    imu_.reset();
    position_.reset();
    if (magnetometer_) magnetometer_->reset();
    estimator_.reset();
    history_.clear();
    held_ = hover_;
    inner_.reset();
  }

  /// (t, the 13-state estimate) of every sample so far.
  const std::vector<std::pair<double, State13>>& history() const noexcept { return history_; }
  const Imu& imu() const noexcept { return imu_; }
  const Magnetometer* magnetometer() const noexcept { return magnetometer_ ? &*magnetometer_ : nullptr; }
  const ComplementaryEstimator* estimator() const noexcept { return estimator_ ? &*estimator_ : nullptr; }

 private:
  static State13 unit_quaternion_state() {
    State13 x = State13::Zero();
    x[6] = 1.0;
    return x;
  }

  Input step(double t, const double* x, const State13& x13) {
    // The truth under the command held since the last sample (the rotors at hover before the first).
    const ImuReading truth = truth_(t, x, held_);
    const ImuReading reading = imu_.measure(truth.accel, truth.gyro);
    if (!estimator_) {  // the first sample: the estimate starts at the truth
      estimator_.emplace(gains_, x13, g_);
      next_position_ = t;
      next_magnetometer_ = t;
    } else {
      const double dt = t - t_last_;
      if (!(dt > 0.0))  // a second run: the sensors and the estimator still hold the first one's state
        throw std::invalid_argument("SensedController: sampled at t = " + std::to_string(t) +
                                    " s, not after its last sample at t = " + std::to_string(t_last_) +
                                    " s: call reset() before flying it again (it keeps its sensors' and "
                                    "estimator's state from one run to the next)");
      if (!(std::abs(dt - imu_.period()) <= 1e-6 * imu_.period()))
        throw std::invalid_argument("SensedController: sampled " + std::to_string(dt) + " s after the last sample; the IMU's "
                                    "period is " + std::to_string(imu_.period()) +
                                    " s: simulate with sampled control every control_dt = the IMU's period");
      estimator_->predict(reading, dt);
    }
    t_last_ = t;
    if (t >= next_position_ - 1e-9 * position_.period()) {
      if (const auto r = position_.measure(t, Vector3d(x[0], x[1], x[2]), Vector3d(x[3], x[4], x[5])))
        estimator_->correct(*r, position_.period());
      next_position_ += position_.period();
    }
    if (magnetometer_ && t >= next_magnetometer_ - 1e-9 * magnetometer_->period()) {
      const Vector3d m_B = magnetometer_->measure(quaternion_rotation_WB(Eigen::Vector4d(x13.segment<4>(6))));
      estimator_->correct_heading(m_B, magnetometer_->spec().field_W);
      next_magnetometer_ += magnetometer_->period();
    }
    const State13 est = estimator_->state();
    history_.emplace_back(t, est);
    held_ = inner_.accepts_quaternion_state() ? inner_.compute_quaternion(t, est)
                                              : inner_.compute(t, quaternion_to_euler_state(est));
    return held_;
  }

  Controller& inner_;
  std::function<ImuReading(double, const double*, const Input&)> truth_;
  Imu imu_;
  PositionSensor position_;
  std::optional<Magnetometer> magnetometer_;
  EstimatorGains gains_;
  double g_;
  bool quaternion_state_;
  Input hover_, held_;
  std::optional<ComplementaryEstimator> estimator_;
  double t_last_ = 0.0, next_position_ = 0.0, next_magnetometer_ = 0.0;
  std::vector<std::pair<double, State13>> history_;
};

}  // namespace quadcopter::sensors
