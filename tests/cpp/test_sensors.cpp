// Sensors (sensors/sensors.hpp): the Gaussian stream, the IMU's truth (specific force, body rates),
// its white noise and bias walk in variance, saturation and seeds, the position sensor's latency.
// The Allan-deviation tests are tests/python/test_sensors.py.
#include "test_support.hpp"

using namespace qct;
namespace qs = quadcopter::sensors;
using Vec3 = Eigen::Vector3d;

TEST_CASE("sensors: Gaussian draws have mean 0 and variance 1, the same per seed", "[sensors]") {
  qs::Gaussian g(11);
  const int n = 400000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = g();
    sum += v, sum2 += v * v, sum4 += v * v * v * v;
  }
  CHECK(std::abs(sum / n) < 5.0 / std::sqrt(n));                  // 5 standard errors
  CHECK(sum2 / n == Approx(1.0).margin(5.0 * std::sqrt(2.0 / n)));
  CHECK(sum4 / n == Approx(3.0).margin(0.05));                     // a normal's kurtosis
  qs::Gaussian a(5), b(5), c(6);
  for (int i = 0; i < 10; ++i) {
    const double va = a();
    CHECK(va == b());
    CHECK(va != c());
  }
}

TEST_CASE("sensors: the IMU's truth is the specific force and the body rates", "[sensors]") {
  // At rest, level: +g along z_B, no rates, in every rigid-body model.
  const NewtonEuler<double> ne;
  const auto r = qs::imu_truth(ne, 0.0, ne.hover_state(), ne.hover_input());
  CHECK((r.accel - Vec3(0, 0, ne.params().g)).norm() < 1e-12);
  CHECK(r.gyro.norm() == 0.0);
  const quadcopter::NewtonEulerQuaternion<double> nq;
  const auto rq = qs::imu_truth(nq, 0.0, nq.hover_state(), nq.hover_input());
  CHECK((rq.accel - Vec3(0, 0, nq.params().g)).norm() < 1e-12);
  // Anywhere: thrust and drag only (gravity is no specific force): f_B = (T e3 - R^T A (v - wind)) / m.
  const State x = generic_state();
  const Input w(620, 600, 640, 610);
  const auto rg = qs::imu_truth(ne, 0.0, x, w);
  const Params<double> p = ne.params();
  const Eigen::Matrix3d R = quadcopter::rotation_WB(Vec3(x.segment<3>(6)));
  const Vec3 drag_W(p.Ax * x[3], p.Ay * x[4], p.Az * x[5]);
  const double thrust = p.k * w.squaredNorm();
  CHECK((rg.accel - (Vec3(0, 0, thrust) - R.transpose() * drag_W) / p.m).norm() < 1e-12);
  CHECK(rg.gyro == Vec3(x.segment<3>(9)));
  // In a wind the drag acts on the airspeed: at rest in a 2 m/s wind the accelerometer feels A w / m.
  const quadcopter::WithWind<NewtonEuler<double>, quadcopter::wind::Constant> windy(
      ne, quadcopter::wind::Constant(Vec3(2.0, 0.0, 0.0)));
  const auto rw = qs::imu_truth(windy, 1.0, ne.hover_state(), ne.hover_input());
  CHECK(rw.accel[0] == Approx(p.Ax * 2.0 / p.m));
}

TEST_CASE("sensors: IMU noise, bias walk, constant bias, saturation and seeds", "[sensors]") {
  qs::ImuSpec s;
  s.rate = 100.0;
  s.accel.noise_density = 0.02, s.accel.bias = Vec3(0.1, -0.2, 0.3);
  s.gyro.bias_random_walk = 1e-3;
  s.seed = 4;
  qs::Imu imu(s);
  const int n = 200000;
  const Vec3 f(0.0, 0.0, 9.81), w(0.1, 0.0, -0.1);
  Eigen::Vector3d sum = Vec3::Zero(), sum2 = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const auto r = imu.measure(f, w);
    const Vec3 e = r.accel - f - s.accel.bias;
    sum += e, sum2 += e.cwiseProduct(e);
  }
  // White noise: standard deviation N / sqrt(dt) (the discrete samples of a density N).
  const double sd = 0.02 * std::sqrt(s.rate);
  for (int i = 0; i < 3; ++i) {
    CHECK(std::abs(sum[i] / n) < 5.0 * sd / std::sqrt(n));
    CHECK(std::sqrt(sum2[i] / n) == Approx(sd).epsilon(0.01));
  }
  CHECK(imu.accel_bias() == s.accel.bias);  // no walk on the accelerometer
  // The gyro's walk after n periods: variance K^2 n dt per axis; over many IMUs (seeds) it averages.
  double var = 0.0;
  const int imus = 400, steps = 1000;
  for (int k = 0; k < imus; ++k) {
    qs::ImuSpec g = s;
    g.seed = 1000 + static_cast<std::uint64_t>(k);
    qs::Imu one(g);
    for (int i = 0; i < steps; ++i) one.measure(f, w);
    var += one.gyro_bias().squaredNorm() / 3.0;
  }
  var /= imus;
  const double expected = 1e-6 * steps / s.rate;
  CHECK(var == Approx(expected).epsilon(0.15));  // 1200 samples of a chi-square: ~4% standard error
  // Saturation, seeds and reset.
  qs::ImuSpec sat = s;
  sat.accel.range = 5.0;
  qs::Imu clipped(sat);
  CHECK(clipped.measure(f, w).accel[2] == 5.0);
  qs::Imu a(s), b(s);
  const auto ra = a.measure(f, w);
  CHECK(ra.accel == b.measure(f, w).accel);
  a.measure(f, w);
  a.reset();
  CHECK(a.measure(f, w).accel == ra.accel);
  qs::ImuSpec bad = s;
  bad.accel.noise_density = -1.0;
  CHECK_THROWS_AS(qs::Imu(bad), std::invalid_argument);
  bad = s, bad.rate = 0.0;
  CHECK_THROWS_AS(qs::Imu(bad), std::invalid_argument);
  bad = s, bad.gyro.range = 0.0;
  CHECK_THROWS_AS(qs::Imu(bad), std::invalid_argument);
}

TEST_CASE("sensors: the position sensor reports the truth of latency ago", "[sensors]") {
  qs::PositionSpec s;
  s.rate = 50.0, s.latency = 0.03;  // one and a half periods: interpolated between two samples
  qs::PositionSensor sensor(s);
  auto truth_p = [](double t) { return Vec3(1.0 + 2.0 * t, -t, 0.5); };  // linear: interpolation is exact
  auto truth_v = [](double) { return Vec3(2.0, -1.0, 0.0); };
  int readings = 0;
  for (int k = 0; k < 20; ++k) {
    const double t = k / s.rate;
    const auto r = sensor.measure(t, truth_p(t), truth_v(t));
    if (t < s.latency - 1e-12) {
      CHECK(!r);
      continue;
    }
    REQUIRE(r);
    ++readings;
    CHECK(r->t_measured == Approx(t - s.latency));
    CHECK((r->position - truth_p(t - s.latency)).norm() < 1e-12);
  }
  CHECK(readings == 18);
  CHECK_THROWS_AS(sensor.measure(0.1, Vec3::Zero(), Vec3::Zero()), std::invalid_argument);  // time went back
  qs::PositionSpec bad = s;
  bad.latency = -0.1;
  CHECK_THROWS_AS(qs::PositionSensor(bad), std::invalid_argument);
  bad = s, bad.position_noise = Vec3(0.0, -1.0, 0.0);
  CHECK_THROWS_AS(qs::PositionSensor(bad), std::invalid_argument);
  bad = s, bad.latency = 1e9;  // a delay line of 5e10 readings: std::bad_alloc before (issue 32, R12)
  CHECK_THROWS_WITH(qs::PositionSensor(bad), Catch::Contains("latency * rate must be at most 1e6"));
  // Noise: the standard deviation asked for, and the seed's.
  qs::PositionSpec noisy;
  noisy.position_noise = Vec3(0.01, 0.02, 0.03), noisy.seed = 9;
  qs::PositionSensor ns(noisy), same(noisy);
  Vec3 sum2 = Vec3::Zero();
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const auto r = ns.measure(k * 0.02, Vec3::Zero(), Vec3::Zero());
    sum2 += r->position.cwiseProduct(r->position);
    if (k < 3) CHECK(same.measure(k * 0.02, Vec3::Zero(), Vec3::Zero())->position == r->position);
  }
  for (int i = 0; i < 3; ++i) CHECK(std::sqrt(sum2[i] / n) == Approx(noisy.position_noise[i]).epsilon(0.02));
}

TEST_CASE("estimator: exact at hover with perfect sensors, finds the gyro bias, levels a tilted estimate", "[sensors]") {
  using Est = qs::ComplementaryEstimator;
  Est::State13 x0 = Est::State13::Zero();
  x0[2] = 1.0, x0[6] = 1.0;
  const double g = 9.81, dt = 0.005;
  const qs::EstimatorGains gains;
  // Perfect readings of a hovering drone: the estimate does not move.
  Est est(gains, x0, g);
  for (int k = 0; k < 400; ++k) {
    est.predict({Vec3(0, 0, g), Vec3::Zero()}, dt);
    if (k % 2 == 1) est.correct({0.0, Vec3(0, 0, 1), Vec3::Zero()}, 2 * dt);
  }
  CHECK((est.state() - x0).cwiseAbs().maxCoeff() < 1e-12);
  // A gyro bias about x_B and y_B at rest is found (about z_B it is not observable: no heading).
  Est biased(gains, x0, g);
  const Vec3 bias(0.02, -0.01, 0.0);
  for (int k = 0; k < 12000; ++k) {  // 60 s
    biased.predict({Vec3(0, 0, g), bias}, dt);
    if (k % 2 == 1) biased.correct({0.0, Vec3(0, 0, 1), Vec3::Zero()}, 2 * dt);
  }
  CHECK((biased.gyro_bias() - bias).norm() < 0.05 * bias.norm());
  CHECK(std::abs(biased.state()[2] - 1.0) < 1e-3);
  // A 5 degree error in the starting roll is levelled.
  Est tilted(gains, [&] {
    Est::State13 x = x0;
    x.segment<4>(6) << std::cos(0.5 * 0.0873), std::sin(0.5 * 0.0873), 0.0, 0.0;
    return x;
  }(), g);
  for (int k = 0; k < 4000; ++k) {  // 20 s
    tilted.predict({Vec3(0, 0, g), Vec3::Zero()}, dt);
    if (k % 2 == 1) tilted.correct({0.0, Vec3(0, 0, 1), Vec3::Zero()}, 2 * dt);
  }
  const Eigen::Vector4d q = tilted.state().segment<4>(6);
  CHECK(std::acos(std::min(1.0, quadcopter::quaternion_rotation_WB(q)(2, 2))) < 0.3 * 3.14159265 / 180.0);
  qs::EstimatorGains bad;
  bad.k_vel = -1.0;
  CHECK_THROWS_AS(Est(bad, x0, g), std::invalid_argument);
  CHECK_THROWS_AS(est.predict({Vec3(0, 0, g), Vec3::Zero()}, 0.0), std::invalid_argument);
}

TEST_CASE("sensed controller: SE(3) holds hover on the estimate through Dryden turbulence", "[sensors]") {
  namespace qw = quadcopter::wind;
  using quadcopter::NewtonEulerQuaternion;
  const Params<double> p;
  qw::Dryden::Spec ds;
  ds.sigma = Vec3(1.5, 1.0, 0.5), ds.scale = Vec3(40, 20, 5), ds.airspeed = 8.0, ds.seed = 3, ds.period = 64.0;
  const quadcopter::WithWind<NewtonEulerQuaternion<double>, qw::Dryden> m{NewtonEulerQuaternion<double>(p), qw::Dryden(ds)};
  quadcopter::Se3Controller inner(p, std::make_shared<const quadcopter::HoverReference>(Vec3(0, 0, 2), 0.0));
  qs::ImuSpec is;
  is.rate = 500.0, is.seed = 7;
  is.accel.noise_density = 2e-3, is.accel.bias_random_walk = 3e-4;
  is.gyro.noise_density = 1.7e-4, is.gyro.bias_random_walk = 2e-5, is.gyro.bias = Vec3(0.01, -0.01, 0.0);
  qs::PositionSpec ps;
  ps.rate = 100.0, ps.position_noise = Vec3::Constant(2e-3), ps.velocity_noise = Vec3::Constant(1e-2);
  ps.latency = 0.01, ps.seed = 8;
  qs::SensedController c(m, inner, is, ps, qs::EstimatorGains{});
  quadcopter::SimulateOptions opt;
  opt.t_final = 20.0, opt.dt = 1e-3, opt.control_dt = 2e-3;
  const auto x0 = m.hover_state(Vec3(0, 0, 2));
  auto input = [&](double t, const auto& x) { return c.compute_quaternion(t, x); };
  const auto tr = quadcopter::simulate(m, x0, input, opt);
  REQUIRE(tr.ok());
  double worst = 0.0, worst_est = 0.0, tilt_late = 0.0;
  for (Eigen::Index i = 0; i < tr.t.size(); ++i)
    worst = std::max(worst, (tr.x.row(i).head<3>().transpose() - Vec3(0, 0, 2)).norm());
  for (const auto& [t, est] : c.history()) {
    const auto i = static_cast<Eigen::Index>(std::lround(t / opt.dt));
    worst_est = std::max(worst_est, (est.head<3>() - tr.x.row(i).head<3>().transpose()).norm());
    const Vec3 ze = quadcopter::quaternion_rotation_WB(Eigen::Vector4d(est.segment<4>(6))).col(2);
    const Vec3 zt = quadcopter::quaternion_rotation_WB(Eigen::Vector4d(tr.x.row(i).segment<4>(6).transpose())).col(2);
    if (t > 10.0) tilt_late = std::max(tilt_late, std::acos(std::min(1.0, ze.dot(zt))));
  }
  CHECK(c.history().size() == 10000);  // one per control sample, t = 0 .. 19.998 s
  CHECK(worst < 0.35);          // measured 0.21 m (the same flight on the truth: about as much, the wind's)
  CHECK(worst_est < 0.02);      // measured 8 mm
  CHECK(tilt_late < 1.5 * 3.14159265 / 180.0);  // measured 0.5 deg
  // Sampled at another rate than the IMU's: refused.
  qs::SensedController wrong(m, inner, is, ps, qs::EstimatorGains{});
  wrong.compute_quaternion(0.0, x0);
  CHECK_THROWS_WITH(wrong.compute_quaternion(0.001, x0), Catch::Contains("the IMU's period is"));
  // Flown again without reset() (issue 32, R9): the message says so; after reset() it flies again.
  CHECK_THROWS_WITH(c.compute_quaternion(0.0, x0), Catch::Contains("call reset() before flying it again"));
  c.reset();
  c.compute_quaternion(0.0, x0);
  CHECK_NOTHROW(c.compute_quaternion(is.rate > 0 ? 1.0 / is.rate : 0.0, x0));
}

namespace {
/// The heading (yaw) of R_WB's body x axis projected on the horizontal plane [rad].
double heading_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

TEST_CASE("sensors: the magnetometer reads the world field in the body frame, with its noise and bias", "[sensors]") {
  qs::MagnetometerSpec spec;
  spec.noise = Vec3(0.004, 0.005, 0.006), spec.bias = Vec3(0.01, -0.02, 0.03), spec.seed = 4;
  qs::Magnetometer mag(spec);
  const Eigen::Matrix3d R = quadcopter::rotation_WB(Vec3(0.3, -0.2, 1.1));  // roll, pitch, yaw
  const Vec3 truth = R.transpose() * spec.field_W + spec.bias;
  const int n = 20000;
  Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 d = mag.measure(R) - truth;
    sum += d, sum2 += d.cwiseProduct(d);
  }
  for (int a = 0; a < 3; ++a) {
    CHECK(std::abs(sum[a] / n) < 5.0 * spec.noise[a] / std::sqrt(n));  // unbiased but for b, 5 standard errors
    CHECK(std::sqrt(sum2[a] / n) == Approx(spec.noise[a]).epsilon(0.03));  // 0.5 % standard error
  }
  // Noise-free: exactly R^T m_W, whose horizontal part (levelled by the true tilt) gives the heading.
  qs::Magnetometer exact;
  const Vec3 m = exact.measure(R);
  CHECK((m - R.transpose() * exact.spec().field_W).norm() < 1e-15);
  const Vec3 h = quadcopter::rotation_WB(Vec3(0.3, -0.2, 0.0)) * m;  // the body's tilt undone
  CHECK(std::atan2(-h[1], h[0]) == Approx(1.1).margin(1e-12));
  // Seeds, reset, bad input.
  qs::Magnetometer a(spec), b(spec);
  spec.seed = 5;
  qs::Magnetometer c(spec);
  const Vec3 a0 = a.measure(R);
  CHECK(a0 == b.measure(R));
  CHECK(a0 != c.measure(R));
  a.reset();
  CHECK(a.measure(R) == a0);
  qs::MagnetometerSpec bad;
  bad.field_W = Vec3(0, 0, -0.5);
  CHECK_THROWS_WITH(qs::Magnetometer(bad), Catch::Contains("horizontal part"));
  bad = {};
  bad.noise[1] = -1e-3;
  CHECK_THROWS_WITH(qs::Magnetometer(bad), Catch::Contains("noise must be finite and >= 0"));
  bad = {};
  bad.rate = 0.0;
  CHECK_THROWS_WITH(qs::Magnetometer(bad), Catch::Contains("rate"));
}

TEST_CASE("estimator: a magnetometer makes the yaw observable: it holds the heading and finds the z gyro bias",
          "[sensors]") {
  // A drone at rest, yawed 0.7 rad, a z gyro bias of 0.02 rad/s. IMU at 200 Hz, position at 100 Hz,
  // magnetometer at 50 Hz (noise 0.005 G). Without it the heading drifts with the bias; with it,
  // the heading is held and the bias found; a 0.5 rad heading error at the start is corrected.
  using Est = qs::ComplementaryEstimator;
  const double g = 9.81, dt = 0.005, yaw = 0.7;
  const Eigen::Matrix3d R = quadcopter::rotation_WB(Vec3(0.0, 0.0, yaw));
  const Vec3 bias(0.0, 0.0, 0.02);
  auto start = [&](double yaw0) {
    Est::State13 x = Est::State13::Zero();
    x.segment<4>(6) << std::cos(0.5 * yaw0), 0.0, 0.0, std::sin(0.5 * yaw0);
    x[2] = 1.0;
    return x;
  };
  qs::MagnetometerSpec ms;
  ms.noise = Vec3::Constant(0.005), ms.seed = 2;
  auto fly = [&](Est& est, bool with_mag) {
    qs::Magnetometer mag(ms);
    for (int k = 0; k < 12000; ++k) {  // 60 s
      est.predict({Vec3(0, 0, g), bias}, dt);
      if (k % 2 == 1) est.correct({0.0, Vec3(0, 0, 1), Vec3::Zero()}, 2 * dt);
      if (with_mag && k % 4 == 3) est.correct_heading(mag.measure(R), ms.field_W);
    }
    return wrap(heading_of(quadcopter::quaternion_rotation_WB(Eigen::Vector4d(est.state().segment<4>(6)))) - yaw);
  };
  const qs::EstimatorGains gains;
  Est blind(gains, start(yaw), g), held(gains, start(yaw), g), turned(gains, start(yaw + 0.5), g);
  const double drift = fly(blind, false);
  INFO("heading error without a magnetometer " << drift << " rad, z bias estimate " << blind.gyro_bias()[2]);
  CHECK(std::abs(drift - 0.02 * 60.0) < 0.05);  // the bias integrated: 1.2 rad
  CHECK(std::abs(blind.gyro_bias()[2]) < 1e-6);  // and not seen
  const double err = fly(held, true);
  INFO("with it: " << err << " rad, z bias estimate " << held.gyro_bias()[2]);
  CHECK(std::abs(err) < 0.01);
  CHECK(held.gyro_bias()[2] == Approx(0.02).epsilon(0.05));
  CHECK(std::abs(fly(turned, true)) < 0.01);
  // The heading correction turns about z_W only: without the accelerometer's levelling (k_acc = 0)
  // and the velocity term, a level estimate turned by 0.5 rad stays level to rounding.
  qs::EstimatorGains heading_only;
  heading_only.k_acc = 0.0, heading_only.k_vel = 0.0;
  Est alone(heading_only, start(yaw + 0.5), g);
  CHECK(std::abs(fly(alone, true)) < 0.01);
  const Eigen::Vector4d q = alone.state().segment<4>(6);
  CHECK(quadcopter::quaternion_rotation_WB(q)(2, 2) > 1.0 - 1e-12);
  // A reading with no horizontal part (in the estimate's frame) carries no heading: the last
  // correction stops instead of turning the estimate on.
  Est stopped(heading_only, start(yaw + 0.3), g);
  stopped.correct_heading(R.transpose() * ms.field_W, ms.field_W);  // the 0.3 rad error's correction
  stopped.correct_heading(Vec3(0.0, 0.0, -0.45), ms.field_W);      // straight down: skipped, and it ends
  const double before = heading_of(quadcopter::quaternion_rotation_WB(Eigen::Vector4d(stopped.state().segment<4>(6))));
  for (int k = 0; k < 100; ++k) stopped.predict({Vec3(0, 0, g), Vec3::Zero()}, dt);
  CHECK(heading_of(quadcopter::quaternion_rotation_WB(Eigen::Vector4d(stopped.state().segment<4>(6)))) ==
        Approx(before).margin(1e-12));
  CHECK_THROWS_AS(held.correct_heading(Vec3(0.1, 0.0, -0.4), Vec3(0.0, 0.0, -0.45)), std::invalid_argument);
}
