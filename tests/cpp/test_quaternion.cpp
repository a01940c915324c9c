// NewtonEulerQuaternion: the conversions, the kinematics, the same motion as NewtonEuler away from
// the ZYX singularity, conservation laws of a torque-free tumble, a flip through theta = 90 deg,
// the normalisation policy of the Eigen-only methods (euler, rk4, rk45), the exact Jacobian, bad
// input. The CVODE methods: test_quaternion_cvode.cpp. Derivations: docs/quaternion.md.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/AutoDiff>

#include "compiled_once.hpp"  // the open-loop runs compiled once

#include "quaternion_support.hpp"

using namespace qct;
using Catch::Matchers::Contains;
using quadcopter::Method;
using quadcopter::SimulateOptions;
using quadcopter::Status;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
const Input kUnequal(630, 605, 612, 640);  // thrust, all three torques and a gyroscopic term

Eigen::Vector3d eta_of(const State& x) { return x.segment<3>(quadcopter::idx::euler); }
Eigen::Vector4d q_of(const QState& x) { return x.segment<4>(qidx::quaternion); }

/// Random ZYX angles with phi, psi in (-pi, pi) and |theta| < pi/2 - margin.
Eigen::Vector3d random_eta(std::mt19937& gen, double margin = 0.05) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return Eigen::Vector3d(3.1 * u(gen), (M_PI / 2 - margin) * u(gen), 3.1 * u(gen));
}

/// The quaternion of (phi, theta, psi) = R_WB, to compare two quaternions up to sign.
double sign_free_distance(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  return std::min((a - b).lpNorm<Eigen::Infinity>(), (a + b).lpNorm<Eigen::Infinity>());
}

SimulateOptions options(Method m, double t_final, double dt) {
  SimulateOptions o;
  o.method = m;
  o.t_final = t_final;
  o.dt = dt;
  return o;
}

}  // namespace

TEST_CASE("quaternion: R_WB(q(eta)) is rotation_WB(eta) and the round trips hold", "[quaternion]") {
  std::mt19937 gen(7);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d eta = random_eta(gen);
    const Eigen::Vector4d q = quadcopter::euler_to_quaternion(eta);
    CHECK(std::abs(q.norm() - 1.0) < 4 * kEps);
    // One rotation, two parametrisations: the matrices agree to rounding.
    CHECK((quadcopter::quaternion_rotation_WB(q) - quadcopter::rotation_WB(eta)).lpNorm<Eigen::Infinity>() < 8 * kEps);
    // Euler -> quaternion -> Euler gives the angles back (principal ranges); q and -q alike.
    CHECK((quadcopter::quaternion_to_euler(q) - eta).lpNorm<Eigen::Infinity>() < 1e-13);
    CHECK((quadcopter::quaternion_to_euler(Eigen::Vector4d(-q)) - eta).lpNorm<Eigen::Infinity>() < 1e-13);
    // A quaternion not of unit norm gives the same angles (homogeneous formulas).
    CHECK((quadcopter::quaternion_to_euler(Eigen::Vector4d(2.5 * q)) - eta).lpNorm<Eigen::Infinity>() < 1e-13);
  }
  // Quaternion -> Euler -> quaternion: random unit quaternions, the sign not kept.
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    Eigen::Vector4d q(n(gen), n(gen), n(gen), n(gen));
    q.normalize();
    const Eigen::Vector4d back = quadcopter::euler_to_quaternion(quadcopter::quaternion_to_euler(q));
    CHECK(sign_free_distance(back, q) < 1e-14);
  }
}

TEST_CASE("quaternion: quaternion -> Euler -> quaternion near theta = +-90 deg", "[quaternion]") {
  // Near gimbal lock phi and psi are each ill-determined, but quaternion_to_euler takes them from
  // their half sum and half difference, each well conditioned where the rotation depends on it:
  // the rotation comes back to rounding, also exactly at +-90 deg (where one split is returned).
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (const double sign : {1.0, -1.0})
    for (const double c : {1e-2, 1e-4, 1e-6, 1e-8, 1e-12, 0.0}) {
      const double theta = sign * std::acos(c);
      for (int k = 0; k < 50; ++k) {
        const Eigen::Vector3d eta(u(gen), theta, u(gen));
        const Eigen::Vector4d q = quadcopter::euler_to_quaternion(eta);
        const Eigen::Vector3d eta_back = quadcopter::quaternion_to_euler(q);
        CHECK(std::abs(eta_back[1] - theta) < 1e-12);
        CHECK(sign_free_distance(quadcopter::euler_to_quaternion(eta_back), q) < 64 * kEps);
        CHECK(sign_free_distance(quadcopter::euler_to_quaternion(quadcopter::quaternion_to_euler(Eigen::Vector4d(-q))), q) <
              64 * kEps);
        CHECK((quadcopter::rotation_WB(eta_back) - quadcopter::quaternion_rotation_WB(q)).lpNorm<Eigen::Infinity>() <
              64 * kEps);
      }
    }
}

TEST_CASE("quaternion: the state conversions keep position, velocity and body rates", "[quaternion]") {
  const State x = generic_state();
  const QState xq = quadcopter::euler_to_quaternion_state(x);
  CHECK(xq.segment<6>(0) == x.segment<6>(0));
  CHECK(xq.segment<3>(qidx::body_rates) == x.segment<3>(quadcopter::idx::body_rates));
  CHECK((quadcopter::quaternion_to_euler_state(xq) - x).lpNorm<Eigen::Infinity>() < 1e-15);
  QState xm = xq;
  xm.segment<4>(qidx::quaternion) *= -1.0;  // -q: the same attitude, the same 12-state
  CHECK((quadcopter::quaternion_to_euler_state(xm) - x).lpNorm<Eigen::Infinity>() < 1e-15);
}

TEST_CASE("quaternion: q_dot = 1/2 q (x) (0, w_B) is R_dot = R_WB [w_B]x", "[quaternion]") {
  // The kinematics derived, not assumed: the rate of R_WB(q) along the model's q_dot is R_WB
  // times the skew matrix of the body rates (body-frame angular velocity).
  const NewtonEulerQuaternion<double> model(tumble_params());
  const QState x = tumble_state();
  const QState xd = model.derivative(x, Input::Zero());
  const Eigen::Vector4d q = q_of(x), qd = xd.segment<4>(qidx::quaternion);
  const double h = 1e-6;
  const Eigen::Matrix3d Rdot = (quadcopter::quaternion_rotation_WB(Eigen::Vector4d(q + h * qd)) -
                                quadcopter::quaternion_rotation_WB(Eigen::Vector4d(q - h * qd))) /
                               (2 * h);
  const Eigen::Vector3d w = x.segment<3>(qidx::body_rates);
  Eigen::Matrix3d W;
  W << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
  CHECK((Rdot - quadcopter::quaternion_rotation_WB(q) * W).lpNorm<Eigen::Infinity>() < 1e-8);
  // The same as a Hamilton product.
  const Eigen::Vector4d prod = 0.5 * quadcopter::quaternion_product(q, Eigen::Vector4d(0, w[0], w[1], w[2]));
  CHECK((prod - qd).lpNorm<Eigen::Infinity>() < 4 * kEps * prod.lpNorm<Eigen::Infinity>() + 1e-15);
  // On the unit sphere q_dot is tangent to it.
  CHECK(std::abs(q.dot(qd)) < 1e-15);
}

TEST_CASE("quaternion: the derivative is NewtonEuler's mapped through the conversion", "[quaternion]") {
  // x_q = c(x) with c = euler_to_quaternion_state, so x_q_dot = (dc/dx) f_NE(x): dc/dx exactly by
  // AutoDiff, compared with f_Q(c(x)). The only differences are rounding.
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 12, 1>>;
  const NewtonEuler<double> ne;
  const NewtonEulerQuaternion<double> nq;
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    State x;
    for (int i = 0; i < 12; ++i) x[i] = 2 * u(gen);
    x.segment<3>(quadcopter::idx::euler) = random_eta(gen, 0.2);
    Input w;
    for (int i = 0; i < 4; ++i) w[i] = 620 + 60 * u(gen);
    quadcopter::StateVector<AD> xa;
    for (int i = 0; i < 12; ++i) xa[i] = AD(x[i], 12, i);
    const auto ca = quadcopter::euler_to_quaternion_state(xa);
    Eigen::Matrix<double, 13, 12> dc;
    for (int i = 0; i < 13; ++i) dc.row(i) = ca[i].derivatives().transpose();
    const QState expected = dc * ne.derivative(x, w);
    const QState got = nq.derivative(quadcopter::euler_to_quaternion_state(x), w);
    CHECK(rel_err(got, expected) < 1e-12);
  }
}

TEST_CASE("quaternion: trajectories agree with NewtonEuler to the integration tolerance", "[quaternion]") {
  const NewtonEuler<double> ne;
  const NewtonEulerQuaternion<double> nq;
  const State x0 = generic_state();
  SimulateOptions o = options(Method::rk45, 2.0, 0.05);
  o.rtol = 1e-11;
  o.atol = 1e-12;
  const auto te = quadcopter::simulate(ne, x0, quadcopter::constant_input(kUnequal), o);
  const auto tq = quadcopter::simulate(nq, quadcopter::euler_to_quaternion_state(x0), quadcopter::constant_input(kUnequal), o);
  REQUIRE(te.ok());
  REQUIRE(tq.ok());
  REQUIRE(te.x.rows() == tq.x.rows());
  const double worst = max_difference(te, tq);
  CHECK(worst < 1e-7);
  // RK4 with the same step: the same 4th-order method on two coordinate systems.
  const auto fe = quadcopter::simulate(ne, x0, quadcopter::constant_input(kUnequal), options(Method::rk4, 2.0, 1e-3));
  const auto fq = quadcopter::simulate(nq, quadcopter::euler_to_quaternion_state(x0), quadcopter::constant_input(kUnequal),
                                       options(Method::rk4, 2.0, 1e-3));
  const State last_e = fe.x.bottomRows(1).transpose();
  const QState last_q = fq.x.bottomRows(1).transpose();
  CHECK((quadcopter::rotation_WB(eta_of(last_e)) - quadcopter::quaternion_rotation_WB(q_of(last_q))).lpNorm<Eigen::Infinity>() <
        1e-8);
  CHECK((last_e.segment<6>(0) - last_q.segment<6>(0)).lpNorm<Eigen::Infinity>() < 1e-7);
  CHECK((last_e.segment<3>(9) - last_q.segment<3>(10)).lpNorm<Eigen::Infinity>() < 1e-8);
}

TEST_CASE("quaternion: a torque-free tumble conserves energy and world angular momentum, |q| stays 1 over 1e6 RK4 steps",
          "[quaternion][normalisation]") {
  // g = 0, no drag, I_M = 0, rotors stopped: no force, no torque. E = 1/2 w^T I w and
  // L_W = R_WB I w_B are constant. RK4 with h = 1e-4 s over 100 s (10^6 steps, about 100 turns
  // with the intermediate axis flipping): errors O(h^4) stay below 1e-10 relative; the
  // projection after every step (simulate's policy) keeps | |q| - 1 | <= 4 eps at every step.
  const Params<double> p = tumble_params();
  const NewtonEulerQuaternion<double> model(p);
  const QState x0 = tumble_state();
  const double E0 = rotational_energy(p, x0);
  const Eigen::Vector3d L0 = angular_momentum_W(p, x0);
  const Input off = Input::Zero();
  QState x = x0;
  double worst_norm = 0.0, worst_E = 0.0, worst_L = 0.0, worst_unprojected = 0.0;
  for (long k = 0; k < 1000000; ++k) {
    x = quadcopter::rk4_step(model, x, off, 1e-4);
    worst_unprojected = std::max(worst_unprojected, norm_error(x));
    model.normalize_state(x);
    worst_norm = std::max(worst_norm, norm_error(x));
    if (k % 1000 == 999) {
      worst_E = std::max(worst_E, std::abs(rotational_energy(p, x) - E0) / E0);
      worst_L = std::max(worst_L, (angular_momentum_W(p, x) - L0).norm() / L0.norm());
    }
  }
  CHECK(worst_norm <= 4 * kEps);
  CHECK(worst_unprojected < 1e-12);  // one RK4 step's drift off the sphere, before the projection
  CHECK(worst_E < 1e-10);
  CHECK(worst_L < 1e-10);
  // The intermediate axis did flip (the tumble is a real one): w_y changed sign.
  // simulate's rk4 loop applies the same projection: every recorded sample is on the sphere.
  SimulateOptions o = options(Method::rk4, 100.0, 1e-4);
  o.record_every = 1000;
  const auto tr = quadcopter::simulate(model, x0, quadcopter::constant_input(off), o);
  REQUIRE(tr.ok());
  double sim_norm = 0.0, min_wy = 1e9;
  for (Eigen::Index i = 0; i < tr.x.rows(); ++i) {
    sim_norm = std::max(sim_norm, norm_error(QState(tr.x.row(i).transpose())));
    min_wy = std::min(min_wy, tr.x(i, qidx::q));
  }
  CHECK(sim_norm <= 4 * kEps);
  CHECK(min_wy < 0.0);
  const QState last = tr.x.bottomRows(1).transpose();
  CHECK(std::abs(rotational_energy(p, last) - E0) / E0 < 1e-10);
  CHECK((angular_momentum_W(p, last) - L0).norm() / L0.norm() < 1e-10);
}

TEST_CASE("quaternion: rk45 and euler keep |q| = 1 by projection", "[quaternion][normalisation]") {
  const Params<double> p = tumble_params();
  const NewtonEulerQuaternion<double> model(p);
  const QState x0 = tumble_state();
  // rk45: projected after every accepted step; samples come from the dense output between two
  // projected states, then are projected too.
  SimulateOptions o = options(Method::rk45, 100.0, 0.0);  // a sample per accepted step
  o.rtol = 1e-8;
  o.atol = 1e-10;
  const auto tr = quadcopter::simulate(model, x0, quadcopter::constant_input(Input::Zero()), o);
  REQUIRE(tr.ok());
  double worst = 0.0;
  for (Eigen::Index i = 0; i < tr.x.rows(); ++i) worst = std::max(worst, norm_error(QState(tr.x.row(i).transpose())));
  CHECK(worst <= 4 * kEps);
  const QState last = tr.x.bottomRows(1).transpose();
  CHECK(std::abs(rotational_energy(p, last) - rotational_energy(p, x0)) / rotational_energy(p, x0) < 1e-5);
  // The Rk45 object itself (not only the recorded samples): its state after every step.
  quadcopter::Rk45Settings s;
  s.rtol = 1e-6;
  quadcopter::Rk45<NewtonEulerQuaternion<double>> rk(model, s, Eigen::Matrix<double, 13, 1>::Constant(1e-8));
  REQUIRE(rk.start(0.0, x0, Input::Zero(), 50.0) == quadcopter::Rk45Status::ok);
  double worst_rk = 0.0;
  while (rk.t() < 50.0) {
    REQUIRE(rk.step(50.0) == quadcopter::Rk45Status::ok);
    worst_rk = std::max(worst_rk, norm_error(rk.x()));
  }
  CHECK(worst_rk <= 4 * kEps);
  // Forward Euler drifts fastest off the sphere (|q|^2 grows by h^2 |w|^2 / 4 a step without
  // the projection); simulate projects it back every step.
  const auto te = quadcopter::simulate(model, x0, quadcopter::constant_input(Input::Zero()), options(Method::euler, 10.0, 1e-3));
  REQUIRE(te.ok());
  double worst_e = 0.0;
  for (Eigen::Index i = 0; i < te.x.rows(); ++i) worst_e = std::max(worst_e, norm_error(QState(te.x.row(i).transpose())));
  CHECK(worst_e <= 4 * kEps);
  // A bare euler_step does not project: the drift is there, and the stabilising term bounds it.
  QState x = x0;
  for (int k = 0; k < 10000; ++k) x = quadcopter::euler_step(model, x, Input::Zero(), 1e-3);
  CHECK(norm_error(x) > 1e-6);
  CHECK(norm_error(x) < 1e-2);
}

TEST_CASE("quaternion: a flip through theta = 90 deg runs where NewtonEuler stops", "[quaternion]") {
  // Pitch rate 2 pi rad/s from level hover, equal rotor speeds (no torque, no gyroscopic term):
  // one full back flip in 1 s, theta passing +-90 deg twice; the attitude after it is level again.
  const NewtonEulerQuaternion<double> nq;
  const NewtonEuler<double> ne;
  QState x0 = nq.hover_state();
  x0[qidx::q] = 2 * M_PI;
  State xe = ne.hover_state();
  xe[quadcopter::idx::q] = 2 * M_PI;
  const auto hover = quadcopter::constant_input(nq.hover_input());
  const auto te = quadcopter::simulate(ne, xe, hover, options(Method::rk4, 1.0, 1e-3));
  CHECK(te.status == Status::euler_singularity);
  for (const Method m : {Method::euler, Method::rk4, Method::rk45}) {
    SimulateOptions o = options(m, 1.0, m == Method::euler ? 1e-5 : 1e-3);
    o.rtol = 1e-10;
    const auto tq = quadcopter::simulate(nq, x0, hover, o);
    REQUIRE(tq.ok());
    const QState last = tq.x.bottomRows(1).transpose();
    const double tol = m == Method::euler ? 1e-3 : 1e-8;
    CHECK(sign_free_distance(q_of(last), Eigen::Vector4d(1, 0, 0, 0)) < tol);
    // theta went through +90 deg: somewhere R_WB e1 pointed straight down, -z_W.
    double lowest = 1.0;
    for (Eigen::Index i = 0; i < tq.x.rows(); ++i)
      lowest = std::min(lowest, quadcopter::quaternion_rotation_WB(Eigen::Vector4d(tq.x.row(i).segment<4>(qidx::quaternion).transpose()))(2, 0));
    CHECK(lowest < -0.999);
  }
}

TEST_CASE("quaternion: rk45 events on quaternion components", "[quaternion][events]") {
  // The flip above: q = (cos(pi t), 0, sin(pi t), 0) analytically, so qw falls through 0 at t = 0.5 s.
  const NewtonEulerQuaternion<double> nq;
  QState x0 = nq.hover_state();
  x0[qidx::q] = 2 * M_PI;
  SimulateOptions o = options(Method::rk45, 1.0, 0.01);
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.events.push_back(quadcopter::Event::crossing("qw = 0", qidx::qw, 0.0, -1, true, quadcopter::kQuaternionStateSize));
  const auto tr = quadcopter::simulate(nq, x0, quadcopter::constant_input(nq.hover_input()), o);
  CHECK(tr.status == Status::event);
  REQUIRE(tr.events.size() == 1);
  CHECK(tr.events[0].t == Approx(0.5).margin(1e-8));
  CHECK(std::abs(tr.events[0].x[qidx::qw]) < 1e-8);
  CHECK(tr.events[0].x[qidx::qy] == Approx(1.0).margin(1e-8));
  // The last state component is reachable by index (13 states), an index past it is refused.
  o.events = {quadcopter::Event::crossing("r", qidx::r, 1.0, 0, true, quadcopter::kQuaternionStateSize)};
  CHECK(quadcopter::simulate(nq, x0, quadcopter::constant_input(nq.hover_input()), o).status == Status::success);
  o.events = {quadcopter::Event::crossing("bad", 13, 1.0, 0, true, 14)};
  CHECK_THROWS_WITH(quadcopter::simulate(nq, x0, quadcopter::constant_input(nq.hover_input()), o),
                    Contains("watches state index 13, but the model has 13 states"));
}

TEST_CASE("quaternion: linearize (AutoDiff) matches central differences", "[quaternion][linearize]") {
  const NewtonEulerQuaternion<double> model;
  const QState x = quadcopter::euler_to_quaternion_state(generic_state());
  const auto lin = quadcopter::linearize(model, x, kUnequal);
  Eigen::Matrix<double, 13, 13> A;
  Eigen::Matrix<double, 13, 4> B;
  for (int j = 0; j < 13; ++j) {
    QState xp = x, xm = x;
    xp[j] += 1e-6;
    xm[j] -= 1e-6;
    A.col(j) = (model.derivative(xp, kUnequal) - model.derivative(xm, kUnequal)) / 2e-6;
  }
  for (int j = 0; j < 4; ++j) {
    Input up = kUnequal, um = kUnequal;
    up[j] += 1e-3;
    um[j] -= 1e-3;
    B.col(j) = (model.derivative(x, up) - model.derivative(x, um)) / 2e-3;
  }
  CHECK((lin.A - A).lpNorm<Eigen::Infinity>() < 1e-6 * std::max(1.0, A.lpNorm<Eigen::Infinity>()));
  CHECK((lin.B - B).lpNorm<Eigen::Infinity>() < 1e-6 * std::max(1.0, B.lpNorm<Eigen::Infinity>()));
  CHECK((quadcopter::state_jacobian(model, x, kUnequal) - lin.A).lpNorm<Eigen::Infinity>() == 0.0);
  // Along the radial direction q: the forces do not see |q| (homogeneous R_WB), the kinematic
  // term is linear in q and tangent to the sphere, and the stabilising term pulls |q| back at rate
  // 2 k_n: A (0, q, 0) = (0, q_dot - 2 k_n q, 0), so q . (A_qq q) = -2 k_n.
  const Eigen::Vector4d q = q_of(x);
  const Eigen::Matrix<double, 13, 1> radial = lin.A.middleCols<4>(qidx::quaternion) * q;
  const double kn = NewtonEulerQuaternion<double>::kNormGain;
  Eigen::Matrix<double, 13, 1> expected = Eigen::Matrix<double, 13, 1>::Zero();
  expected.segment<4>(qidx::quaternion) =
      model.derivative(x, kUnequal).segment<4>(qidx::quaternion) - 2 * kn * q;
  CHECK((radial - expected).lpNorm<Eigen::Infinity>() < 1e-12);
  CHECK(q.dot(radial.segment<4>(qidx::quaternion)) == Approx(-2 * kn).margin(1e-12));
}

TEST_CASE("quaternion: hover_state, hover_input and float agree with the model", "[quaternion]") {
  const NewtonEulerQuaternion<double> model;
  const QState x = model.hover_state(Eigen::Vector3d(1, 2, 3), 0.7);
  CHECK(norm_error(x) < 2 * kEps);
  CHECK(model.derivative(x, model.hover_input()).lpNorm<Eigen::Infinity>() < 1e-12);
  CHECK((quadcopter::quaternion_to_euler(q_of(x)) - Eigen::Vector3d(0, 0, 0.7)).lpNorm<Eigen::Infinity>() < 1e-15);
  const auto mf = model.cast<float>();
  const auto df = mf.derivative(quadcopter::QuaternionStateVector<float>(quadcopter::euler_to_quaternion_state(generic_state()).cast<float>()),
                                quadcopter::RotorSpeeds<float>(kUnequal.cast<float>()));
  const QState dd = model.derivative(quadcopter::euler_to_quaternion_state(generic_state()), kUnequal);
  CHECK(rel_err(QState(df.cast<double>()), dd) < 1e-5);
}

TEST_CASE("quaternion: bad states are refused with a clear message", "[quaternion][errors]") {
  const NewtonEulerQuaternion<double> model;
  QState x = model.hover_state();
  CHECK_NOTHROW(model.validate_state(x));
  x[qidx::qw] = 1.0 + 0.5e-6;  // within kNormTolerance
  CHECK_NOTHROW(model.validate_state(x));
  x[qidx::qw] = 1.0 + 2e-6;
  CHECK_THROWS_AS(model.validate_state(x), std::invalid_argument);
  CHECK_THROWS_WITH(model.validate_state(x), Contains("must be a unit quaternion"));
  x[qidx::qw] = 0.0;
  CHECK_THROWS_WITH(model.validate_state(x), Contains("has norm 0 (no attitude)"));
  x = model.hover_state();
  x[qidx::vy] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(model.validate_state(x), Contains("state component vy = nan is not finite"));
  // simulate() checks x0 with it.
  QState bad = model.hover_state();
  bad.segment<4>(qidx::quaternion) << 1, 1, 0, 0;
  CHECK_THROWS_WITH(quadcopter::simulate(model, bad, quadcopter::constant_input(model.hover_input()),
                                         options(Method::rk4, 0.1, 0.01)),
                    Contains("simulate: initial state: the attitude quaternion"));
  bad[qidx::qw] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(quadcopter::simulate(model, bad, quadcopter::constant_input(model.hover_input()),
                                         options(Method::rk45, 0.1, 0.01)),
                    Contains("initial state component qw is not finite"));
  // normalize_state leaves a zero quaternion alone (nothing to project) and fixes a scaled one.
  QState z = model.hover_state();
  z.segment<4>(qidx::quaternion).setZero();
  model.normalize_state(z);
  CHECK(z.segment<4>(qidx::quaternion).isZero(0.0));
  QState s = model.hover_state(Eigen::Vector3d::Zero(), 0.4);
  s.segment<4>(qidx::quaternion) *= 3.0;
  model.normalize_state(s);
  CHECK(norm_error(s) < 2 * kEps);
}
