// Rotor layouts as data, the full inertia tensor, wind and RotorPy's aerodynamics
// (rotors.hpp, rigid_body.hpp, models/aerodynamics.hpp; docs/aerodynamics.md). The comparison
// with RotorPy's own code is tests/python/test_aerodynamics.py.
#include <random>

#include <unsupported/Eigen/AutoDiff>

#include "test_support.hpp"

#include <quadcopter/batch/rollout.hpp>

using namespace qct;
using quadcopter::NewtonEulerQuaternion;
using quadcopter::RotorLayout;
using Vec3 = Eigen::Vector3d;
using QState = quadcopter::QuaternionStateVector<double>;

namespace {

/// An asymmetric but valid layout: hubs at different radii and heights, the spins of the "x".
Params<double> skewed_layout() {
  Params<double> p;
  p.rx = {0.8, -0.6, -0.7, 0.9};
  p.ry = {-0.7, -0.8, 0.6, 0.75};
  p.rz = {0.05, -0.02, 0.1, 0.0};
  return p;
}

/// Every aerodynamic coefficient on, at magnitudes of RotorPy's hummingbird (rotorpy 3.0).
Params<double> aero_params() {
  Params<double> p;
  p.c_Dx = 0.5e-2, p.c_Dy = 0.5e-2, p.c_Dz = 1e-2;
  p.k_d = 1.19e-4, p.k_z = 2.32e-4, p.k_h = 3.39e-3, p.k_flap = 1e-4;
  return p;
}

QState generic_qstate() {
  QState x;
  x << 0.3, -0.2, 1.5, 2.4, -1.7, 0.6, 0.9, 0.1, -0.3, 0.2, 0.8, -0.5, 1.2;
  x.segment<4>(6).normalize();
  return x;
}

/// The definition: thrust k w^2 along z_B at each hub, drag torque b w^2 against each spin.
quadcopter::Wrench<double> wrench_by_definition(const Params<double>& p, const Input& w) {
  quadcopter::Wrench<double> out{0.0, Vec3::Zero()};
  for (int i = 0; i < 4; ++i) {
    const double f = p.k * w[i] * w[i];
    out.thrust += f;
    out.tau_B += quadcopter::rotor_position(p, i).cross(Vec3(0, 0, f));
    out.tau_B[2] -= p.b * p.spin[static_cast<std::size_t>(i)] * w[i] * w[i];
  }
  return out;
}

}  // namespace

TEST_CASE("Layout: the mixer is thrust along z_B at each hub and drag against each spin, for any layout",
          "[layout]") {
  Params<double> x_layout;
  quadcopter::set_layout(x_layout, RotorLayout::x);
  const Input w(610, 590, 640, 625);
  for (const Params<double>& p : {Params<double>{}, x_layout, skewed_layout()}) {
    p.validate();
    const auto a = quadcopter::rotor_wrench(p, w);
    const auto b = wrench_by_definition(p, w);
    CHECK(std::abs(a.thrust - b.thrust) <= 1e-15 * b.thrust);
    CHECK((a.tau_B - b.tau_B).norm() <= 1e-15 * b.tau_B.norm() + 1e-18);
    // Inverse map: M^{-1} of (T, tau) gives the speeds back (the layout's round trip).
    const Input back = quadcopter::rotor_speeds(p, a.thrust, a.tau_B);
    CHECK(rel_err(back, w) < 1e-12);
  }
  // The default is the paper's "+": eq. (7)-(8) with the corrected yaw sign (errata E1).
  const Params<double> p;
  const auto a = quadcopter::rotor_wrench(p, w);
  const double lk = p.l * p.k;
  const Vec3 printed(lk * (w[3] * w[3] - w[1] * w[1]), lk * (w[2] * w[2] - w[0] * w[0]),
                     p.b * (w[0] * w[0] - w[1] * w[1] + w[2] * w[2] - w[3] * w[3]));
  CHECK((a.tau_B - printed).norm() <= 1e-15 * printed.norm());
}

TEST_CASE("Layout: the x preset is the + turned by -45 deg about z_B", "[layout]") {
  Params<double> p;
  quadcopter::set_layout(p, RotorLayout::x);
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(-M_PI / 4, Vec3::UnitZ()).toRotationMatrix();
  const Params<double> plus;
  for (int i = 0; i < 4; ++i)
    CHECK((quadcopter::rotor_position(p, i) - Rz * quadcopter::rotor_position(plus, i)).norm() < 1e-15);
  // Raising the front pair (1: front right, 4: front left) pitches the nose up (tau_y < 0) and
  // nothing else; raising 1 and 3 (clockwise) yaws positively, as in the "+".
  const double wh = quadcopter::hover_speed(p), d = 10;
  const auto front = quadcopter::rotor_wrench(p, Input(wh + d, wh, wh, wh + d));
  CHECK(front.tau_B[1] < 0);
  CHECK(std::abs(front.tau_B[0]) < 1e-12 * std::abs(front.tau_B[1]));
  CHECK(std::abs(front.tau_B[2]) < 1e-12 * std::abs(front.tau_B[1]));
  CHECK(quadcopter::rotor_wrench(p, Input(wh + d, wh - d, wh + d, wh - d)).tau_B[2] > 0);
  CHECK(quadcopter::rotor_layout_from_string("x") == RotorLayout::x);
  CHECK(quadcopter::rotor_layout_from_string("+") == RotorLayout::plus);
  CHECK_THROWS_WITH(quadcopter::rotor_layout_from_string("h"), Catch::Contains("presets"));
}

TEST_CASE("Layout: one that cannot set thrust and three torques independently is refused", "[layout]") {
  Params<double> p;
  SECTION("all rotors on the x axis") {
    p.ry = {0, 0, 0, 0};
    p.rx = {1, 0.5, -1, -0.5};
  }
  SECTION("all spinning the same way") { p.spin = {1, 1, 1, 1}; }
  SECTION("spins (+, +, -, -) of the + layout: yaw equals roll plus pitch") { p.spin = {1, 1, -1, -1}; }
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("cannot produce independent thrust"));
  CHECK_THROWS_AS(NewtonEuler<double>(p), std::invalid_argument);
  Params<double> q;
  q.spin[2] = 0.5;
  CHECK_THROWS_WITH(q.validate(), Catch::Contains("s3"));
}

TEST_CASE("Inertia: the full tensor solves Euler's equation, a diagonal one is the papers' form", "[inertia]") {
  Params<double> p;
  p.Ixy = 4e-4, p.Ixz = -3e-4, p.Iyz = 2e-4;
  p.validate();
  const Eigen::Matrix3d I = quadcopter::params_detail::inertia_values(p);
  const Vec3 w(0.8, -0.5, 1.2), tau(1e-3, -2e-3, 5e-4);
  const double spin_sum = 37.0, h = p.I_M * spin_sum;
  const Vec3 expected = I.ldlt().solve(tau - w.cross(I * w) - w.cross(Vec3(0, 0, h)));
  const auto f = quadcopter::body_rate_derivative(p, w[0], w[1], w[2], tau, spin_sum, true);
  CHECK((Vec3(f.x, f.y, f.z) - expected).norm() <= 1e-13 * expected.norm());
  // The full form with zero products equals the diagonal one.
  const Params<double> d;
  const auto a = quadcopter::body_rate_derivative(d, w[0], w[1], w[2], tau, spin_sum, false);
  const auto b = quadcopter::body_rate_derivative(d, w[0], w[1], w[2], tau, spin_sum, true);
  CHECK((Vec3(a.x, a.y, a.z) - Vec3(b.x, b.y, b.z)).norm() <= 1e-14 * Vec3(a.x, a.y, a.z).norm());
  // Not a rigid body: not positive definite, or principal moments off the triangle inequality.
  Params<double> bad;
  bad.Ixy = 6e-3;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("principal moments"));
}

TEST_CASE("Inertia: a torque-free tumble with products of inertia keeps angular momentum and energy",
          "[inertia]") {
  Params<double> p = free_body_params();
  p.Ixy = 4e-4, p.Ixz = -3e-4, p.Iyz = 2e-4;
  const NewtonEulerQuaternion<double> model(p);
  const Eigen::Matrix3d I = quadcopter::params_detail::inertia_values(p);
  QState x = generic_qstate();
  const Input off = Input::Zero();
  auto momentum = [&](const QState& s) {
    return Vec3(quadcopter::quaternion_rotation_WB(s.segment<4>(6)) * (I * Vec3(s.segment<3>(10))));
  };
  auto energy = [&](const QState& s) { return 0.5 * Vec3(s.segment<3>(10)).dot(I * Vec3(s.segment<3>(10))); };
  const Vec3 L0 = momentum(x);
  const double E0 = energy(x);
  for (int k = 0; k < 10000; ++k) {  // 10 s of RK4 at 1 ms
    x = quadcopter::rk4_step(model, x, off, 1e-3);
    model.normalize_state(x);
  }
  INFO("L drift " << (momentum(x) - L0).norm() / L0.norm() << ", E drift " << std::abs(energy(x) - E0) / E0);
  CHECK((momentum(x) - L0).norm() <= 1e-9 * L0.norm());
  CHECK(std::abs(energy(x) - E0) <= 1e-9 * E0);
  // The products matter: the same tumble with a diagonal tensor ends elsewhere.
  QState y = generic_qstate();
  const NewtonEulerQuaternion<double> diag(free_body_params());
  for (int k = 0; k < 10000; ++k) y = quadcopter::rk4_step(diag, y, off, 1e-3);
  CHECK((y.segment<3>(10) - x.segment<3>(10)).norm() > 1e-2);
}

TEST_CASE("Wind: drag acts on the airspeed, a drone drifting with the air feels none", "[aero]") {
  Params<double> p = aero_params();
  p.wind_x = 3.0, p.wind_y = -1.0, p.wind_z = 0.5;
  const NewtonEuler<double> model(p);
  const NewtonEuler<double> still{Params<double>{}};
  State x = model.hover_state();
  const Input wh = model.hover_input();
  // At rest in a wind, the linear drag pushes downwind: A (wind) / m.
  const State xd = model.derivative(x, wh);
  CHECK(xd[3] > p.Ax * 3.0 / p.m);  // the aerodynamic terms add to the linear drag, downwind
  // Moving with the air (v_W = wind, no rotation): airspeed 0, so no drag of any kind; only the
  // rotor wrench and gravity remain, as for a drone at rest in still air.
  x.segment<3>(3) = Vec3(3.0, -1.0, 0.5);
  State x0 = still.hover_state();
  x0.segment<3>(3) = x.segment<3>(3);
  Params<double> no_drag;
  no_drag.Ax = no_drag.Ay = no_drag.Az = 0;
  const State expect = NewtonEuler<double>(no_drag).derivative(x0, wh);
  CHECK(rel_err(model.derivative(x, wh), expect) < 1e-15);
}

TEST_CASE("Aerodynamics: each term of RotorPy's compute_body_wrench, by hand", "[aero]") {
  const Params<double> p = aero_params();
  const double w = 500;
  const Input om = Input::Constant(w);
  const Vec3 va(2.0, 0.0, 0.0), wB = Vec3::Zero();
  const auto a = quadcopter::aerodynamic_wrench(p, va, wB, om);
  // D = -|v| c_Dx v_x; H = -4 w k_d v_x; lift 4 k_h v_x^2 along z.
  CHECK(a.f_B[0] == Approx(-2.0 * p.c_Dx * 2.0 - 4 * w * p.k_d * 2.0).epsilon(1e-14));
  CHECK(std::abs(a.f_B[1]) < 1e-18);
  CHECK(a.f_B[2] == Approx(4 * p.k_h * 4.0).epsilon(1e-14));
  // Flapping: -k_flap w (v x e3) = -k_flap w (0, -2, 0) per rotor; the hub forces of the symmetric
  // "+" give no net moment (opposite rotors cancel).
  CHECK(a.tau_B[1] == Approx(4 * p.k_flap * w * 2.0).epsilon(1e-14));
  CHECK(std::abs(a.tau_B[0]) < 1e-15);
  CHECK(std::abs(a.tau_B[2]) < 1e-15);
  // Body rates make the local airspeeds differ: yaw rate r adds w_B x r_i, tangential at each hub,
  // so the H-forces form a torque against the yaw (-k_d w l^2 r per rotor).
  const auto y = quadcopter::aerodynamic_wrench(p, Vec3::Zero().eval(), Vec3(0, 0, 1.5), om);
  CHECK(y.tau_B[2] == Approx(-4 * p.k_d * w * p.l * p.l * 1.5).epsilon(1e-13));
  CHECK(y.f_B.head<2>().norm() < 1e-15);
  // ... and the tangential hub airspeed l r gives each rotor translational lift k_h (l r)^2.
  CHECK(y.f_B[2] == Approx(4 * p.k_h * (p.l * 1.5) * (p.l * 1.5)).epsilon(1e-13));
}

TEST_CASE("Aerodynamics: both attitude models give the same motion, zero coefficients change nothing",
          "[aero]") {
  Params<double> p = aero_params();
  p.wind_x = 2.0, p.wind_z = -0.3;
  p.Ixy = 2e-4;
  quadcopter::set_layout(p, RotorLayout::x);
  const NewtonEuler<double> ne(p);
  const NewtonEulerQuaternion<double> nq(p);
  const State x = generic_state();
  const Input om(610, 590, 640, 625);
  const State xd = ne.derivative(x, om);
  const QState qd = nq.derivative(quadcopter::euler_to_quaternion_state(x), om);
  CHECK(rel_err(Vec3(qd.segment<3>(3)), Vec3(xd.segment<3>(3))) < 1e-13);    // accelerations
  CHECK(rel_err(Vec3(qd.segment<3>(10)), Vec3(xd.segment<3>(9))) < 1e-13);  // body-rate derivatives
  // Zero coefficients (the default): bit-identical to a model that never heard of them.
  const NewtonEuler<double> plain{Params<double>{}};
  Params<double> zero_wind;
  zero_wind.wind_x = 0.0;
  CHECK((NewtonEuler<double>(zero_wind).derivative(x, om) - plain.derivative(x, om)).norm() == 0.0);
  // The rotor terms need the rotor speeds: derivative_from_wrench keeps the parasitic drag only.
  Params<double> parasitic;
  parasitic.c_Dx = p.c_Dx, parasitic.c_Dy = p.c_Dy, parasitic.c_Dz = p.c_Dz;
  const NewtonEuler<double> pm(parasitic);
  CHECK(rel_err(pm.derivative(x, om), pm.derivative_from_wrench(x, quadcopter::rotor_wrench(parasitic, om),
                                                                 quadcopter::rotor_spin_sum(parasitic, om))) == 0.0);
}

TEST_CASE("Aerodynamics: the AutoDiff Jacobian is finite at zero airspeed and matches central differences",
          "[aero]") {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 13, 1>>;
  const Params<double> p = aero_params();
  const NewtonEulerQuaternion<double> model(p);
  const auto mad = model.cast<AD>();
  const Input om = model.hover_input();
  for (const QState& x0 : {model.hover_state(), generic_qstate()}) {
    Eigen::Matrix<AD, 13, 1> xa;
    for (int i = 0; i < 13; ++i) xa[i] = AD(x0[i], 13, i);
    const auto fa = mad.derivative(xa, om.cast<AD>().eval());
    Eigen::Matrix<double, 13, 13> J, Jfd;
    for (int i = 0; i < 13; ++i) J.row(i) = fa[i].derivatives().transpose();
    REQUIRE(J.allFinite());
    for (int j = 0; j < 13; ++j) {
      const double h = 1e-6;
      QState a = x0, b = x0;
      a[j] += h;
      b[j] -= h;
      Jfd.col(j) = (model.derivative(a, om) - model.derivative(b, om)) / (2 * h);
    }
    CHECK((J - Jfd).lpNorm<Eigen::Infinity>() <= 1e-6 * std::max(1.0, J.lpNorm<Eigen::Infinity>()));
  }
}

TEST_CASE("Aerodynamics: the batch engine flies the same drones as the single-drone RK4", "[aero][batch]") {
  Params<double> p = aero_params();
  p.wind_y = 1.5;
  p.Ixz = 1e-4;
  quadcopter::set_layout(p, RotorLayout::x);
  const NewtonEuler<double> model(p);
  const Params<double> plain;
  const std::vector<Params<double>> params{p, plain, p, plain, p};  // mixed lanes: the terms per drone
  const std::int64_t n = 5;
  std::vector<double> x0(static_cast<std::size_t>(n * 12)), om(static_cast<std::size_t>(n * 4)), xf(x0.size());
  const State xs = generic_state();
  const Input ws(610, 590, 640, 625);
  for (std::int64_t i = 0; i < n; ++i) {
    for (int j = 0; j < 12; ++j) x0[static_cast<std::size_t>(i * 12 + j)] = xs[j];
    for (int j = 0; j < 4; ++j) om[static_cast<std::size_t>(i * 4 + j)] = ws[j];
  }
  quadcopter::batch::RolloutProblem<double> pb;
  pb.n = n, pb.x0 = x0.data(), pb.drive = quadcopter::batch::ConstantSpeeds<double>{om.data()}, pb.params = params.data(), pb.n_params = n;
  quadcopter::batch::RolloutOptions opt;
  opt.dt = 1e-3, opt.steps = 300, opt.threads = 1;
  const auto report = quadcopter::batch::rollout(pb, opt, xf.data());
  REQUIRE(report.ok());
  for (std::int64_t i = 0; i < n; ++i) {
    const NewtonEuler<double> m(params[static_cast<std::size_t>(i)]);
    State x = xs;
    for (int k = 0; k < 300; ++k) x = quadcopter::rk4_step(m, x, ws, 1e-3);
    const State b = Eigen::Map<const State>(xf.data() + i * 12);
    INFO("drone " << i);
    CHECK(rel_err(b, x) < 1e-12);
  }
}

TEST_CASE("The papers' Euler-Lagrange and Tang-Phelps models refuse what they do not have", "[aero]") {
  Params<double> p;
  p.k_h = 1e-3;
  CHECK_THROWS_WITH(quadcopter::EulerLagrange<double>(p), Catch::Contains("aerodynamics"));
  Params<double> q;
  q.Iyz = 1e-4;
  CHECK_THROWS_WITH(quadcopter::TangPhelps<double>(q), Catch::Contains("products of inertia"));
  Params<double> x;
  quadcopter::set_layout(x, RotorLayout::x);
  CHECK_THROWS_WITH(quadcopter::TangPhelps<double>(x), Catch::Contains("rotor layout"));
  CHECK_NOTHROW(quadcopter::EulerLagrange<double>(x));  // it uses the layout's mixer
}
