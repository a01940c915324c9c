// Builds against the *installed* quadcopter package: software in the loop through turbulence. The
// quaternion model flies through Dryden turbulence (WithWind: the wind is the outer wrapper, e.g.
// WithWind<WithMotors<NewtonEulerQuaternion>> with motors), and an SE(3) hover controller flies on the
// estimate of a complementary filter fed by a noisy, biased IMU at 500 Hz and a motion-capture-like
// position sensor at 100 Hz with 10 ms latency (quadcopter/sensors/*.hpp, docs/sensors.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <quadcopter/quadcopter.hpp>

int main() {
  namespace qw = quadcopter::wind;
  namespace qs = quadcopter::sensors;
  using Vec3 = Eigen::Vector3d;
  const quadcopter::Params<double> p;

  qw::Dryden::Spec turbulence;  // MIL-F-8785C spectra; the realisation is the seed's on every platform
  turbulence.sigma = Vec3(1.5, 1.0, 0.5), turbulence.scale = Vec3(40, 20, 5), turbulence.airspeed = 8.0;
  turbulence.seed = 3, turbulence.period = 64.0;
  const quadcopter::WithWind<quadcopter::NewtonEulerQuaternion<double>, qw::Dryden> model{
      quadcopter::NewtonEulerQuaternion<double>(p), qw::Dryden(turbulence)};

  const Vec3 hover(0, 0, 2);
  quadcopter::Se3Controller inner(p, std::make_shared<const quadcopter::HoverReference>(hover, 0.0));
  qs::ImuSpec imu;
  imu.rate = 500.0, imu.seed = 7;
  imu.accel.noise_density = 2e-3, imu.accel.bias_random_walk = 3e-4;
  imu.gyro.noise_density = 1.7e-4, imu.gyro.bias_random_walk = 2e-5, imu.gyro.bias = Vec3(0.01, -0.01, 0.0);
  qs::PositionSpec mocap;
  mocap.rate = 100.0, mocap.latency = 0.01, mocap.seed = 8;
  mocap.position_noise = Vec3::Constant(2e-3), mocap.velocity_noise = Vec3::Constant(1e-2);
  qs::SensedController sensed(model, inner, imu, mocap, qs::EstimatorGains{});

  quadcopter::SimulateOptions opt;
  opt.t_final = 5.0, opt.dt = 1e-3;
  opt.control_dt = 1.0 / imu.rate;  // the controller samples every IMU reading (it has memory)
  auto input = [&](double t, const auto& x) { return sensed.compute_quaternion(t, x); };
  const auto tr = quadcopter::simulate(model, model.hover_state(hover), input, opt);

  double worst = 0.0, worst_estimate = 0.0;
  for (Eigen::Index i = 0; i < tr.t.size(); ++i) worst = std::max(worst, (tr.x.row(i).head<3>().transpose() - hover).norm());
  for (const auto& [t, estimate] : sensed.history()) {
    const auto i = static_cast<Eigen::Index>(std::lround(t / opt.dt));
    worst_estimate = std::max(worst_estimate, (estimate.head<3>() - tr.x.row(i).head<3>().transpose()).norm());
  }
  std::printf("sensed SE(3) hover in Dryden turbulence: %s, worst position error %.3f m, worst estimate error "
              "%.4f m, estimated gyro bias (%.4f, %.4f, %.4f) rad/s (true 0.01, -0.01, 0)\n",
              quadcopter::to_string(tr.status), worst, worst_estimate, sensed.estimator()->gyro_bias()[0],
              sensed.estimator()->gyro_bias()[1], sensed.estimator()->gyro_bias()[2]);
  return tr.ok() && worst < 0.35 && worst_estimate < 0.02 ? 0 : 1;
}
