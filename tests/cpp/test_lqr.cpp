// Controllability, stability classification and the LQR (CARE) solver; Tang & Phelps reproduced.
#include "compiled_once.hpp"  // lqr() compiled once; first
#include <algorithm>

#include "test_support.hpp"

using namespace qct;
using Eigen::MatrixXd;
using Catch::Matchers::Contains;

namespace {
double care_residual(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R, const MatrixXd& P) {
  return (A.transpose() * P + P * A - P * B * R.inverse() * B.transpose() * P + Q).norm();
}
}  // namespace

TEST_CASE("Tang-Phelps section 3.1: closed-loop eigenvalues of the printed A, B with Q = I, R = I", "[lqr][tang_phelps][errata]") {
  const auto tp = quadcopter::tang_phelps_printed_linearization();
  const MatrixXd A = tp.A, B = tp.B;
  CHECK(quadcopter::matrix_rank(quadcopter::controllability_matrix(A, B)) == 12);  // section 2.2
  const auto res = quadcopter::lqr(A, B, MatrixXd::Identity(12, 12), MatrixXd::Identity(4, 4));
  CHECK(res.residual < 1e-13);
  // Section 3.1, as printed (four decimals).
  const std::vector<std::complex<double>> printed = {
      {-0.4060, 0.7499}, {-0.4060, -0.7499}, {-0.0599, 0}, {-0.8997, 0.4991}, {-0.8997, -0.4991}, {-0.5310, 0},
      {-0.7864, 0.2218}, {-0.7864, -0.2218}, {-0.6126, 1.1457}, {-0.6126, -1.1457}, {-1.0607, 0.1598},
      {-1.0607, -0.1598}};
  Eigen::VectorXcd pv(12);
  for (int i = 0; i < 12; ++i) pv[i] = printed[i];
  // Match each printed eigenvalue to the nearest computed one; all twelve must be used once.
  std::vector<bool> used(12, false);
  for (int i = 0; i < 12; ++i) {
    int best = -1;
    for (int j = 0; j < 12; ++j)
      if (!used[j] && (best < 0 || std::abs(res.closed_loop_eigenvalues[j] - pv[i]) <
                                        std::abs(res.closed_loop_eigenvalues[best] - pv[i])))
        best = j;
    used[best] = true;
    const std::complex<double> ours = res.closed_loop_eigenvalues[best];
    INFO("paper " << pv[i] << ", engine " << ours);
    CHECK(std::abs(ours.real() - pv[i].real()) <= 5e-5 + 1e-12);  // equal to the four decimals printed
    CHECK(std::abs(ours.imag() - pv[i].imag()) <= 5e-5 + 1e-12);
  }
  // The gain is R^-1 B^T P and P is symmetric positive definite.
  CHECK((res.K - B.transpose() * res.P).norm() < 1e-12);
  CHECK((res.P - res.P.transpose()).norm() == 0.0);
  CHECK(Eigen::SelfAdjointEigenSolver<MatrixXd>(res.P).eigenvalues().minCoeff() > 0);
}

TEST_CASE("Tang-Phelps section 2.3: the printed A is unstable with minimal polynomial x^4 + 0.5342 x^3", "[lqr][tang_phelps][errata]") {
  const auto rep = quadcopter::stability(quadcopter::tang_phelps_printed_linearization().A);
  CHECK(rep.classification == quadcopter::Stability::unstable);
  REQUIRE(rep.minimal_polynomial.size() == 5);
  CHECK(rep.minimal_polynomial[0] == Approx(1.0));
  CHECK(rep.minimal_polynomial[1] == Approx(0.5342).epsilon(1e-6));
  CHECK(rep.minimal_polynomial.tail<3>().norm() < 1e-9);
  CHECK(rep.eigenvalues.size() == 12);  // the paper lists 13 (erratum TP6)
  int zeros = 0;
  for (const auto& e : rep.distinct)
    if (e.value == 0.0) {
      zeros = e.algebraic_multiplicity;
      CHECK(e.index == 3);
    }
  CHECK(zeros == 9);
}

TEST_CASE("stability classifies the three cases by the minimal polynomial", "[lqr]") {
  MatrixXd A(2, 2);
  A << -1, 0, 0, -2;
  CHECK(quadcopter::stability(A).classification == quadcopter::Stability::asymptotically_stable);
  A << 0, 0, 0, -2;  // simple zero root
  CHECK(quadcopter::stability(A).classification == quadcopter::Stability::marginally_stable);
  A << 0, 0, 0, 0;  // double eigenvalue 0 but diagonal: the minimal polynomial is s, so marginal
  CHECK(quadcopter::stability(A).classification == quadcopter::Stability::marginally_stable);
  A << 0, 1, 0, 0;  // Jordan block: s^2, unstable
  CHECK(quadcopter::stability(A).classification == quadcopter::Stability::unstable);
  A << 0, 1, -1, 0;  // simple +-i
  CHECK(quadcopter::stability(A).classification == quadcopter::Stability::marginally_stable);
  A << 0.1, 0, 0, -1;
  CHECK(quadcopter::stability(A).classification == quadcopter::Stability::unstable);
}

TEST_CASE("lqr matches the closed form of an ill-conditioned double integrator", "[lqr]") {
  MatrixXd A(2, 2), B(2, 1), Q(2, 2), R(1, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  for (const auto& [q1, q2, r] : {std::tuple{1.0, 1.0, 1.0}, std::tuple{1e8, 1e-6, 1e-4}, std::tuple{1e-6, 1e6, 1e3}}) {
    Q << q1, 0, 0, q2;
    R << r;
    const auto res = quadcopter::lqr(A, B, Q, R);
    const double k1 = std::sqrt(q1 / r), k2 = std::sqrt((q2 + 2 * std::sqrt(q1 * r)) / r);
    INFO("q1 " << q1 << " q2 " << q2 << " r " << r << " K " << res.K);
    CHECK(res.K(0, 0) == Approx(k1).epsilon(1e-10));
    CHECK(res.K(0, 1) == Approx(k2).epsilon(1e-10));
    CHECK(care_residual(A, B, Q, R, res.P) <= 1e-12 * std::max({1.0, Q.norm(), res.P.norm()}));
  }
}

TEST_CASE("lqr refuses problems without a stabilising solution and bad weights", "[lqr]") {
  MatrixXd A(2, 2), B(2, 1), Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  A << 1, 0, 0, -1;
  B << 0, 1;  // the unstable mode at +1 is not controllable
  CHECK_THROWS_WITH(quadcopter::lqr(A, B, Q, R), Contains("not stabilisable"));
  A << 0, 1, -1, 0;
  B << 0, 1;
  CHECK_THROWS_WITH(quadcopter::lqr(A, B, MatrixXd::Zero(2, 2), R), Contains("not seen by Q"));
  A << 0, 1, 0, 0;
  MatrixXd Qn(2, 2);
  Qn << 1, 2, 0, 1;
  CHECK_THROWS_WITH(quadcopter::lqr(A, B, Qn, R), Contains("Q must be symmetric"));
  Qn << 1, 0, 0, -1;
  CHECK_THROWS_WITH(quadcopter::lqr(A, B, Qn, R), Contains("positive semi-definite"));
  CHECK_THROWS_WITH(quadcopter::lqr(A, B, Q, -R), Contains("R must be positive definite"));
  CHECK_THROWS_WITH(quadcopter::lqr(A, B, Q, MatrixXd::Identity(2, 2)), Contains("R must have shape (1, 1)"));
  CHECK_THROWS_WITH(quadcopter::lqr(A, MatrixXd::Ones(3, 1), Q, R), Contains("B must have shape (2, m)"));
  CHECK_THROWS_WITH(quadcopter::lqr(MatrixXd::Ones(2, 3), B, Q, R), Contains("A must be square"));
  // The fuzzer's find: R near DBL_MAX, Q = -DBL_MIN on an unstable scalar plant overflowed P and K to
  // inf while A - B K still looked stable.
  MatrixXd a1(1, 1), b1(1, 1), q1(1, 1), r1(1, 1);
  a1 << 1.1372383865655635, b1 << 1.1372549019607843, q1 << -2.2250738585072014e-308, r1 << 9.235207869292679e+307;
  CHECK_THROWS_WITH(quadcopter::lqr(a1, b1, q1, r1), Contains("not finite; the problem is too ill-conditioned"));
}

TEST_CASE("LQR on the exact Newton-Euler linearisation returns the nonlinear model to hover", "[lqr][newton_euler]") {
  const NewtonEuler<double> model;
  const double wh = quadcopter::hover_speed(model.params());
  // Bryson's rule: unit state deviations (1 m, 1 m/s, 1 rad, 1 rad/s) against 20 rad/s of rotor speed.
  // For squared speeds the same weight maps through d(w^2) = 2 w_h dw, so both designs share P.
  const MatrixXd Q = MatrixXd::Identity(12, 12), R_w = MatrixXd::Identity(4, 4) / (20.0 * 20.0);
  const MatrixXd R_u = R_w / (4 * wh * wh);
  quadcopter::LqrResult d_w, d_u;
  const auto c_w = quadcopter::design_hover_lqr(model, Q, R_w, quadcopter::InputKind::rotor_speeds,
                                                Eigen::Vector3d::Zero(), 0.0, &d_w);
  const auto c_u = quadcopter::design_hover_lqr(model, Q, R_u, quadcopter::InputKind::squared_rotor_speeds,
                                                Eigen::Vector3d::Zero(), 0.0, &d_u);
  CHECK(d_w.residual < 1e-12);
  CHECK(d_u.residual < 1e-12);
  CHECK((d_w.P - d_u.P).norm() < 1e-9 * d_w.P.norm());
  CHECK((d_u.K - 2 * wh * d_w.K).norm() < 1e-9 * d_u.K.norm());
  for (int i = 0; i < 12; ++i) CHECK(d_w.closed_loop_eigenvalues[i].real() < 0);
  State x0 = State::Zero();
  x0[quadcopter::idx::y] = 1.0;  // Tang & Phelps' initial condition
  x0[quadcopter::idx::psi] = M_PI / 4;
  quadcopter::SimulateOptions opt;
  opt.t_final = 20.0;
  opt.dt = 1e-3;
  for (const auto* ctrl : {&c_w, &c_u}) {
    const auto tr = quadcopter::simulate(model, x0, *ctrl, opt);
    REQUIRE(tr.ok());
    const State x10 = tr.x.row(10000).transpose(), xf = tr.x.row(tr.x.rows() - 1).transpose();
    INFO("state at 10 s " << x10.transpose() << "\nstate at 20 s " << xf.transpose());
    CHECK(x10.head<3>().norm() < 5e-3);                 // back over the origin within 10 s...
    CHECK(std::abs(x10[quadcopter::idx::psi]) < 5e-3);  // ...and facing psi = 0
    CHECK(xf.norm() < 1e-4);                            // at rest at 20 s
    CHECK((tr.u.array() >= 0).all());
  }
}

TEST_CASE("Tang-Phelps section 3.2 with the printed matrices: uncontrolled rests, LQR settles", "[lqr][tang_phelps][errata]") {
  const auto tp = quadcopter::tang_phelps_printed_linearization();
  const MatrixXd A = tp.A, B = tp.B;
  // Uncontrolled (u = 0): X0 is an equilibrium of the printed A, so nothing moves (erratum TP10).
  CHECK((A * tp.x0).norm() == 0.0);
  const auto free = quadcopter::linear_response(A, B, MatrixXd::Zero(4, 12), tp.x0, 10.0, 501);
  CHECK((free.x.row(500).transpose() - tp.x0).norm() == 0.0);
  // LQR (Q = I, R = I), 10 s, 501 samples as in Appendix A.
  const auto res = quadcopter::lqr(A, B, MatrixXd::Identity(12, 12), MatrixXd::Identity(4, 4));
  const auto cl = quadcopter::linear_response(A, B, res.K, tp.x0, 10.0, 501);
  REQUIRE(cl.t.size() == 501);
  CHECK(cl.t[500] == 10.0);
  auto row = [&](double t) { return Eigen::VectorXd(cl.x.row(static_cast<Eigen::Index>(std::lround(t * 50))).transpose()); };
  // "the position of quadcopter reaches original point after 6 seconds"
  CHECK(row(6.0).head(3).norm() < 5e-3);
  // "After 6 seconds, all of roll angle, pitch angle, and yaw angle goes to zero"
  CHECK(row(6.0).segment(6, 3).norm() < 5e-3);
  // "After 8 seconds, the velocity of quadcopter becomes zeros"
  CHECK(row(8.0).segment(3, 3).norm() < 1e-2);
  // Exact: the samples equal expm((A - B K) t) x0.
  const Eigen::VectorXd ref = ((A - B * res.K) * 7.3).exp() * tp.x0;
  const auto fine = quadcopter::linear_response(A, B, res.K, tp.x0, 7.3, 2);
  CHECK((Eigen::VectorXd(fine.x.row(1).transpose()) - ref).norm() < 1e-12);
  CHECK((Eigen::VectorXd(cl.u.row(0).transpose()) + res.K * tp.x0).norm() < 1e-15);
  CHECK_THROWS_WITH(quadcopter::linear_response(A, B, res.K.transpose(), tp.x0, 10.0, 501), Contains("K must have shape (4, 12)"));
}

TEST_CASE("stability, lqr and matrix_rank on the review's edge cases", "[lqr]") {
  using quadcopter::Stability;
  MatrixXd A = Eigen::Vector2d(0.0, -1e-4).asDiagonal();
  CHECK(quadcopter::stability(A).classification == Stability::marginally_stable);  // -1e-4 is not 0
  A = Eigen::Vector3d(0.0, 0.0, -1e-3).asDiagonal();
  const auto rep = quadcopter::stability(A);
  CHECK(rep.classification == Stability::marginally_stable);  // diagonal: zero has index 1
  CHECK(rep.minimal_polynomial.size() == 3);                  // s (s + 1e-3)
  CHECK_THROWS_AS(quadcopter::stability(A, -1.0), std::invalid_argument);
  // An unstable mode that Q does not see is still stabilised: scalar a = 1, b = 1, q = 0, r = 1 gives P = 2.
  const auto res = quadcopter::lqr(MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1), MatrixXd::Zero(1, 1), MatrixXd::Ones(1, 1));
  CHECK(res.P(0, 0) == Approx(2.0).epsilon(1e-12));
  CHECK(res.closed_loop_eigenvalues[0].real() == Approx(-1.0));
  // Ranks are relative to the largest singular value.
  CHECK(quadcopter::matrix_rank(1e-12 * MatrixXd::Identity(3, 3)) == 3);
  CHECK(quadcopter::matrix_rank(MatrixXd::Zero(3, 3)) == 0);
  CHECK_THROWS_AS(quadcopter::matrix_rank(MatrixXd::Identity(2, 2), -1.0), std::invalid_argument);
}
