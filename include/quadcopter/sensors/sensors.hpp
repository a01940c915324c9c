#pragma once
// Sensors for software-in-the-loop tests (issue 14): an IMU (accelerometer and gyroscope) and a
// position/velocity sensor (motion capture or GNSS-like), each sampled at its own rate, seeded and
// reproducible, usable from flight software without Python. A sensor is a stateful object (its
// bias random walk, its random stream, its delay line) that the caller advances one sample at a
// time; the dynamics never see it, so the right-hand side stays pure.
//
// IMU noise, per axis, the continuous model of IEEE Std 952 / Kalibr's IMU noise model sampled at
// period dt (docs/sensors.md):
//   y_k = sat(s_k + b_const + b_k + (N / sqrt(dt)) n_k),   b_{k+1} = b_k + K sqrt(dt) m_k,   b_0 = 0,
// n_k, m_k independent N(0, 1); N the white-noise density [unit / sqrt(Hz)], K the bias random walk
// [unit / s / sqrt(Hz)], sat a clamp to [-range, range]. Its Allan deviation is N / sqrt(tau) (slope
// -1/2) from the white noise and K sqrt(tau / 3) (slope +1/2) from the walk. The accelerometer reads
// the specific force f_B = R_WB^T (v_W_dot + g e3) [m/s^2] (body frame: +g along z_B at rest, level),
// the gyroscope the body rates w_B [rad/s].
//
// Position sensor: p_k = p_W(t_k - latency) + sigma_p n_k, v_k = v_W(t_k - latency) + sigma_v m_k
// (world frame), the delayed truth interpolated linearly between the sensor's own samples of it.
//
// Magnetometer: m_k = R_WB^T m_W + b + sigma n_k (body frame [gauss]), the Earth's field m_W (world
// frame) seen from the body, a constant hard-iron offset b and white noise. Its horizontal part is
// the heading reference that makes the yaw observable (the IMU and a position sensor leave it free).
//
// Gaussian draws: std::mt19937_64 (fully specified) and Box-Muller on 53-bit uniforms, written here,
// so that a seed gives the same readings on every platform (std::normal_distribution does not).
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "../models/concept.hpp"
#include "../models/motors.hpp"
#include "../models/newton_euler.hpp"
#include "../models/newton_euler_quaternion.hpp"
#include "../models/with_wind.hpp"
#include "../quaternion.hpp"
#include "../rotation.hpp"

namespace quadcopter::sensors {

using Vector3d = Eigen::Vector3d;
using Matrix3d = Eigen::Matrix3d;

/// Standard normal draws, the same for a seed on every platform.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed = 0) : rng_(seed) {}
  double operator()() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    constexpr double kTwoPi = 6.283185307179586476925286766559;
    double u1 = 0.0;
    while (u1 <= 0.0) u1 = uniform();  // (0, 1): log(u1) finite
    const double u2 = uniform(), r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(kTwoPi * u2);
    has_spare_ = true;
    return r * std::cos(kTwoPi * u2);
  }
  Vector3d triple() noexcept {
    const double a = (*this)(), b = (*this)(), c = (*this)();
    return Vector3d(a, b, c);
  }

 private:
  double uniform() noexcept { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }  // [0, 1)
  std::mt19937_64 rng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// The noise of one IMU triad (accelerometer: units m/s^2, gyroscope: rad/s).
struct TriadNoise {
  double noise_density = 0.0;     ///< N [unit / sqrt(Hz)], >= 0: white noise
  double bias_random_walk = 0.0;  ///< K [unit / s / sqrt(Hz)], >= 0: the bias's random walk
  Vector3d bias = Vector3d::Zero();  ///< constant bias [unit]
  double range = std::numeric_limits<double>::infinity();  ///< saturation [unit], > 0 (inf: none)
};

struct ImuSpec {
  double rate = 200.0;  ///< samples per second [Hz], > 0
  TriadNoise accel;     ///< [m/s^2]
  TriadNoise gyro;      ///< [rad/s]
  std::uint64_t seed = 0;
};

struct ImuReading {
  Vector3d accel;  ///< specific force, body frame [m/s^2]
  Vector3d gyro;   ///< body rates [rad/s]
};

namespace detail {
inline void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}
inline void validate(const TriadNoise& n, const char* which) {
  const std::string w = std::string("sensors::Imu: ") + which;
  require(std::isfinite(n.noise_density) && n.noise_density >= 0.0, w + " noise_density must be finite and >= 0");
  require(std::isfinite(n.bias_random_walk) && n.bias_random_walk >= 0.0,
          w + " bias_random_walk must be finite and >= 0");
  require(n.bias.allFinite(), w + " bias must be finite");
  require(!std::isnan(n.range) && n.range > 0.0, w + " range must be > 0 (inf: no saturation)");
}
inline double clamp(double v, double range) noexcept { return v > range ? range : (v < -range ? -range : v); }
}  // namespace detail

/// An IMU: measure() gives the next sample (every 1 / rate seconds of the caller's clock).
class Imu {
 public:
  explicit Imu(const ImuSpec& spec = ImuSpec{}) : spec_(spec), rng_(spec.seed) {
    detail::require(std::isfinite(spec.rate) && spec.rate > 0.0, "sensors::Imu: rate must be finite and > 0 [Hz]");
    detail::validate(spec.accel, "accel");
    detail::validate(spec.gyro, "gyro");
  }
  const ImuSpec& spec() const noexcept { return spec_; }
  double period() const noexcept { return 1.0 / spec_.rate; }

  /// The reading of the true specific force f_B [m/s^2] and body rates w_B [rad/s] (body frame);
  /// then the biases walk one period on.
  ImuReading measure(const Vector3d& f_B, const Vector3d& w_B) noexcept {
    const double dt = period(), white = 1.0 / std::sqrt(dt), walk = std::sqrt(dt);
    ImuReading r;
    r.accel = read(f_B, spec_.accel, walk_accel_, white);
    r.gyro = read(w_B, spec_.gyro, walk_gyro_, white);
    walk_accel_ += spec_.accel.bias_random_walk * walk * rng_.triple();
    walk_gyro_ += spec_.gyro.bias_random_walk * walk * rng_.triple();
    return r;
  }

  /// The accelerometer's and gyroscope's total bias now (constant + walk): what an estimator seeks.
  Vector3d accel_bias() const noexcept { return spec_.accel.bias + walk_accel_; }
  Vector3d gyro_bias() const noexcept { return spec_.gyro.bias + walk_gyro_; }
  /// Back to the first sample of the seed's sequence.
  void reset() noexcept {
    rng_ = Gaussian(spec_.seed);
    walk_accel_.setZero();
    walk_gyro_.setZero();
  }

 private:
  Vector3d read(const Vector3d& truth, const TriadNoise& n, const Vector3d& walk_bias, double white) noexcept {
    const Vector3d noise = n.noise_density * white * rng_.triple();
    Vector3d y = truth + n.bias + walk_bias + noise;
    for (int i = 0; i < 3; ++i) y[i] = detail::clamp(y[i], n.range);
    return y;
  }
  ImuSpec spec_;
  Gaussian rng_;
  Vector3d walk_accel_ = Vector3d::Zero(), walk_gyro_ = Vector3d::Zero();
};

struct PositionSpec {
  double rate = 50.0;                       ///< [Hz], > 0
  Vector3d position_noise = Vector3d::Zero();  ///< standard deviation per world axis [m], >= 0
  Vector3d velocity_noise = Vector3d::Zero();  ///< [m/s], >= 0
  double latency = 0.0;                     ///< [s], >= 0: a reading reports the truth of latency ago
  std::uint64_t seed = 0;
};

struct PositionReading {
  double t_measured;  ///< the time the reading describes: t - latency [s]
  Vector3d position;  ///< world frame [m]
  Vector3d velocity;  ///< world frame [m/s]
};

/// A position/velocity sensor with latency: measure(t, p, v) stores the truth of time t and returns
/// the reading of t - latency once the sensor has seen that time (std::nullopt before).
class PositionSensor {
 public:
  static constexpr double kMaxDelayedReadings = 1e6;
  explicit PositionSensor(const PositionSpec& spec = PositionSpec{}) : spec_(spec), rng_(spec.seed) {
    auto& s = spec_;
    detail::require(std::isfinite(s.rate) && s.rate > 0.0, "sensors::PositionSensor: rate must be finite and > 0 [Hz]");
    detail::require(s.position_noise.allFinite() && s.position_noise.minCoeff() >= 0.0,
                    "sensors::PositionSensor: position_noise must be finite and >= 0 [m]");
    detail::require(s.velocity_noise.allFinite() && s.velocity_noise.minCoeff() >= 0.0,
                    "sensors::PositionSensor: velocity_noise must be finite and >= 0 [m/s]");
    detail::require(std::isfinite(s.latency) && s.latency >= 0.0,
                    "sensors::PositionSensor: latency must be finite and >= 0 [s]");
    // The delay line: enough of the sensor's own samples to reach latency back (allocated once), at
    // most a million (56 MB; a latency of 1e9 s asked for 10^11 and ended in std::bad_alloc).
    detail::require(s.latency * s.rate <= kMaxDelayedReadings,
                    "sensors::PositionSensor: latency * rate must be at most 1e6 readings held back");
    history_.resize(static_cast<std::size_t>(std::ceil(s.latency * s.rate + 1e-9)) + 2);
  }
  const PositionSpec& spec() const noexcept { return spec_; }
  double period() const noexcept { return 1.0 / spec_.rate; }

  /// Stores the truth (p_W, v_W) of time t (increasing from call to call) and returns the reading of
  /// t - latency, the truth interpolated linearly between the stored samples around it.
  std::optional<PositionReading> measure(double t, const Vector3d& p_W, const Vector3d& v_W) {
    if (!(std::isfinite(t) && p_W.allFinite() && v_W.allFinite()))
      throw std::invalid_argument("sensors::PositionSensor: t, position and velocity must be finite");
    if (count_ > 0 && !(t > at(0).t))
      throw std::invalid_argument("sensors::PositionSensor: measure() times must increase");
    head_ = (head_ + 1) % history_.size();
    history_[head_] = Sample{t, p_W, v_W};
    if (count_ < history_.size()) ++count_;
    const double tm = t - spec_.latency;
    // The newest stored sample at or before tm, and the one after it.
    for (std::size_t k = 0; k < count_; ++k) {
      const Sample& s = at(k);
      if (s.t <= tm) {
        PositionReading r{tm, s.p, s.v};
        if (k > 0) {
          const Sample& n = at(k - 1);
          const double a = (tm - s.t) / (n.t - s.t);
          r.position = s.p + a * (n.p - s.p);
          r.velocity = s.v + a * (n.v - s.v);
        }
        r.position += spec_.position_noise.cwiseProduct(rng_.triple());
        r.velocity += spec_.velocity_noise.cwiseProduct(rng_.triple());
        return r;
      }
    }
    return std::nullopt;
  }
  void reset() noexcept {
    rng_ = Gaussian(spec_.seed);
    count_ = 0;
    head_ = 0;
  }

 private:
  struct Sample {
    double t = 0.0;
    Vector3d p = Vector3d::Zero(), v = Vector3d::Zero();
  };
  const Sample& at(std::size_t k) const noexcept {  // k = 0: the newest
    return history_[(head_ + history_.size() - k) % history_.size()];
  }
  PositionSpec spec_;
  Gaussian rng_;
  std::vector<Sample> history_;
  std::size_t head_ = 0, count_ = 0;
};

struct MagnetometerSpec {
  double rate = 50.0;  ///< [Hz], > 0
  /// The Earth's field, world frame [gauss]: by default a mid-latitude field, 0.2 G horizontal along
  /// x_W and 0.45 G down (z_W is up). Its horizontal part (x, y) is the heading reference: not zero.
  Vector3d field_W = Vector3d(0.2, 0.0, -0.45);
  Vector3d noise = Vector3d::Zero();  ///< standard deviation per body axis [gauss], >= 0
  Vector3d bias = Vector3d::Zero();   ///< constant (hard-iron) offset, body frame [gauss]
  std::uint64_t seed = 0;
};

/// A three-axis magnetometer: measure(R_WB) gives the next reading (every 1 / rate seconds).
class Magnetometer {
 public:
  explicit Magnetometer(const MagnetometerSpec& spec = MagnetometerSpec{}) : spec_(spec), rng_(spec.seed) {
    detail::require(std::isfinite(spec.rate) && spec.rate > 0.0, "sensors::Magnetometer: rate must be finite and > 0 [Hz]");
    detail::require(spec.field_W.allFinite() && spec.field_W.head<2>().norm() > 0.0,
                    "sensors::Magnetometer: field_W must be finite with a horizontal part (x, y) that is not zero "
                    "(the heading reference) [gauss]");
    detail::require(spec.noise.allFinite() && spec.noise.minCoeff() >= 0.0,
                    "sensors::Magnetometer: noise must be finite and >= 0 [gauss]");
    detail::require(spec.bias.allFinite(), "sensors::Magnetometer: bias must be finite [gauss]");
  }
  const MagnetometerSpec& spec() const noexcept { return spec_; }
  double period() const noexcept { return 1.0 / spec_.rate; }

  /// The reading at the attitude R_WB (body to world): R_WB^T field_W + bias + noise, body frame [gauss].
  Vector3d measure(const Matrix3d& R_WB) noexcept {
    return R_WB.transpose() * spec_.field_W + spec_.bias + spec_.noise.cwiseProduct(rng_.triple());
  }
  void reset() noexcept { rng_ = Gaussian(spec_.seed); }

 private:
  MagnetometerSpec spec_;
  Gaussian rng_;
};

// --- The truth a sensor reads, from a rigid-body model's state ------------------------------------

/// R_WB and w_B of a state of a rigid-body model (models/rigid_body_model.hpp: NewtonEuler,
/// NewtonEulerQuaternion, any model of that skeleton) or of WithMotors / WithWind of one: R_WB
/// through the model's attitude policy, w_B the state's last three components.
template <class Model, class = void>
struct RigidBody;
template <class Model>
struct RigidBody<Model, std::enable_if_t<has_attitude_policy_v<Model>>> {
  template <class X>
  static Matrix3d rotation_WB(const X& x) {
    return typename Model::AttitudePolicy(x).R_WB();
  }
  template <class X>
  static Vector3d body_rates(const X& x) {
    return x.template segment<3>(Model::kStates - 3);
  }
};
template <class Base>
struct RigidBody<WithMotors<Base>> : RigidBody<Base> {};
template <class Base, class Wind>
struct RigidBody<WithWind<Base, Wind>> : RigidBody<Base> {};

/// Whether RigidBody reads Model's states (the model types above; bindings register the sensors'
/// truths of every such model from this).
template <class Model, class = void>
inline constexpr bool is_rigid_body_v = false;
template <class Model>
inline constexpr bool is_rigid_body_v<Model, std::void_t<decltype(sizeof(RigidBody<Model>))>> = true;

/// The IMU's truth at (t, x, u): the specific force f_B = R_WB^T (v_W_dot + g e3) [m/s^2] and the
/// body rates w_B [rad/s], both body frame. v_W_dot is the model's own derivative (drag, wind and
/// aerodynamics included).
template <class Model>
ImuReading imu_truth(const Model& model, double t, const typename Model::State& x, const typename Model::Input& u) {
  const typename Model::State xd = quadcopter::detail::rhs(model, t, x, u);
  const Matrix3d R = RigidBody<Model>::rotation_WB(x);
  const Vector3d a_W(xd[3], xd[4], xd[5] + model.params().g);
  return {R.transpose() * a_W, RigidBody<Model>::body_rates(x)};
}

}  // namespace quadcopter::sensors
