// The geometric SE(3) tracking controller (control/se3.hpp): the feed-forward attitude's exact rates,
// the attitude error's geometry, hover recovery, figure-eight tracking and du/dx.
#include "compiled_once.hpp"  // simulate(NewtonEulerQuaternion, Se3Controller) is compiled once, there
#include <quadcopter/control/se3.hpp>

#include "test_support.hpp"

using namespace qct;
using quadcopter::FlatOutput;
using quadcopter::Matrix3;
using quadcopter::Vector3;

namespace {

/// A reference with every derivative nonzero, yaw included, in closed form.
FlatOutput wiggle(double t) {
  FlatOutput r;
  r.pos = Vector3<double>(std::sin(t), 0.5 * std::cos(2 * t), 0.1 * t * t * t);
  r.vel = Vector3<double>(std::cos(t), -std::sin(2 * t), 0.3 * t * t);
  r.acc = Vector3<double>(-std::sin(t), -2 * std::cos(2 * t), 0.6 * t);
  r.jerk = Vector3<double>(-std::cos(t), 4 * std::sin(2 * t), 0.6);
  r.snap = Vector3<double>(std::sin(t), 8 * std::cos(2 * t), 0.0);
  r.psi = 0.4 * std::sin(1.5 * t);
  r.psi_dot = 0.6 * std::cos(1.5 * t);
  r.psi_ddot = -0.9 * std::sin(1.5 * t);
  return r;
}

quadcopter::SimulateOptions continuous_rk4(double t_final) {
  quadcopter::SimulateOptions opt;
  opt.t_final = t_final;
  opt.dt = 1e-3;
  opt.control = quadcopter::ControlMode::continuous;
  return opt;
}

}  // namespace

TEST_CASE("se3: the reference attitude's rates are the exact derivatives of R_ff(t)", "[se3]") {
  const Params<double> p;
  for (const double t : {0.0, 0.7, 1.9, 3.2}) {
    const auto c = quadcopter::reference_attitude(p, wiggle(t));
    const double h = 1e-5;
    const Matrix3<double> Rp = quadcopter::reference_attitude(p, wiggle(t + h)).R_c;
    const Matrix3<double> Rm = quadcopter::reference_attitude(p, wiggle(t - h)).R_c;
    CHECK((c.R_c.transpose() * c.R_c - Matrix3<double>::Identity()).cwiseAbs().maxCoeff() < 1e-14);
    CHECK(c.R_c.determinant() == Approx(1.0).margin(1e-14));
    // hat(w) = R^T R_dot
    const Vector3<double> w_fd = quadcopter::vee<double>(Matrix3<double>(c.R_c.transpose() * (Rp - Rm) / (2 * h)));
    CHECK((c.w_c - w_fd).norm() < 1e-8 * std::max(1.0, w_fd.norm()));
    const auto cp = quadcopter::reference_attitude(p, wiggle(t + h)), cm = quadcopter::reference_attitude(p, wiggle(t - h));
    const Vector3<double> wd_fd = (cp.w_c - cm.w_c) / (2 * h);
    CHECK((c.w_c_dot - wd_fd).norm() < 1e-6 * std::max(1.0, wd_fd.norm()));
    // the yaw of b1 follows psi_d: b2 is horizontal-perpendicular to the heading
    CHECK(std::abs(c.R_c.col(1).dot(Vector3<double>(std::cos(wiggle(t).psi), std::sin(wiggle(t).psi), 0))) < 1e-12);
  }
}

TEST_CASE("se3: the attitude error vanishes on the command and points back from any tilt", "[se3]") {
  const Params<double> p;
  const quadcopter::Se3Gains k;
  quadcopter::AttitudeCommand<double> cmd;
  cmd.thrust = p.m * p.g;
  const Vector3<double> zero = Vector3<double>::Zero();
  CHECK(quadcopter::se3_attitude_torques<double>(p, k, Matrix3<double>::Identity(), zero, cmd).norm() == 0.0);
  // A roll of angle a about x_B: the torque about x_B opposes it, for a up to nearly 180 degrees
  // (e_R = sin(a) x_B: the almost-global attractivity of Lee et al.).
  for (const double a : {0.1, 1.0, 2.5, 3.0}) {
    const Matrix3<double> R = Eigen::AngleAxisd(a, Vector3<double>::UnitX()).toRotationMatrix();
    const Vector3<double> tau = quadcopter::se3_attitude_torques<double>(p, k, R, zero, cmd);
    CHECK(tau[0] == Approx(-p.Ixx * k.k_R[0] * std::sin(a)).epsilon(1e-12));
    CHECK(std::abs(tau[1]) < 1e-15);
    CHECK(std::abs(tau[2]) < 1e-15);
  }
}

TEST_CASE("se3: recovers hover at the set point from a large tilt and an offset", "[se3]") {
  const NewtonEuler<double> model;
  quadcopter::Se3Controller c(model.params(), std::make_shared<quadcopter::HoverReference>(Vector3<double>(1, -1, 2), 0.5));
  State x0 = State::Zero();
  x0 << 0, 0, 0, 0.5, 0, -1, 0.8, -0.6, 2.0, 1, -2, 0.5;  // 46 and 34 degrees of roll and pitch
  const auto tr = quadcopter::simulate(model, x0, c, continuous_rk4(6.0));
  REQUIRE(tr.status == quadcopter::Status::success);
  const State& xf = tr.x.row(tr.x.rows() - 1).transpose();
  CHECK((xf.head<3>() - Vector3<double>(1, -1, 2)).norm() < 1e-3);
  CHECK(xf.segment<3>(3).norm() < 1e-3);
  CHECK(std::abs(xf[quadcopter::idx::phi]) < 1e-4);
  CHECK(std::abs(xf[quadcopter::idx::theta]) < 1e-4);
  CHECK(quadcopter::wrap_angle(xf[quadcopter::idx::psi] - 0.5) == Approx(0.0).margin(1e-4));
}

TEST_CASE("se3: tracks a figure-eight exactly from its reference state and converges from off it", "[se3]") {
  // No rotor inertia: the law does not compensate the gyroscopic torque (the drag it does, on the
  // airspeed, and Euler's equation with the full inertia tensor: exact in wind with products too).
  Params<double> p;
  p.I_M = 0.0;
  Params<double> windy = p;
  windy.wind_x = 2.0, windy.wind_y = -1.0, windy.wind_z = 0.3;
  windy.Ixy = 1e-4, windy.Ixz = -5e-5, windy.Iyz = 2e-5;
  windy.validate();
  for (const Params<double>& pc : {p, windy}) {
    CAPTURE(pc.wind_x);
    const NewtonEuler<double> model(pc);
    auto fig8 = std::make_shared<quadcopter::LemniscateReference>(Vector3<double>(0, 0, 1), 1.5, 1.0, 4.0, 0.3);
    quadcopter::Se3Controller c(model.params(), fig8);
    // On the reference: position, velocity, the reference's attitude and rates (ZYX angles of R_ff).
    const FlatOutput r0 = fig8->at(0.0);
    const auto ff = quadcopter::reference_attitude(model.params(), r0);
    const Matrix3<double>& R = ff.R_c;
    State x0 = State::Zero();
    x0.head<3>() = r0.pos;
    x0.segment<3>(3) = r0.vel;
    x0[quadcopter::idx::phi] = std::atan2(R(2, 1), R(2, 2));
    x0[quadcopter::idx::theta] = -std::asin(R(2, 0));
    x0[quadcopter::idx::psi] = std::atan2(R(1, 0), R(0, 0));
    x0.segment<3>(9) = ff.w_c;
    const auto tr = quadcopter::simulate(model, x0, c, continuous_rk4(4.0));
    REQUIRE(tr.status == quadcopter::Status::success);
    double worst = 0.0;
    for (Eigen::Index i = 0; i < tr.t.size(); ++i) worst = std::max(worst, (tr.x.row(i).head<3>().transpose() - fig8->at(tr.t[i]).pos).norm());
    CHECK(worst < 1e-6);  // the feed-forward is exact: only the integration error remains
    // From hover at the centre, 1.5 m off the curve: the error decays.
    const auto tr2 = quadcopter::simulate(model, model.hover_state(Vector3<double>(0, 0, 1)), c, continuous_rk4(8.0));
    REQUIRE(tr2.status == quadcopter::Status::success);
    CHECK((tr2.x.row(tr2.x.rows() - 1).transpose().head<3>() - fig8->at(8.0).pos).norm() < 1e-3);
  }
}

TEST_CASE("se3: du/dx by AutoDiff of the law matches central differences", "[se3]") {
  // Near the reference, where no rotor saturates (at a stopped rotor d sqrt is infinite).
  const Params<double> p;
  auto ref = std::make_shared<quadcopter::LemniscateReference>(Vector3<double>(0, 0, 1), 1.0, 1.0, 5.0);
  quadcopter::Se3Controller c(p, ref);
  State x = generic_state() * 0.002;
  x.head<3>() += ref->at(0.8).pos;
  x.segment<3>(3) += ref->at(0.8).vel;
  quadcopter::Controller::InputJacobian J, J_fd;
  REQUIRE(quadcopter::input_jacobian(c, 0.8, x, J));
  for (int j = 0; j < 12; ++j) {
    State xp = x, xm = x;
    xp[j] += 1e-6;
    xm[j] -= 1e-6;
    J_fd.col(j) = (c.rotor_speeds(0.8, xp) - c.rotor_speeds(0.8, xm)) / 2e-6;
  }
  CHECK((J - J_fd).cwiseAbs().maxCoeff() < 1e-5 * J_fd.cwiseAbs().maxCoeff());
}

TEST_CASE("se3: bad gains and a null reference are refused", "[se3]") {
  quadcopter::Se3Gains k;
  k.k_R[1] = 0.0;
  CHECK_THROWS_WITH(quadcopter::Se3Controller(Params<double>{}, std::make_shared<quadcopter::HoverReference>(), k),
                    Catch::Contains("k_R"));
  CHECK_THROWS_WITH(quadcopter::Se3Controller(Params<double>{}, nullptr), Catch::Contains("null"));
  CHECK_THROWS_AS(quadcopter::LemniscateReference(Vector3<double>::Zero(), 1, 1, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(quadcopter::HoverReference(Vector3<double>(0, NAN, 0)), std::invalid_argument);
}

TEST_CASE("se3: a pitch flip through theta = 90 deg on the quaternion model, where the Euler model stops", "[se3][quaternion]") {
  const Params<double> p;
  auto flip = std::make_shared<quadcopter::FlipReference>(Vector3<double>(0, 0, 2), 0.5, 0.8, p.m * p.g);
  quadcopter::Se3Controller c(p, flip);
  const quadcopter::NewtonEulerQuaternion<double> quat(p);
  const NewtonEuler<double> euler(p);
  const auto tr = quadcopter::simulate(quat, quat.hover_state(Vector3<double>(0, 0, 2)), c, continuous_rk4(5.0));
  REQUIRE(tr.status == quadcopter::Status::success);
  // The body's x axis turned a full circle about y: its z component went through +-1.
  double lowest = 1.0, highest = -1.0;
  for (Eigen::Index i = 0; i < tr.x.rows(); ++i) {
    const Matrix3<double> R = quadcopter::attitude_of(Eigen::Matrix<double, 13, 1>(tr.x.row(i).transpose()));
    lowest = std::min(lowest, R(2, 0)), highest = std::max(highest, R(2, 0));
  }
  CHECK(lowest < -0.99);
  CHECK(highest > 0.99);
  const Eigen::Matrix<double, 13, 1> xf = tr.x.row(tr.x.rows() - 1).transpose();
  CHECK((xf.head<3>() - Vector3<double>(0, 0, 2)).norm() < 5e-3);       // back at the set point
  CHECK(std::abs(std::abs(xf[6]) - 1.0) < 1e-6);                        // level, q = +-1
  CHECK(std::abs(xf.segment<4>(6).norm() - 1.0) < 1e-12);               // unit quaternion kept
  const auto te = quadcopter::simulate(euler, euler.hover_state(Vector3<double>(0, 0, 2)), c, continuous_rk4(5.0));
  CHECK(te.status == quadcopter::Status::euler_singularity);
}
