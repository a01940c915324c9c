#include <Eigen/Geometry>

#include "test_support.hpp"

using namespace qct;
using quadcopter::Matrix3;
using quadcopter::Vector3;

namespace {
Matrix3<double> zyx(const Vector3<double>& eta) {
  using Eigen::AngleAxisd;
  return (AngleAxisd(eta[2], Vector3<double>::UnitZ()) * AngleAxisd(eta[1], Vector3<double>::UnitY()) *
          AngleAxisd(eta[0], Vector3<double>::UnitX()))
      .toRotationMatrix();
}
Matrix3<double> hat(const Vector3<double>& w) {
  Matrix3<double> S;
  S << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
  return S;
}
}  // namespace

TEST_CASE("R_WB of eq. (3) is Rz(psi) Ry(theta) Rx(phi) and a rotation", "[rotation]") {
  for (const Vector3<double>& eta : {Vector3<double>(0.1, -0.4, 2.0), Vector3<double>(-1.2, 1.1, -3.0),
                                    Vector3<double>(0.0, 0.0, 0.0), Vector3<double>(3.0, -1.5, 0.7)}) {
    const Matrix3<double> R = quadcopter::rotation_WB(eta);
    CHECK((R - zyx(eta)).norm() < 1e-14);
    CHECK((R.transpose() * R - Matrix3<double>::Identity()).norm() < 1e-14);
    CHECK(R.determinant() == Approx(1.0).margin(1e-14));
  }
}

TEST_CASE("W_eta and W_eta^-1 of eq. (4) are inverses and match the kinematics of R_WB", "[rotation]") {
  const Vector3<double> eta(0.3, -0.6, 1.1), w_B(0.7, -1.3, 0.4);
  const Matrix3<double> W = quadcopter::euler_rates_to_body(eta);
  const Matrix3<double> Wi = quadcopter::body_to_euler_rates(eta);
  CHECK((W * Wi - Matrix3<double>::Identity()).norm() < 1e-14);
  // R_dot = R [w_B]x: differentiate R(eta + eta_dot t) at t = 0 by central differences.
  const Vector3<double> eta_dot = Wi * w_B;
  const double h = 1e-6;
  const Matrix3<double> Rdot =
      (quadcopter::rotation_WB(Vector3<double>(eta + h * eta_dot)) -
       quadcopter::rotation_WB(Vector3<double>(eta - h * eta_dot))) / (2 * h);
  CHECK((Rdot - quadcopter::rotation_WB(eta) * hat(w_B)).norm() < 1e-8);
}

TEST_CASE("d/dt W_eta^-1 matches differentiation, the printed eq. (12) does not (errata E3, E4)", "[rotation][errata]") {
  const Vector3<double> eta(0.4, 0.5, -0.3), eta_dot(0.9, -0.7, 0.5);
  const double h = 1e-6;
  const Matrix3<double> numeric = (quadcopter::body_to_euler_rates(Vector3<double>(eta + h * eta_dot)) -
                                   quadcopter::body_to_euler_rates(Vector3<double>(eta - h * eta_dot))) /
                                  (2 * h);
  const Matrix3<double> ours = quadcopter::body_to_euler_rates_dot(eta, eta_dot);
  CHECK((ours - numeric).norm() < 1e-8);

  // The matrix as printed in Luukkonen eq. (12).
  const double sp = std::sin(eta[0]), cp = std::cos(eta[0]), ct = std::cos(eta[1]), tt = std::tan(eta[1]);
  const double pd = eta_dot[0], td = eta_dot[1];
  Matrix3<double> printed;
  printed << 0, pd * cp * tt + td * sp / (ct * ct), -pd * sp * ct + td * cp / (ct * ct),
      0, -pd * sp, -pd * cp,
      0, pd * cp / ct + pd * sp * tt / ct, -pd * sp / ct + td * cp * tt / ct;
  const Matrix3<double> diff = (printed - numeric).cwiseAbs();
  CHECK(diff(0, 2) > 0.1);  // E3: -phidot S_phi C_theta should be -phidot S_phi T_theta
  CHECK(diff(2, 1) > 0.1);  // E4: second phidot should be thetadot
  // Every other entry of the printed matrix is right.
  Matrix3<double> others = diff;
  others(0, 2) = others(2, 1) = 0.0;
  CHECK(others.maxCoeff() < 1e-8);
}

TEST_CASE("W_eta is singular exactly at theta = +-90 deg (erratum E5)", "[rotation][errata]") {
  CHECK(quadcopter::is_euler_singular(M_PI / 2));
  CHECK(quadcopter::is_euler_singular(-M_PI / 2));
  CHECK(quadcopter::is_euler_singular(3 * M_PI / 2));
  CHECK_FALSE(quadcopter::is_euler_singular(0.0));
  CHECK_FALSE(quadcopter::is_euler_singular(1.5));
  // det W_eta = cos(theta): zero at (2k-1) pi / 2, whatever phi is (the paper prints "(2k-1) phi / 2").
  for (double phi : {0.0, 0.3, 1.0, 2.0}) {
    CHECK(quadcopter::euler_rates_to_body(Vector3<double>(phi, M_PI / 2, 0.2)).determinant() ==
          Approx(0.0).margin(1e-15));
    CHECK(quadcopter::euler_rates_to_body(Vector3<double>(phi, 0.7, 0.2)).determinant() ==
          Approx(std::cos(0.7)));
  }
}

TEST_CASE("J = W^T I W matches the printed eq. (16), the energy of eq. (17) needs eta_dot, not eta_ddot (erratum E6)",
          "[rotation][errata]") {
  const double Ixx = 4.0e-3, Iyy = 6.0e-3, Izz = 8.8e-3;
  const Vector3<double> eta(0.4, -0.3, 1.0), eta_dot(0.7, -1.1, 0.5), eta_ddot(3.0, 2.0, -4.0);
  const Matrix3<double> W = quadcopter::euler_rates_to_body(eta);
  const Matrix3<double> J = W.transpose() * Eigen::Vector3d(Ixx, Iyy, Izz).asDiagonal() * W;
  const double sp = std::sin(eta[0]), cp = std::cos(eta[0]), st = std::sin(eta[1]), ct = std::cos(eta[1]);
  Matrix3<double> printed;
  printed << Ixx, 0, -Ixx * st,
      0, Iyy * cp * cp + Izz * sp * sp, (Iyy - Izz) * cp * sp * ct,
      -Ixx * st, (Iyy - Izz) * cp * sp * ct, Ixx * st * st + Iyy * sp * sp * ct * ct + Izz * cp * cp * ct * ct;
  CHECK((J - printed).norm() < 1e-15);
  const Vector3<double> w_B = W * eta_dot;
  const double E_rot = 0.5 * w_B.dot(Eigen::Vector3d(Ixx, Iyy, Izz).cwiseProduct(w_B));
  CHECK(0.5 * eta_dot.dot(J * eta_dot) == Approx(E_rot).epsilon(1e-14));
  CHECK(std::abs(0.5 * eta_ddot.dot(J * eta_ddot) - E_rot) > 0.1 * E_rot);
}

TEST_CASE("The roll command of eq. (26) needs the norm of d, not its square (erratum E7)", "[rotation][errata]") {
  // Thrust must point along d = (dx, dy, dz + g): R_WB(phi, theta, psi) e3 = d / |d|.
  const double g = 9.81, psi = 0.6;
  const Vector3<double> d(1.3, -2.1, 0.8 + g);
  auto thrust_dir = [&](double phi) {
    const double theta = std::atan((d[0] * std::cos(psi) + d[1] * std::sin(psi)) / d[2]);
    return Vector3<double>(quadcopter::rotation_WB(Vector3<double>(phi, theta, psi)).col(2));
  };
  const double num = d[0] * std::sin(psi) - d[1] * std::cos(psi);
  const double phi_fixed = std::asin(num / d.norm());
  const double phi_printed = std::asin(num / d.squaredNorm());
  CHECK((thrust_dir(phi_fixed) - d.normalized()).norm() < 1e-14);
  CHECK((thrust_dir(phi_printed) - d.normalized()).norm() > 0.1);
}
