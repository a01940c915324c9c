// Euler-Lagrange vs Newton-Euler equivalence, the Coriolis matrix of eq. (19), and Tang-Phelps.
#include <random>

#include "test_support.hpp"

using namespace qct;
using quadcopter::EulerLagrange;
using quadcopter::TangPhelps;
using Vec3 = Eigen::Vector3d;
using quadcopter::EulerTrig;
using quadcopter::Matrix3;

namespace {
State random_state(std::mt19937& gen) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  State x;
  for (int i = 0; i < 12; ++i) x[i] = 2.0 * U(gen);
  x[quadcopter::idx::theta] = 1.3 * U(gen);  // stay away from +-90 deg
  return x;
}
}  // namespace

TEST_CASE("Euler-Lagrange and Newton-Euler give the same motion on random states", "[models][euler_lagrange]") {
  Params<double> p;
  p.Ixx = 4.0e-3;  // asymmetric, so every inertia term is exercised
  const NewtonEuler<double> ne(p);
  const EulerLagrange<double> el(p);
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> W(500.0, 750.0);
  for (int trial = 0; trial < 200; ++trial) {
    const State x = random_state(gen);
    const Input u(W(gen), W(gen), W(gen), W(gen));
    const State f_ne = ne.derivative(x, u);
    const State y = quadcopter::to_euler_lagrange_state(x);
    const State f_el = el.derivative(y, u);
    // Translation and Euler-angle rates agree directly.
    CHECK((f_el.head<9>() - f_ne.head<9>()).norm() <= 1e-12 * std::max(1.0, f_ne.head<9>().norm()));
    // eta_ddot from Newton-Euler: d/dt (W^-1 w_B) = (d/dt W^-1) w_B + W^-1 w_B_dot.
    const Vec3 eta = x.segment<3>(6), eta_dot = y.tail<3>();
    const Vec3 eta_ddot = quadcopter::body_to_euler_rates_dot(eta, eta_dot) * x.tail<3>() +
                          quadcopter::body_to_euler_rates(eta) * f_ne.tail<3>();
    INFO("trial " << trial);
    CHECK((f_el.tail<3>() - eta_ddot).norm() <= 1e-9 * std::max(1.0, eta_ddot.norm()));
  }
}

TEST_CASE("Integrated Euler-Lagrange and Newton-Euler trajectories coincide", "[models][euler_lagrange]") {
  const NewtonEuler<double> ne;
  const EulerLagrange<double> el;
  State x = generic_state();
  State y = quadcopter::to_euler_lagrange_state(x);
  const Input u(630, 605, 612, 640);
  for (int i = 0; i < 1000; ++i) {
    x = quadcopter::rk4_step(ne, x, u, 1e-3);
    y = quadcopter::rk4_step(el, y, u, 1e-3);
  }
  CHECK(rel_err(quadcopter::to_newton_euler_state(y), x) < 1e-9);
}

TEST_CASE("The printed eq. (18)/(20) with tau_B instead of W^T tau_B disagrees with Newton-Euler (erratum E8)",
          "[models][euler_lagrange][errata]") {
  const Params<double> p;
  const EulerLagrange<double> el(p);
  const NewtonEuler<double> ne(p);
  State x = generic_state();
  const Input u(640, 600, 615, 650);
  const State y = quadcopter::to_euler_lagrange_state(x);
  const EulerTrig<double> c(Vec3(y.segment<3>(6)));
  const Vec3 eta_dot = y.tail<3>();
  const auto w = quadcopter::rotor_wrench(p, u);
  // The printed form, gyroscopic term mapped the same way so only the torque mapping differs.
  const Vec3 w_B = quadcopter::euler_rates_to_body(Vec3(y.segment<3>(6))) * eta_dot;
  const double h = p.I_M * quadcopter::rotor_spin_sum(p, u);
  const Vec3 gyro(-h * w_B[1], h * w_B[0], 0);
  const Matrix3<double> W = quadcopter::euler_rates_to_body(Vec3(y.segment<3>(6)));
  const Vec3 printed = el.inertia_matrix(c).inverse() * (w.tau_B + W.transpose() * gyro - el.coriolis_matrix(c, eta_dot) * eta_dot);
  const Vec3 eta = x.segment<3>(6);
  const Vec3 truth = quadcopter::body_to_euler_rates_dot(eta, eta_dot) * x.tail<3>() +
                     quadcopter::body_to_euler_rates(eta) * ne.derivative(x, u).tail<3>();
  CHECK((el.derivative(y, u).tail<3>() - truth).norm() < 1e-9 * truth.norm());
  CHECK((printed - truth).norm() > 0.05 * truth.norm());
}

TEST_CASE("C(eta, eta_dot) eta_dot of eq. (19) is the Coriolis vector of the Lagrangian", "[models][euler_lagrange]") {
  Params<double> p;
  p.Ixx = 4.0e-3;
  p.Iyy = 6.0e-3;
  const EulerLagrange<double> el(p);
  std::mt19937 gen(7);
  for (int trial = 0; trial < 50; ++trial) {
    const State x = random_state(gen);
    const Vec3 eta = x.segment<3>(6), ed = x.tail<3>();
    const double h = 1e-6;
    auto J = [&](const Vec3& e) { return el.inertia_matrix(EulerTrig<double>(e)); };
    const Matrix3<double> Jdot = (J(eta + h * ed) - J(eta - h * ed)) / (2 * h);
    Vec3 grad;
    for (int k = 0; k < 3; ++k) {
      Vec3 e = Vec3::Zero();
      e[k] = h;
      grad[k] = (ed.dot(J(eta + e) * ed) - ed.dot(J(eta - e) * ed)) / (2 * h);
    }
    const Vec3 truth = Jdot * ed - 0.5 * grad;
    CHECK((el.coriolis_matrix(EulerTrig<double>(eta), ed) * ed - truth).norm() < 1e-8 * std::max(1e-3, truth.norm()));
  }
}

TEST_CASE("Euler-Lagrange torque-free motion conserves the Lagrangian energy", "[models][euler_lagrange]") {
  Params<double> p = free_body_params();
  p.Ixx = 4.0e-3;
  p.Iyy = 6.0e-3;
  const EulerLagrange<double> el(p);
  State y = State::Zero();
  y.tail<3>() << 0.4, -0.3, 3.0;
  auto energy = [&](const State& s) {
    return 0.5 * s.tail<3>().dot(el.inertia_matrix(EulerTrig<double>(Vec3(s.segment<3>(6)))) * s.tail<3>());
  };
  const double E0 = energy(y);
  const Input u = Input::Constant(300.0);
  double drift = 0;
  for (int i = 0; i < 2000; ++i) {
    y = quadcopter::rk4_step(el, y, u, 1e-3);
    drift = std::max(drift, std::abs(energy(y) - E0) / E0);
  }
  CHECK(drift < 1e-9);
}

TEST_CASE("Tang-Phelps 3-1-3 rotation is Rz(psi) Rx(theta) Rz(phi) and orthonormal", "[models][tang_phelps]") {
  const Vec3 eta(0.4, 0.7, -1.2);
  const Matrix3<double> R = TangPhelps<double>::rotation(eta);
  const Matrix3<double> ref = (Eigen::AngleAxisd(eta[2], Vec3::UnitZ()) * Eigen::AngleAxisd(eta[1], Vec3::UnitX()) *
                               Eigen::AngleAxisd(eta[0], Vec3::UnitZ())).toRotationMatrix();
  CHECK((R - ref).norm() < 1e-14);
  CHECK((R.transpose() * R - Matrix3<double>::Identity()).norm() < 1e-14);
  // The matrix printed in section 1.2 lacks "+ C_phi S_psi" in entry (2,1): not a rotation (erratum TP2).
  Matrix3<double> printed = R;
  printed(1, 0) -= std::cos(eta[0]) * std::sin(eta[2]);
  CHECK((printed.transpose() * printed - Matrix3<double>::Identity()).norm() > 0.1);
}

TEST_CASE("Tang-Phelps model: hover equilibrium, torque signs, and its eq. (10) rate matrix", "[models][tang_phelps]") {
  const TangPhelps<double> tp;
  const auto& p = tp.params();
  State x = State::Zero();
  x[1] = 1.0;
  x[8] = M_PI / 4;  // the paper's initial condition is itself a hover equilibrium
  CHECK(tp.derivative(x, tp.hover_input()).norm() < 1e-13);
  const double wh = tp.hover_input()[0], d = 10;
  CHECK(tp.derivative(State::Zero().eval(), Input(wh + d, wh, wh - d, wh))[9] > 0);   // rotor 1 up: omega_x
  CHECK(tp.derivative(State::Zero().eval(), Input(wh, wh + d, wh, wh - d))[10] > 0);  // rotor 2 up: omega_y
  CHECK(tp.derivative(State::Zero().eval(), Input(wh + d, wh - d, wh + d, wh - d))[11] > 0);
  // Eq. (10) as printed, rows 1-2 and the corrected row 3 ("+" restored), equals W^-1 of ZYX angles.
  const State g = generic_state();
  const double sp = std::sin(g[6]), cp = std::cos(g[6]), st = std::sin(g[7]), ct = std::cos(g[7]);
  const double den = sp * sp * ct / cp + cp * ct;
  const double x11 = g[10], x12 = g[11];
  const State f = tp.derivative(g, tp.hover_input());
  CHECK(f[6] == Approx(g[9] + x11 * sp * st / (den * cp) + x12 * st / den).epsilon(1e-13));
  CHECK(f[7] == Approx(x11 / cp * (1 - sp * sp * ct / (den * cp)) - x12 * sp * ct / (den * cp)).epsilon(1e-13));
  CHECK(f[8] == Approx(x11 * sp / (den * cp) + x12 / den).epsilon(1e-13));
  const double printed_row3 = x11 * sp / (den * cp) + x12 / (sp * sp * ct / cp * cp * ct);  // erratum TP4
  CHECK(std::abs(printed_row3 - f[8]) > 0.1 * std::abs(f[8]));
  (void)p;
}

TEST_CASE("Tang-Phelps: the ZYX rate matrix does not fit the 3-1-3 rotation (erratum TP3)", "[models][tang_phelps][errata]") {
  // For a consistent attitude parameterisation, R_dot = R [w_B]x along eta_dot = C^-1 w_B.
  const TangPhelps<double> tp;
  State x = generic_state();
  const Vec3 eta = x.segment<3>(6), w_B = x.tail<3>();
  const Vec3 eta_dot = tp.derivative(x, tp.hover_input()).segment<3>(6);
  const double h = 1e-6;
  const Matrix3<double> Rdot = (TangPhelps<double>::rotation(Vec3(eta + h * eta_dot)) -
                                TangPhelps<double>::rotation(Vec3(eta - h * eta_dot))) / (2 * h);
  Matrix3<double> hat;
  hat << 0, -w_B[2], w_B[1], w_B[2], 0, -w_B[0], -w_B[1], w_B[0], 0;
  CHECK((Rdot - TangPhelps<double>::rotation(eta) * hat).norm() > 0.1);
  // The Newton-Euler (ZYX) model is consistent in the same test.
  const NewtonEuler<double> ne;
  const Vec3 ed = ne.derivative(x, ne.hover_input()).segment<3>(6);
  const Matrix3<double> Rdot_ne = (quadcopter::rotation_WB(Vec3(eta + h * ed)) - quadcopter::rotation_WB(Vec3(eta - h * ed))) / (2 * h);
  CHECK((Rdot_ne - quadcopter::rotation_WB(eta) * hat).norm() < 1e-8);
}

TEST_CASE("Tang-Phelps: the exact linearisation of its own model at hover is not controllable (erratum TP9)",
          "[models][tang_phelps][errata]") {
  const TangPhelps<double> tp;
  const auto lin = quadcopter::linearize_squared_inputs(tp, State::Zero().eval(), tp.hover_input());
  // x_ddot ~ sin(theta) sin(psi): no first-order dependence at theta = psi = 0 (3-1-3 singular at theta = 0).
  CHECK(lin.A.row(3).tail<6>().norm() == 0.0);  // no angle or rate term
  CHECK(lin.B.row(3).norm() == 0.0);
  CHECK(quadcopter::matrix_rank(quadcopter::controllability_matrix(lin.A, lin.B)) == 10);
  // The printed matrices claim rank 12.
  const auto printed = quadcopter::tang_phelps_printed_linearization();
  CHECK(quadcopter::matrix_rank(quadcopter::controllability_matrix(printed.A, printed.B)) == 12);
  // Exact input columns: k/m, l k / I, b / Izz.
  const auto& p = tp.params();
  CHECK(lin.B(5, 0) == Approx(p.k / p.m));
  CHECK(lin.B(9, 0) == Approx(p.l * p.k / p.Ixx));
  CHECK(lin.B(11, 1) == Approx(-p.b / p.Izz));
  CHECK(lin.A(5, 6) == 0.0);
  CHECK(lin.A(4, 7) == Approx(-p.g));
}
