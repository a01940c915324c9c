// Sensors (include/quadcopter/sensors/): quadcopter._core.Imu, PositionSensor and Magnetometer, which
// python/quadcopter/sensors.py names sensors.Imu, sensors.Position and sensors.Magnetometer and gives
// sample(model, trajectory); _imu_truth(model, t, x, u): the specific force and body rates along a
// trajectory, _attitude_truth(model, x): the attitudes R_WB; the
// complementary filter (ComplementaryEstimator) and SensedController, a controller flown on its estimate.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include <quadcopter/sensors/estimator.hpp>
#include <quadcopter/sensors/sensed_controller.hpp>
#include <quadcopter/sensors/sensors.hpp>

#include "bound_models.hpp"
#include "common.hpp"

namespace qcb {
namespace {

namespace qs = quadcopter::sensors;

/// An (n, 3) float array (or one (3,) row) as its rows; ValueError naming it otherwise.
Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> rows3(const py::handle& obj, const char* name) {
  const DoubleArray a = as_double_array(obj, name);
  if (!((a.ndim() == 2 && a.shape(1) == 3) || (a.ndim() == 1 && a.shape(0) == 3)))
    throw py::value_error(std::string(name) + " must have shape (n, 3) or (3,), got " + shape_of(a));
  require_finite(a.data(), a.size(), name);
  const py::ssize_t n = a.ndim() == 2 ? a.shape(0) : 1;
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(a.data(), n, 3);
}

qs::TriadNoise triad(double density, double walk, const py::object& bias, double range, const char* bias_name) {
  qs::TriadNoise n;
  n.noise_density = density, n.bias_random_walk = walk, n.range = range;
  n.bias = bias.is_none() ? Vec3::Zero().eval() : to_vector<3>(bias, bias_name);
  return n;
}

/// A (3,) from a number (every axis) or a (3,) array.
Vec3 per_axis(const py::handle& v, const char* name) {
  const DoubleArray a = as_double_array(v, name);
  if (a.ndim() == 0) return Vec3::Constant(a.data()[0]);
  return to_vector<3>(v, name);
}

qs::EstimatorGains gains_of(double k_acc, double k_vel, double k_bias, double k_pos, double k_v, double k_mag) {
  qs::EstimatorGains g;
  g.k_acc = k_acc, g.k_vel = k_vel, g.k_bias = k_bias, g.k_pos = k_pos, g.k_v = k_v, g.k_mag = k_mag;
  return g;
}

/// SensedController(model, controller, imu, position, ...) for model type M.
template <class M>
void def_sensed_init(py::class_<qs::SensedController, quadcopter::Controller>& c) {
  c.def(py::init([](const M& model, quadcopter::Controller& inner, const qs::Imu& imu, const qs::PositionSensor& pos,
                    const qs::Magnetometer* mag, double k_acc, double k_vel, double k_bias, double k_pos, double k_v,
                    double k_mag) {
          std::optional<qs::MagnetometerSpec> ms;
          if (mag) ms = mag->spec();
          return new qs::SensedController(model, inner, imu.spec(), pos.spec(),
                                          gains_of(k_acc, k_vel, k_bias, k_pos, k_v, k_mag), ms);
        }),
        py::arg("model"), py::arg("controller"), py::arg("imu"), py::arg("position"), py::kw_only(),
        py::arg("magnetometer") = py::none(), py::arg("k_acc") = 0.05, py::arg("k_vel") = 0.5, py::arg("k_bias") = 0.2,
        py::arg("k_pos") = 4.0, py::arg("k_v") = 4.0, py::arg("k_mag") = 1.0, py::keep_alive<1, 3>());
}

template <class M>
void def_attitude_truth(py::module_& m) {
  m.def(
      "_attitude_truth",
      [](const M&, const ArrayLike& x_obj) {
        const DoubleArray x = as_double_array(x_obj, "x");
        if (x.ndim() != 2 || x.shape(1) != M::kStates)
          throw py::value_error("_attitude_truth: need x (n, " + std::to_string(M::kStates) + "), got " + shape_of(x));
        require_finite(x.data(), x.size(), "x");
        const py::ssize_t n = x.shape(0);
        py::array_t<double> R({n, py::ssize_t(3), py::ssize_t(3)});
        double* o = R.mutable_data();
        for (py::ssize_t i = 0; i < n; ++i) {
          const typename M::State xi = Eigen::Map<const typename M::State>(x.data() + i * M::kStates);
          const Eigen::Matrix3d r = qs::RigidBody<M>::rotation_WB(xi);
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) o[9 * i + 3 * a + b] = r(a, b);
        }
        return R;
      },
      py::arg("model"), py::arg("x"), "The attitudes R_WB (n, 3, 3) of the states x (n, S) of the model.");
}

template <class M>
void def_imu_truth(py::module_& m) {
  m.def(
      "_imu_truth",
      [](const M& model, const ArrayLike& t_obj, const ArrayLike& x_obj, const ArrayLike& u_obj) {
        const DoubleArray t = as_double_array(t_obj, "t"), x = as_double_array(x_obj, "x"), u = as_double_array(u_obj, "u");
        if (t.ndim() != 1 || x.ndim() != 2 || u.ndim() != 2 || x.shape(0) != t.shape(0) || u.shape(0) != t.shape(0) ||
            x.shape(1) != M::kStates || u.shape(1) != 4)
          throw py::value_error("_imu_truth: need t (n,), x (n, " + std::to_string(M::kStates) + ") and u (n, 4), got " +
                                shape_of(t) + ", " + shape_of(x) + ", " + shape_of(u));
        require_finite(x.data(), x.size(), "x");
        require_finite(u.data(), u.size(), "u");
        const py::ssize_t n = t.shape(0);
        py::array_t<double> f({n, py::ssize_t(3)}), w({n, py::ssize_t(3)});
        double *fo = f.mutable_data(), *wo = w.mutable_data();
        for (py::ssize_t i = 0; i < n; ++i) {
          const typename M::State xi = Eigen::Map<const typename M::State>(x.data() + i * M::kStates);
          const Input ui = Eigen::Map<const Input>(u.data() + 4 * i);
          const qs::ImuReading r = qs::imu_truth(model, t.data()[i], xi, ui);
          for (int a = 0; a < 3; ++a) fo[3 * i + a] = r.accel[a], wo[3 * i + a] = r.gyro[a];
        }
        return py::make_tuple(f, w);
      },
      py::arg("model"), py::arg("t"), py::arg("x"), py::arg("u"),
      "The IMU's truth along samples (t, x, u): specific force f_B (n, 3) [m/s^2] and body rates w_B (n, 3) [rad/s].");
}

/// What the sensors read from a model's states: _attitude_truth and _imu_truth for model type M.
template <class M>
void def_truths(py::module_& m) {
  def_attitude_truth<M>(m);
  def_imu_truth<M>(m);
}

}  // namespace

void bind_sensors(py::module_& m) {
  py::class_<qs::Imu> imu(m, "Imu", R"doc(
An IMU: accelerometer (specific force, body frame [m/s^2]) and gyroscope (body rates [rad/s]).

Per axis, at period ``dt = 1 / rate``: ``y = clip(truth + bias + b_k + N / sqrt(dt) n_k, -range, range)``
with ``b_{k+1} = b_k + K sqrt(dt) m_k`` (``b_0 = 0``) and standard normal ``n_k, m_k`` (IEEE Std 952 /
Kalibr's noise model; docs/sensors.md): Allan deviation ``N / sqrt(tau)`` and ``K sqrt(tau / 3)``.
A drone at rest, level, reads ``+g`` on z. Seeded: the same seed, the same readings on every platform.

Parameters
----------
rate : float
    Samples per second [Hz], > 0.
accel_noise_density, gyro_noise_density : float
    N [(m/s^2)/sqrt(Hz)], [(rad/s)/sqrt(Hz)], >= 0.
accel_bias_random_walk, gyro_bias_random_walk : float
    K [(m/s^3)/sqrt(Hz)], [(rad/s^2)/sqrt(Hz)], >= 0.
accel_bias, gyro_bias : array_like (3,), optional
    Constant biases [m/s^2], [rad/s].
accel_range, gyro_range : float
    Saturation [m/s^2], [rad/s], > 0 (inf: none).
seed : int
)doc");
  imu.def(py::init([](double rate, double and_d, double akw, const py::object& ab, double ar, double gnd, double gkw,
                      const py::object& gb, double gr, std::uint64_t seed) {
            qs::ImuSpec s;
            s.rate = rate, s.seed = seed;
            s.accel = triad(and_d, akw, ab, ar, "accel_bias");
            s.gyro = triad(gnd, gkw, gb, gr, "gyro_bias");
            return qs::Imu(s);  // std::invalid_argument: ValueError (pybind11)
          }),
          py::kw_only(), py::arg("rate") = 200.0, py::arg("accel_noise_density") = 0.0,
          py::arg("accel_bias_random_walk") = 0.0, py::arg("accel_bias") = py::none(),
          py::arg("accel_range") = std::numeric_limits<double>::infinity(), py::arg("gyro_noise_density") = 0.0,
          py::arg("gyro_bias_random_walk") = 0.0, py::arg("gyro_bias") = py::none(),
          py::arg("gyro_range") = std::numeric_limits<double>::infinity(), py::arg("seed") = 0)
      .def_property_readonly("rate", [](const qs::Imu& s) { return s.spec().rate; })
      .def_property_readonly("period", &qs::Imu::period)
      .def_property_readonly("seed", [](const qs::Imu& s) { return s.spec().seed; })
      .def_property_readonly("accel_bias", [](const qs::Imu& s) { return Vec3(s.accel_bias()); },
                             "The accelerometer's total bias now (constant + walk) [m/s^2].")
      .def_property_readonly("gyro_bias", [](const qs::Imu& s) { return Vec3(s.gyro_bias()); },
                             "The gyroscope's total bias now (constant + walk) [rad/s].")
      .def("reset", &qs::Imu::reset, "Back to the first sample of the seed's sequence.")
      .def(
          "measure",
          [](qs::Imu& self, const ArrayLike& f_obj, const ArrayLike& w_obj) -> py::tuple {
            const auto f = rows3(f_obj, "f_B"), w = rows3(w_obj, "w_B");
            if (f.rows() != w.rows())
              throw py::value_error("f_B and w_B must have the same number of rows, got " + std::to_string(f.rows()) +
                                    " and " + std::to_string(w.rows()));
            Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> a(f.rows(), 3), g(f.rows(), 3);
            for (Eigen::Index i = 0; i < f.rows(); ++i) {
              const qs::ImuReading r = self.measure(f.row(i).transpose(), w.row(i).transpose());
              a.row(i) = r.accel.transpose();
              g.row(i) = r.gyro.transpose();
            }
            if (py::array(f_obj).ndim() == 1) return py::make_tuple(Vec3(a.row(0).transpose()), Vec3(g.row(0).transpose()));
            return py::make_tuple(to_numpy(std::move(a)), to_numpy(std::move(g)));
          },
          py::arg("f_B"), py::arg("w_B"), R"doc(
The next readings of the true specific force ``f_B`` and body rates ``w_B`` (body frame): one
sample per row, consecutive samples ``1 / rate`` apart. Returns ``(accel, gyro)`` of the same shape.
)doc");

  py::class_<qs::PositionSensor> pos(m, "PositionSensor", R"doc(
A position and velocity sensor (motion capture, GNSS-like), world frame, with latency.

The reading at time t reports the truth of ``t - latency`` (interpolated linearly between the sensor's
own samples) plus independent Gaussian noise of standard deviation ``position_noise`` [m] and
``velocity_noise`` [m/s] per axis. Seeded.

Parameters
----------
rate : float
    [Hz], > 0.
position_noise, velocity_noise : float or array_like (3,)
    Standard deviations per world axis, >= 0.
latency : float
    [s], >= 0.
seed : int
)doc");
  pos.def(py::init([](double rate, const py::object& pn, const py::object& vn, double latency, std::uint64_t seed) {
            qs::PositionSpec s;
            s.rate = rate, s.latency = latency, s.seed = seed;
            s.position_noise = per_axis(pn, "position_noise");
            s.velocity_noise = per_axis(vn, "velocity_noise");
            return qs::PositionSensor(s);
          }),
          py::kw_only(), py::arg("rate") = 50.0, py::arg("position_noise") = 0.0, py::arg("velocity_noise") = 0.0,
          py::arg("latency") = 0.0, py::arg("seed") = 0)
      .def_property_readonly("rate", [](const qs::PositionSensor& s) { return s.spec().rate; })
      .def_property_readonly("period", &qs::PositionSensor::period)
      .def_property_readonly("latency", [](const qs::PositionSensor& s) { return s.spec().latency; })
      .def_property_readonly("seed", [](const qs::PositionSensor& s) { return s.spec().seed; })
      .def("reset", &qs::PositionSensor::reset, "Back to the start: no history, the seed's first draw.")
      .def(
          "measure",
          [](qs::PositionSensor& self, const ArrayLike& t_obj, const ArrayLike& p_obj, const ArrayLike& v_obj) {
            const DoubleArray t = as_double_array(t_obj, "t");
            if (t.ndim() > 1) throw py::value_error("t must be a number or a 1-D array [s], got shape " + shape_of(t));
            const auto p = rows3(p_obj, "position"), v = rows3(v_obj, "velocity");
            const py::ssize_t n = t.ndim() == 0 ? 1 : t.shape(0);
            if (p.rows() != n || v.rows() != n)
              throw py::value_error("t, position and velocity must have the same number of samples");
            Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor> out(n, 7);
            out.setConstant(std::numeric_limits<double>::quiet_NaN());
            for (py::ssize_t i = 0; i < n; ++i)
              if (const auto r = self.measure(t.data()[i], p.row(i).transpose(), v.row(i).transpose()))
                out.row(i) << r->t_measured, r->position.transpose(), r->velocity.transpose();
            return to_numpy(std::move(out));
          },
          py::arg("t"), py::arg("position"), py::arg("velocity"), R"doc(
Stores the truth of times ``t`` (increasing) and returns the readings, shape (n, 7): the time each
describes (``t - latency``), position (3) and velocity (3); rows of NaN before the sensor has seen
``t - latency``.
)doc");

  py::class_<qs::Magnetometer> mag(m, "Magnetometer", R"doc(
A three-axis magnetometer: the Earth's field seen from the body, ``R_WB^T field_W + bias + noise``
(body frame [gauss]). Its horizontal part is the heading reference that makes the yaw observable:
``ComplementaryEstimator.correct_heading`` and ``SensedController(..., magnetometer=)`` fuse it. Seeded.

Parameters
----------
rate : float
    [Hz], > 0.
field_W : array_like (3,)
    The field, world frame [gauss] (default: 0.2 G along x_W, 0.45 G down); its horizontal part (x, y)
    must not be zero.
noise : float or array_like (3,)
    Standard deviation per body axis [gauss], >= 0.
bias : array_like (3,), optional
    Constant (hard-iron) offset, body frame [gauss].
seed : int
)doc");
  mag.def(py::init([](double rate, const py::object& field, const py::object& noise, const py::object& bias,
                      std::uint64_t seed) {
            qs::MagnetometerSpec s;
            s.rate = rate, s.seed = seed;
            if (!field.is_none()) s.field_W = to_vector<3>(field, "field_W");
            s.noise = per_axis(noise, "noise");
            if (!bias.is_none()) s.bias = to_vector<3>(bias, "bias");
            return qs::Magnetometer(s);
          }),
          py::kw_only(), py::arg("rate") = 50.0, py::arg("field_W") = py::none(), py::arg("noise") = 0.0,
          py::arg("bias") = py::none(), py::arg("seed") = 0)
      .def_property_readonly("rate", [](const qs::Magnetometer& s) { return s.spec().rate; })
      .def_property_readonly("period", &qs::Magnetometer::period)
      .def_property_readonly("field_W", [](const qs::Magnetometer& s) { return Vec3(s.spec().field_W); })
      .def_property_readonly("noise", [](const qs::Magnetometer& s) { return Vec3(s.spec().noise); },
                             "Standard deviation per body axis [gauss].")
      .def_property_readonly("bias", [](const qs::Magnetometer& s) { return Vec3(s.spec().bias); },
                             "Constant (hard-iron) offset, body frame [gauss].")
      .def_property_readonly("seed", [](const qs::Magnetometer& s) { return s.spec().seed; })
      .def("reset", &qs::Magnetometer::reset, "Back to the first sample of the seed's sequence.")
      .def(
          "measure",
          [](qs::Magnetometer& self, const ArrayLike& R_obj) -> py::object {
            const DoubleArray R = as_double_array(R_obj, "R_WB");
            if (!((R.ndim() == 2 && R.shape(0) == 3 && R.shape(1) == 3) ||
                  (R.ndim() == 3 && R.shape(1) == 3 && R.shape(2) == 3)))
              throw py::value_error("R_WB must have shape (3, 3) or (n, 3, 3), got " + shape_of(R));
            require_finite(R.data(), R.size(), "R_WB");
            const py::ssize_t n = R.ndim() == 2 ? 1 : R.shape(0);
            Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> out(n, 3);
            for (py::ssize_t i = 0; i < n; ++i)
              out.row(i) = self.measure(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data() + 9 * i))
                               .transpose();
            if (R.ndim() == 2) return py::cast(Vec3(out.row(0).transpose()));
            return to_numpy(std::move(out));
          },
          py::arg("R_WB"), R"doc(
The next readings at the attitudes ``R_WB`` (body to world), (3, 3) or (n, 3, 3): one sample each,
consecutive samples ``1 / rate`` apart. Returns (3,) or (n, 3) [gauss], body frame.
)doc");

  using State13 = qs::ComplementaryEstimator::State13;
  py::class_<qs::ComplementaryEstimator> est(m, "ComplementaryEstimator", R"doc(
A complementary filter: Mahony's attitude filter with gyro-bias estimation (levelled by the
accelerometer, ``k_acc``, and turned by the velocity innovation, ``k_vel``) and strapdown translation
pulled by position and velocity readings (``k_pos``, ``k_v``). include/quadcopter/sensors/estimator.hpp,
docs/sensors.md. The yaw is not observable from the IMU and a position sensor (a gyro bias about z_B
drifts it): ``correct_heading`` fuses a magnetometer's reading (``k_mag``), which makes it so.

Parameters
----------
x0 : array_like (13,)
    The starting estimate: x y z vx vy vz qw qx qy qz p q r (unit quaternion).
g : float
    Gravity [m/s^2].
k_acc, k_vel, k_bias, k_pos, k_v, k_mag : float
    Gains, >= 0: [rad/s], [rad/m], [1/s], [1/s], [1/s], [rad/s].
)doc");
  est.def(py::init([](const ArrayLike& x0, double g, double k_acc, double k_vel, double k_bias, double k_pos, double k_v,
                      double k_mag) {
            const State13 x = to_vector<13>(x0, "x0");
            return qs::ComplementaryEstimator(gains_of(k_acc, k_vel, k_bias, k_pos, k_v, k_mag), x, g);
          }),
          py::arg("x0"), py::kw_only(), py::arg("g") = 9.81, py::arg("k_acc") = 0.05, py::arg("k_vel") = 0.5,
          py::arg("k_bias") = 0.2, py::arg("k_pos") = 4.0, py::arg("k_v") = 4.0, py::arg("k_mag") = 1.0)
      .def(
          "predict",
          [](qs::ComplementaryEstimator& self, const ArrayLike& accel, const ArrayLike& gyro, double dt) {
            self.predict(qs::ImuReading{to_vector<3>(accel, "accel"), to_vector<3>(gyro, "gyro")}, dt);
          },
          py::arg("accel"), py::arg("gyro"), py::arg("dt"), "Advances the estimate by one IMU sample, dt [s] after the last.")
      .def(
          "correct",
          [](qs::ComplementaryEstimator& self, const ArrayLike& position, const ArrayLike& velocity, double period) {
            self.correct(qs::PositionReading{0.0, to_vector<3>(position, "position"), to_vector<3>(velocity, "velocity")},
                         period);
          },
          py::arg("position"), py::arg("velocity"), py::arg("period"),
          "Fuses one position/velocity reading (world frame), period [s] after the last.")
      .def(
          "correct_heading",
          [](qs::ComplementaryEstimator& self, const ArrayLike& m_B, const ArrayLike& field_W) {
            self.correct_heading(to_vector<3>(m_B, "m_B"), to_vector<3>(field_W, "field_W"));
          },
          py::arg("m_B"), py::arg("field_W"),
          "Fuses one magnetometer reading m_B (body frame) of the world field field_W: the heading correction\n"
          "(about z_W only, gain k_mag) until the next reading.")
      .def("state", [](const qs::ComplementaryEstimator& self) { return State13(self.state()); },
           "The estimate (13,): x y z vx vy vz qw qx qy qz p q r.")
      .def_property_readonly("gyro_bias", [](const qs::ComplementaryEstimator& self) { return Vec3(self.gyro_bias()); });

  py::class_<qs::SensedController, quadcopter::Controller> sensed(m, "SensedController", py::is_final(), R"doc(
A controller flown on the estimated state (software in the loop): at each sample it reads the IMU
from the model's truth, advances a ComplementaryEstimator, reads the position sensor when due and
fuses it, and returns the inner controller's command at the estimate. It has memory: simulate it with
sampled control every ``control_dt = imu.period``. The sensors start from their seeds (copies of
``imu`` and ``position``'s settings, not of their state); the estimate starts at the true state of
the first sample. ``history()`` gives the estimate of every sample. A second run needs ``reset()``
first (sensors, estimator, history and inner controller back to their start); without it the first
sample is refused with a ValueError that says so.

Parameters
----------
model : NewtonEuler, NewtonEulerQuaternion, or either with wind
    The model flown (its derivative gives the accelerometer's truth).
controller : Controller
    The inner controller (kept alive by this one).
imu : sensors.Imu
position : sensors.Position
magnetometer : sensors.Magnetometer, optional
    Read at its own rate and fused by ``correct_heading``: the heading (and the z gyro bias) become
    observable.
k_acc, k_vel, k_bias, k_pos, k_v, k_mag : float
    The estimator's gains (ComplementaryEstimator).
)doc");
  for_each_model([&](auto bound) {
    using B = decltype(bound);
    if constexpr (B::kSensed) def_sensed_init<typename B::Model>(sensed);
  });
  sensed.def(
      "history",
      [](const qs::SensedController& self) {
        const auto& h = self.history();
        Eigen::VectorXd t(static_cast<Eigen::Index>(h.size()));
        Eigen::Matrix<double, Eigen::Dynamic, 13, Eigen::RowMajor> x(static_cast<Eigen::Index>(h.size()), 13);
        for (std::size_t k = 0; k < h.size(); ++k) {
          t[static_cast<Eigen::Index>(k)] = h[k].first;
          x.row(static_cast<Eigen::Index>(k)) = h[k].second.transpose();
        }
        return py::make_tuple(to_numpy(std::move(t)), to_numpy(std::move(x)));
      },
      "(t (n,), x (n, 13)): the time and the estimate of every sample so far.");
  sensed.def_property_readonly(
      "gyro_bias",
      [](const qs::SensedController& self) -> py::object {
        if (const auto* e = self.estimator()) return py::cast(Vec3(e->gyro_bias()));
        return py::none();
      },
      "The estimator's gyro bias now [rad/s] (None before the first sample).");

  for_each_model([&](auto bound) {
    using B = decltype(bound);
    if constexpr (B::kSensors) def_truths<typename B::Model>(m);
  });
}

}  // namespace qcb
