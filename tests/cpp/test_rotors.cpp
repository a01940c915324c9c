#include "test_support.hpp"

using namespace qct;
using quadcopter::Vector3;

TEST_CASE("The forward map eq. (6)-(8) and the inverse map eq. (24) are inverses", "[rotors]") {
  const Params<double> p;
  const Input omega(600.0, 640.0, 585.0, 655.0);
  const auto w = quadcopter::rotor_wrench(p, omega);
  // Forward then inverse recovers the squared speeds...
  const Input w2 = quadcopter::squared_rotor_speeds(p, w.thrust, w.tau_B);
  CHECK(rel_err(w2, Input(omega.cwiseProduct(omega))) < 1e-13);
  CHECK(rel_err(quadcopter::rotor_speeds(p, w.thrust, w.tau_B), omega) < 1e-13);
  // ...and inverse then forward recovers the wrench.
  const double T = 5.1;
  const Vector3<double> tau(0.012, -0.02, 0.004);
  const auto back = quadcopter::rotor_wrench(p, quadcopter::rotor_speeds(p, T, tau));
  CHECK(back.thrust == Approx(T).epsilon(1e-13));
  CHECK((back.tau_B - tau).norm() < 1e-15);
  // The mixer matrix is the same linear map.
  Eigen::Vector4d lhs;
  lhs << w.thrust, w.tau_B;
  CHECK(rel_err(quadcopter::mixer_matrix(p) * omega.cwiseProduct(omega), lhs) < 1e-14);
}

TEST_CASE("Torque signs follow Luukkonen section 3 and the rotor layout", "[rotors]") {
  const Params<double> p;
  const double wh = quadcopter::hover_speed(p);
  CHECK(wh == Approx(std::sqrt(0.468 * 9.81 / (4 * 2.980e-6))));
  CHECK(quadcopter::rotor_wrench(p, Input::Constant(wh)).thrust == Approx(p.m * p.g));
  const double d = 10.0;
  // Raising rotor 4 (at +y_B) and lowering rotor 2 rolls positively.
  CHECK(quadcopter::rotor_wrench(p, Input(wh, wh - d, wh, wh + d)).tau_B[0] > 0);
  // Raising rotor 3 (at -x_B) and lowering rotor 1 pitches positively.
  CHECK(quadcopter::rotor_wrench(p, Input(wh - d, wh, wh + d, wh)).tau_B[1] > 0);
  // Raising rotors 1 and 3 (clockwise, so their drag torque on the body is counter-clockwise) yaws positively.
  const auto yaw = quadcopter::rotor_wrench(p, Input(wh + d, wh - d, wh + d, wh - d));
  CHECK(yaw.tau_B[2] > 0);
  CHECK(yaw.tau_B.head<2>().norm() == 0.0);
  // The body yaws against the spin of the rotors that speed up: rotors 1 and 3 have spin -1.
  CHECK(quadcopter::kRotorSpin[0] == -1);
  CHECK(quadcopter::kRotorSpin[2] == -1);
  CHECK(quadcopter::rotor_spin_sum(p, Input(wh + d, wh - d, wh + d, wh - d)) == Approx(-4 * d));
}

TEST_CASE("The printed eq. (24) inverts a yaw torque of the opposite sign (erratum E1)", "[rotors][errata]") {
  const Params<double> p;
  const double T = 4.6;
  const Vector3<double> tau(0.0, 0.0, 0.01);
  // Eq. (24) as printed.
  Input printed;
  printed << T / (4 * p.k) - tau[1] / (2 * p.k * p.l) - tau[2] / (4 * p.b),
      T / (4 * p.k) - tau[0] / (2 * p.k * p.l) + tau[2] / (4 * p.b),
      T / (4 * p.k) + tau[1] / (2 * p.k * p.l) - tau[2] / (4 * p.b),
      T / (4 * p.k) + tau[0] / (2 * p.k * p.l) + tau[2] / (4 * p.b);
  const auto w_printed = quadcopter::rotor_wrench(p, Input(printed.cwiseSqrt()));
  // It lowers rotors 1 and 3, which section 3 says yaws negatively: the torque comes out reversed.
  CHECK(w_printed.tau_B[2] == Approx(-tau[2]).epsilon(1e-12));
  const auto w_ours = quadcopter::rotor_wrench(p, quadcopter::rotor_speeds(p, T, tau));
  CHECK(w_ours.tau_B[2] == Approx(tau[2]).epsilon(1e-12));
}

TEST_CASE("rotor_speeds refuses infeasible requests and names the rotor", "[rotors]") {
  using Catch::Matchers::Contains;
  Params<double> p;
  // A roll torque larger than the thrust allows needs a negative squared speed on rotor 2.
  CHECK_THROWS_WITH(quadcopter::rotor_speeds(p, 1.0, Vector3<double>(0.5, 0, 0)), Contains("rotor 2"));
  p.omega_max = 700.0;
  CHECK_THROWS_AS(quadcopter::rotor_speeds(p, 4 * p.k * 710.0 * 710.0, Vector3<double>::Zero()), std::domain_error);
  CHECK_NOTHROW(quadcopter::rotor_speeds(p, 4 * p.k * 690.0 * 690.0, Vector3<double>::Zero()));
}

TEST_CASE("rotor_speeds takes the inverse map's round-off at a stopped or full-speed rotor as feasible", "[rotors]") {
  Params<double> p;
  p.omega_max = 700.0;
  // Forward then inverse of a stopped rotor 1 gives w1^2 of about -1e-14, not 0.
  const Input stopped(0.0, 0.0, 0.0, 10.0);
  const auto w = quadcopter::rotor_wrench(p, stopped);
  const Input back = quadcopter::rotor_speeds(p, w.thrust, w.tau_B);
  CHECK((back - stopped).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(back[0] == 0.0);
  // All rotors at omega_max: within rounding of the limit, returned as the limit.
  const Input full = Input::Constant(700.0);
  const auto wf = quadcopter::rotor_wrench(p, full);
  CHECK((quadcopter::rotor_speeds(p, wf.thrust, wf.tau_B) - full).cwiseAbs().maxCoeff() < 1e-9);
  // A real deficit, far beyond rounding (w1^2 = w3^2 = -1e-6 rad^2/s^2), is still refused.
  const Vector3<double> tau = w.tau_B + Vector3<double>(0.0, 0.0, -4.0 * p.b * 1e-6);
  CHECK_THROWS_AS(quadcopter::rotor_speeds(p, w.thrust, tau), std::domain_error);
}
