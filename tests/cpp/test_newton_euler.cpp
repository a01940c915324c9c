#include <random>

#include "test_support.hpp"

using namespace qct;
namespace idx = quadcopter::idx;  // not using-declarations: a unity group would see them in its later sources

TEST_CASE("Hover at omega_h = sqrt(m g / 4 k) is an equilibrium", "[newton_euler]") {
  const NewtonEuler<double> model;
  for (double yaw : {0.0, 0.8, -2.5}) {
    const State x = model.hover_state(Eigen::Vector3d(1.0, -2.0, 3.0), yaw);
    CHECK(model.derivative(x, model.hover_input()).lpNorm<Eigen::Infinity>() < 1e-14);
  }
}

TEST_CASE("Free fall with the rotors off: g less linear drag, exact solution", "[newton_euler]") {
  const NewtonEuler<double> model;
  const auto& p = model.params();
  State x = State::Zero();
  x[quadcopter::idx::vz] = -3.0;
  const State xd = model.derivative(x, Input::Zero());
  CHECK(xd[quadcopter::idx::vz] == Approx(-p.g + p.Az * 3.0 / p.m).epsilon(1e-15));
  // Integrated for 2 s, v_z(t) = -(m g / Az)(1 - e^{-Az t / m}) + v0 e^{-Az t / m}.
  x.setZero();
  const double h = 1e-3;
  for (int i = 0; i < 2000; ++i) x = quadcopter::rk4_step(model, x, Input::Zero(), h);
  const double tau = p.m / p.Az, t = 2.0;
  const double vz = -(p.g * tau) * (1 - std::exp(-t / tau));
  const double z = -(p.g * tau) * (t - tau * (1 - std::exp(-t / tau)));
  CHECK(x[quadcopter::idx::vz] == Approx(vz).epsilon(1e-11));
  CHECK(x[quadcopter::idx::z] == Approx(z).epsilon(1e-11));
  CHECK(x.head<2>().norm() == 0.0);
  CHECK(x.tail<6>().norm() == 0.0);
}

TEST_CASE("Single-rotor changes move the vehicle as Luukkonen section 3 describes", "[newton_euler]") {
  const NewtonEuler<double> model;
  const double wh = quadcopter::hover_speed(model.params()), d = 20.0;
  auto fly = [&](const Input& u, double seconds) {
    State x = model.hover_state();
    for (int i = 0; i < static_cast<int>(seconds / 1e-3); ++i) x = quadcopter::rk4_step(model, x, u, 1e-3);
    return x;
  };
  SECTION("all rotors up: climb") {
    const State x = fly(Input::Constant(wh + d), 0.3);
    CHECK(x[quadcopter::idx::z] > 0.01);
    CHECK(x.segment<3>(idx::phi).norm() < 1e-12);
  }
  SECTION("rotor 4 up, rotor 2 down: positive roll, accelerating towards -y") {
    const State x = fly(Input(wh, wh - d, wh, wh + d), 0.3);
    CHECK(x[idx::phi] > 0.05);
    CHECK(x[quadcopter::idx::vy] < 0);
    // Only a faint pitch: (w_h +- d)^2 leaves a small yaw torque 2 b d^2 whose r couples through p r.
    CHECK(std::abs(x[idx::theta]) < 1e-2 * x[idx::phi]);
    CHECK(std::abs(x[quadcopter::idx::vx]) < 1e-2 * std::abs(x[quadcopter::idx::vy]));
  }
  SECTION("rotor 3 up, rotor 1 down: positive pitch, accelerating towards +x") {
    const State x = fly(Input(wh - d, wh, wh + d, wh), 0.3);
    CHECK(x[idx::theta] > 0.05);
    CHECK(x[quadcopter::idx::vx] > 0);
    CHECK(std::abs(x[idx::phi]) < 1e-2 * x[idx::theta]);
  }
  SECTION("rotors 1 and 3 up, 2 and 4 down: positive yaw, no tilt") {
    const State x = fly(Input(wh + d, wh - d, wh + d, wh - d), 0.3);
    CHECK(x[idx::psi] > 0.01);
    CHECK(x.segment<2>(idx::phi).norm() < 1e-12);
  }
}

TEST_CASE("Torque-free spin conserves rotational energy and |I w_B| (gyroscopic term off)", "[newton_euler]") {
  Params<double> p = free_body_params();
  p.Ixx = 4.0e-3;  // an asymmetric body, so the motion is not trivial
  p.Iyy = 6.0e-3;
  const NewtonEuler<double> model(p);
  const Eigen::Vector3d I(p.Ixx, p.Iyy, p.Izz);
  State x = State::Zero();
  x.segment<3>(quadcopter::idx::body_rates) << 0.3, 4.0, 0.2;  // near the unstable intermediate axis
  const Input u = Input::Constant(300.0);                       // equal speeds: thrust but no torque
  auto energy = [&](const State& s) { return 0.5 * s.tail<3>().cwiseProduct(I).dot(s.tail<3>()); };
  auto momentum = [&](const State& s) { return s.tail<3>().cwiseProduct(I).norm(); };
  const double E0 = energy(x), L0 = momentum(x);
  double max_dE = 0, max_dL = 0;
  for (int i = 0; i < 5000; ++i) {  // 5 s at h = 1 ms; the intermediate-axis flip happens inside
    x = quadcopter::rk4_step(model, x, u, 1e-3);
    max_dE = std::max(max_dE, std::abs(energy(x) - E0) / E0);
    max_dL = std::max(max_dL, std::abs(momentum(x) - L0) / L0);
  }
  CHECK(max_dE < 1e-9);
  CHECK(max_dL < 1e-9);
}

TEST_CASE("With rotor momentum h_B the total |I w_B + h_B| is conserved only with the corrected gyroscopic sign (erratum E2)",
          "[newton_euler][errata]") {
  Params<double> p = free_body_params();
  p.I_M = 3.357e-5;
  p.Ixx = 4.0e-3;
  p.Iyy = 6.0e-3;
  const NewtonEuler<double> model(p);
  const Eigen::Vector3d I(p.Ixx, p.Iyy, p.Izz);
  const double spin_sum = 400.0;  // net rotor speed about +z_B [rad/s], torque-free
  const quadcopter::Wrench<double> zero{0.0, Eigen::Vector3d::Zero()};
  const Eigen::Vector3d h_B(0, 0, p.I_M * spin_sum);

  // Right-hand side with the printed eq. (11) sign: I w_dot = tau - w x I w + w x h_B.
  auto printed_rates = [&](const Eigen::Vector3d& w) -> Eigen::Vector3d {
    return (-w.cross(I.cwiseProduct(w)) + w.cross(h_B)).cwiseQuotient(I);
  };
  Eigen::Vector3d w_printed(1.0, -0.6, 0.8);
  State x = State::Zero();
  x.tail<3>() = w_printed;
  auto H = [&](const Eigen::Vector3d& w) { return (I.cwiseProduct(w) + h_B).norm(); };
  auto E = [&](const Eigen::Vector3d& w) { return 0.5 * w.dot(I.cwiseProduct(w)); };
  const double H0 = H(w_printed), E0 = E(w_printed);
  const double h = 1e-3;
  double drift_ours = 0, drift_printed = 0, drift_E = 0;
  for (int i = 0; i < 3000; ++i) {
    // RK4 of our model through the wrench entry point.
    auto f = [&](const State& s) { return model.derivative_from_wrench(s, zero, spin_sum); };
    const State k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2), k4 = f(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const Eigen::Vector3d a1 = printed_rates(w_printed), a2 = printed_rates(w_printed + h / 2 * a1),
                          a3 = printed_rates(w_printed + h / 2 * a2), a4 = printed_rates(w_printed + h * a3);
    w_printed += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    drift_ours = std::max(drift_ours, std::abs(H(x.tail<3>()) - H0) / H0);
    drift_E = std::max(drift_E, std::abs(E(x.tail<3>()) - E0) / E0);
    drift_printed = std::max(drift_printed, std::abs(H(w_printed) - H0) / H0);
  }
  CHECK(drift_ours < 1e-9);
  CHECK(drift_E < 1e-9);  // the gyroscopic torque does no work
  CHECK(drift_printed > 1e-3);
}

TEST_CASE("derivative_from_wrench equals the Newton-Euler laws written as vectors", "[newton_euler]") {
  // An independent statement of eq. (10), (11), (21) and (4) with Eigen's rotations, driven by
  // arbitrary wrenches and spin sums (not only those of some rotor speeds):
  //   m a = R_WB e3 T - m g e3 - A v,   I w_dot = tau - w x (I w) - w x (0, 0, I_M spin),   w = W eta_dot
  Params<double> p;
  p.Ixx = 4.0e-3;  // asymmetric, so every inertia term matters
  const NewtonEuler<double> model(p);
  const Eigen::Vector3d I(p.Ixx, p.Iyy, p.Izz), A(p.Ax, p.Ay, p.Az);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    State x;
    for (int i = 0; i < 12; ++i) x[i] = 2.0 * u(gen);
    x[idx::theta] = 1.2 * u(gen);  // away from the singularity
    quadcopter::Wrench<double> wr;
    wr.thrust = 6.0 * (1.0 + u(gen));
    wr.tau_B = Eigen::Vector3d(0.1 * u(gen), 0.1 * u(gen), 0.02 * u(gen));
    const double spin = 300.0 * u(gen);
    const State xd = model.derivative_from_wrench(x, wr, spin);

    const double ph = x[idx::phi], th = x[idx::theta], ps = x[idx::psi];
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(ps, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(ph, Eigen::Vector3d::UnitX())).toRotationMatrix();
    const Eigen::Vector3d v = x.segment<3>(3), w = x.tail<3>();
    const Eigen::Vector3d a = R.col(2) * wr.thrust / p.m - p.g * Eigen::Vector3d::UnitZ() - A.cwiseProduct(v) / p.m;
    const Eigen::Vector3d wdot =
        (wr.tau_B - w.cross(I.cwiseProduct(w)) - w.cross(Eigen::Vector3d(0, 0, p.I_M * spin))).cwiseQuotient(I);
    Eigen::Matrix3d W;  // w_B = W eta_dot, eq. (4)
    W << 1, 0, -std::sin(th), 0, std::cos(ph), std::cos(th) * std::sin(ph), 0, -std::sin(ph), std::cos(th) * std::cos(ph);
    const Eigen::Vector3d eta_dot = W.partialPivLu().solve(w);
    INFO("trial " << trial);
    CHECK(rel_err(Eigen::Vector3d(xd.head<3>()), v) == 0.0);
    CHECK(rel_err(Eigen::Vector3d(xd.segment<3>(3)), a) < 1e-14);
    CHECK(rel_err(Eigen::Vector3d(xd.segment<3>(idx::phi)), eta_dot) < 1e-13);
    CHECK(rel_err(Eigen::Vector3d(xd.tail<3>()), wdot) < 1e-14);
  }
  // derivative() is this law with the rotor-speed wrench of eq. (6)-(8) (tested in test_rotors.cpp).
  const Input om(610, 590, 640, 625);
  CHECK(rel_err(model.derivative(generic_state(), om),
                model.derivative_from_wrench(generic_state(), quadcopter::rotor_wrench(p, om),
                                             quadcopter::rotor_spin_sum(p, om))) == 0.0);
}
