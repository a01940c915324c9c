// Controllers, allocation, trajectory generation and the papers' closed-loop scenarios.
#include <random>

#include "compiled_once.hpp"  // lqr() and the scenarios' simulations compiled once; before the registry
#include <quadcopter/sim/scenarios.hpp>
#include "test_support.hpp"

#include <unsupported/Eigen/AutoDiff>

using namespace qct;
using quadcopter::Allocation;
using quadcopter::FlatOutput;
using quadcopter::JounceAxis;
using quadcopter::JounceTrajectory;
using quadcopter::Vector3;
namespace idx = quadcopter::idx;

using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 12, 1>>;
template class quadcopter::NewtonEulerInWindField<double>;
template class quadcopter::NewtonEulerInWindField<float>;
template class quadcopter::NewtonEulerInWindField<AD>;
template class quadcopter::LinearModel<double>;
template class quadcopter::LinearModel<float>;
template class quadcopter::LinearModel<AD>;
template struct quadcopter::Jet2<double>;
template struct quadcopter::Jet2<float>;
template quadcopter::TiltThrust<float> quadcopter::tilt_thrust(const Params<double>&, const float&, const float&,
                                                               const float&, const float&) noexcept;
template quadcopter::TiltThrust<quadcopter::Jet2<double>> quadcopter::tilt_thrust(
    const Params<double>&, const quadcopter::Jet2<double>&, const quadcopter::Jet2<double>&,
    const quadcopter::Jet2<double>&, const quadcopter::Jet2<double>&) noexcept;

namespace {
/// Position error of a trajectory against a plan: max over all samples and over t >= t_from.
std::pair<double, double> tracking_error(const quadcopter::Trajectory<double>& tr, const JounceTrajectory& plan,
                                         double t_from) {
  double all = 0, late = 0;
  for (Eigen::Index i = 0; i < tr.t.size(); ++i) {
    const double e = (tr.x.row(i).head<3>().transpose() - plan.at(tr.t[i]).pos).norm();
    all = std::max(all, e);
    if (tr.t[i] >= t_from) late = std::max(late, e);
  }
  return {all, late};
}
State row(const quadcopter::Trajectory<double>& tr, double t) {
  Eigen::Index i = 0;
  while (i + 1 < tr.t.size() && tr.t[i] < t - 1e-12) ++i;
  return tr.x.row(i).transpose();
}
}  // namespace

TEST_CASE("Jet2 propagates first and second derivatives exactly", "[control]") {
  using J = quadcopter::Jet2<double>;
  // f(t) = asin(sin(t) / sqrt(1 + t^2)) + atan(t^2 / (2 + cos t)) at t = 0.7, against central differences.
  auto f = [](auto t) {
    using std::asin, std::atan, std::cos, std::sin, std::sqrt;
    return asin(sin(t) / sqrt(t * t + 1.0)) + atan(t * t / (cos(t) + 2.0));
  };
  const double t0 = 0.7, h = 1e-4;
  const J r = f(J(t0, 1.0, 0.0));
  CHECK(r.v == Approx(f(t0)).epsilon(1e-15));
  CHECK(r.d == Approx((f(t0 + h) - f(t0 - h)) / (2 * h)).epsilon(1e-8));
  CHECK(r.dd == Approx((f(t0 + h) - 2 * f(t0) + f(t0 - h)) / (h * h)).epsilon(1e-5));
}

TEST_CASE("Jounce plan of eq. (28) (erratum E9): closed form, ends at rest, scales with a", "[control][errata]") {
  const JounceAxis ax(1.0, 0.5, 2.0);  // section 5.1's example
  REQUIRE(ax.duration() == Approx(6.0));
  // Closed form against a fine trapezoid integration of the snap.
  const int n = 600000;
  const double h = ax.duration() / n;
  double jerk = 0, acc = 0, vel = 0, pos = 0, s_prev = ax.at(0).snap;
  double worst = 0;
  for (int i = 1; i <= n; ++i) {
    const quadcopter::AxisDerivatives d = ax.at(i * h);
    const double jn = jerk + 0.5 * h * (s_prev + d.snap);
    const double an = acc + 0.5 * h * (jerk + jn);
    const double vn = vel + 0.5 * h * (acc + an);
    pos += 0.5 * h * (vel + vn);
    jerk = jn, acc = an, vel = vn, s_prev = d.snap;
    if (i % 1000 == 0) worst = std::max({worst, std::abs(d.jerk - jerk), std::abs(d.acc - acc), std::abs(d.vel - vel), std::abs(d.pos - pos)});
  }
  CHECK(worst < 1e-8);
  // At rest at the end: jerk, acceleration and velocity back to zero; constant velocity while coasting.
  const auto end = ax.at(ax.t_end());
  CHECK(std::abs(end.jerk) < 1e-12);
  CHECK(std::abs(end.acc) < 1e-12);
  CHECK(std::abs(end.vel) < 1e-12);
  CHECK(ax.at(2.0).vel == Approx(ax.cruise_velocity()).epsilon(1e-12));
  CHECK(ax.at(3.0).acc == Approx(0.0).margin(1e-12));
  CHECK(ax.displacement() == Approx(0.670974).epsilon(1e-5));
  // Linear in a: a plan for a distance hits it; negative distances go the other way.
  const JounceAxis back = JounceAxis::for_displacement(-2.5, 0.5, 1.0, 3.0, 1.0);
  CHECK(back.at(back.t_end() + 1.0).pos == Approx(-1.5).epsilon(1e-12));
  CHECK(back.at(2.0).pos == 1.0);  // before t0: at rest at p0
  CHECK_THROWS_AS(JounceAxis(1.0, 0.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(JounceAxis(1.0, 0.5, -1.0), std::invalid_argument);
}

TEST_CASE("Inversion eq. (26): R_WB(phi, theta, psi) T e3 = m (d + g e3) (forward vs inverse, erratum E7)", "[control]") {
  const Params<double> p;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int k = 0; k < 200; ++k) {
    const Vector3<double> d(u(rng), u(rng), 0.5 * u(rng));
    const double psi = u(rng);
    const auto tt = quadcopter::tilt_thrust(p, d[0], d[1], d[2], psi);
    const Vector3<double> f = tt.thrust * quadcopter::rotation_WB(Vector3<double>(tt.phi, tt.theta, psi)).col(2);
    CHECK((f - p.m * (d + Vector3<double>(0, 0, p.g))).norm() < 1e-12);
  }
}

TEST_CASE("Inversion torques of eq. (20) give the planned angular accelerations", "[control]") {
  Params<double> p;
  p.I_M = 0.0;  // the rigid-body part alone
  const quadcopter::EulerLagrange<double> el(p);
  const Vector3<double> eta(0.2, -0.3, 0.5), eta_dot(0.4, -0.6, 0.9), eta_ddot(-1.1, 0.7, 0.3);
  const Vector3<double> tau = quadcopter::rigid_body_torques(p, eta, eta_dot, eta_ddot);
  const double T = 5.0;
  const Allocation a = quadcopter::allocate(p, T, tau);
  REQUIRE(a.feasible());
  State x = State::Zero();
  x.segment<3>(idx::euler) = eta;
  x.segment<3>(9) = eta_dot;  // Euler-Lagrange state: angle rates
  const State xd = el.derivative(x, a.omega);
  CHECK((xd.segment<3>(9) - eta_ddot).norm() < 1e-9);
}

TEST_CASE("Inversion torques solve Euler's equation with the full inertia tensor", "[control]") {
  Params<double> p;
  p.I_M = 0.0;
  p.Ixy = 2e-4, p.Ixz = -1e-4, p.Iyz = 5e-5;
  p.validate();
  const Vector3<double> eta(0.2, -0.3, 0.5), eta_dot(0.4, -0.6, 0.9), eta_ddot(-1.1, 0.7, 0.3);
  // W_dot against central differences of W along eta_dot.
  const double h = 1e-6;
  const quadcopter::Matrix3<double> Wd = (quadcopter::euler_rates_to_body(Vector3<double>(eta + h * eta_dot)) -
                                          quadcopter::euler_rates_to_body(Vector3<double>(eta - h * eta_dot))) /
                                         (2 * h);
  CHECK((Wd - quadcopter::euler_rates_to_body_dot(eta, eta_dot)).cwiseAbs().maxCoeff() < 1e-9);
  // The model's body-rate equation given those torques returns the planned w_dot.
  const quadcopter::Matrix3<double> W = quadcopter::euler_rates_to_body(eta);
  const Vector3<double> w = W * eta_dot;
  const Vector3<double> w_dot = W * eta_ddot + quadcopter::euler_rates_to_body_dot(eta, eta_dot) * eta_dot;
  const Vector3<double> tau = quadcopter::rigid_body_torques(p, eta, eta_dot, eta_ddot);
  const auto wd = quadcopter::body_rate_derivative(p, w[0], w[1], w[2], tau, 0.0, true);
  CHECK((Vector3<double>(wd.x, wd.y, wd.z) - w_dot).norm() < 1e-12 * w_dot.norm());
}

TEST_CASE("The inverted plan flies open loop in wind, with products of inertia", "[control][scenarios]") {
  // The inversion compensates the drag on the airspeed (eq. 27 with the wind) and solves Euler's
  // equation with the full tensor: the section 5.1 outcome holds as without them.
  Params<double> p;
  p.wind_x = 2.0, p.wind_y = -1.0, p.wind_z = 0.5;
  p.Ixy = 2e-4, p.Ixz = -1e-4, p.Iyz = 5e-5;
  p.validate();
  const NewtonEuler<double> model(p);
  quadcopter::FeedforwardController ff(p, quadcopter::luukkonen_feedforward_plan());
  quadcopter::SimulateOptions opt;
  opt.t_final = 8.0;
  opt.dt = 1e-3;
  opt.control = quadcopter::ControlMode::continuous;
  // At rest in wind the drone must already lean into it: start on the inversion's attitude (open
  // loop, nothing would correct a level start).
  State x0 = State::Zero();
  const quadcopter::InversionResult r0 = ff.command(0.0, x0);
  x0.segment<3>(idx::euler) = r0.eta;
  x0.segment<3>(idx::body_rates) = quadcopter::euler_rates_to_body(r0.eta) * r0.eta_dot;
  CHECK(r0.eta[1] < -0.05);  // pitched against the +x wind
  const auto tr = quadcopter::simulate(model, x0, ff, opt);
  REQUIRE(tr.ok());
  CHECK(tracking_error(tr, quadcopter::luukkonen_feedforward_plan(), 6.0).first < 1e-6);
  CHECK(tr.x.col(idx::y).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(tr.x.col(idx::z).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("Allocation: exact when feasible, within the bounds always, yaw given up first", "[control]") {
  Params<double> p;
  p.omega_max = 800.0;
  const double wh = quadcopter::hover_speed(p);
  const double T_h = p.m * p.g;
  SECTION("a feasible request is met exactly (forward and inverse rotor maps)") {
    const Vector3<double> tau(0.02, -0.03, 0.004);
    const Allocation a = quadcopter::allocate(p, T_h, tau);
    REQUIRE(a.feasible());
    const auto w = quadcopter::rotor_wrench(p, a.omega);
    CHECK(w.thrust == Approx(T_h).epsilon(1e-13));
    CHECK((w.tau_B - tau).norm() < 1e-13);
    CHECK((a.omega - quadcopter::rotor_speeds(p, T_h, tau)).norm() < 1e-9);
  }
  SECTION("too much yaw: thrust, roll and pitch kept, yaw scaled down") {
    const Vector3<double> tau(0.01, 0.01, 0.5);  // b w^2 ~ 0.04 N m per rotor at hover
    const Allocation a = quadcopter::allocate(p, T_h, tau);
    CHECK(a.saturated == quadcopter::kSaturatedYaw);
    CHECK(a.tilt_scale == 1.0);
    CHECK(a.yaw_scale < 1.0);
    CHECK(a.yaw_scale > 0.0);
    CHECK(a.thrust == Approx(T_h).epsilon(1e-12));
    CHECK((a.tau_B.head<2>() - tau.head<2>()).norm() < 1e-12);
    CHECK(a.tau_B[2] == Approx(a.yaw_scale * tau[2]).epsilon(1e-9));
    CHECK((a.omega.array() <= 800.0 + 1e-9).all());
    CHECK((a.omega.array() >= 0.0).all());
  }
  SECTION("random infeasible requests never leave [0, omega_max]") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int saturated = 0;
    for (int k = 0; k < 2000; ++k) {
      const double T = T_h * (1.0 + 2.0 * u(rng));
      const Vector3<double> tau(0.5 * u(rng), 0.5 * u(rng), 0.1 * u(rng));
      const Allocation a = quadcopter::allocate(p, T, tau);
      REQUIRE((a.omega.array() >= 0.0).all());
      REQUIRE((a.omega.array() <= p.omega_max * (1 + 1e-12)).all());
      saturated += a.feasible() ? 0 : 1;
      // Yaw never costs roll or pitch: without any yaw request the tilt gets no more.
      const Allocation no_yaw = quadcopter::allocate(p, T, Vector3<double>(tau[0], tau[1], 0.0));
      REQUIRE(no_yaw.tilt_scale == a.tilt_scale);
      // Delivered torques keep the requested roll/pitch direction.
      if (a.tilt_scale > 0.0) REQUIRE((a.tau_B.head<2>() - a.tilt_scale * tau.head<2>()).norm() < 1e-9);
    }
    CHECK(saturated > 1000);
  }
  SECTION("thrust beyond the rotors' reach is clipped and reported") {
    const Allocation a = quadcopter::allocate(p, 100.0, Vector3<double>::Zero());
    CHECK((a.saturated & quadcopter::kSaturatedThrust) != 0);
    CHECK((a.omega.array() - 800.0).abs().maxCoeff() < 1e-9);
    const Allocation n = quadcopter::allocate(p, -1.0, Vector3<double>(0.1, 0, 0));
    CHECK((n.saturated & quadcopter::kSaturatedThrust) != 0);
    CHECK(n.omega.isZero());
  }
  CHECK(wh < 800.0);
}

TEST_CASE("Luukkonen section 4: PD stabilisation (eq. 23, Table 2)", "[control][scenarios]") {
  const auto tr = quadcopter::run_scenario("luukkonen-pd");
  REQUIRE(tr.ok());
  // "The altitude and the angles are stabilised to zero value after 5 seconds."
  const State x5 = row(tr, 5.0), x10 = row(tr, 10.0);
  CHECK(std::abs(x5[idx::z]) < 0.1);
  CHECK(x5.segment<3>(idx::euler).cwiseAbs().maxCoeff() < 0.01);  // rad, from 0.17
  CHECK(std::abs(x10[idx::z]) < 0.01);
  // "... it has already moved over 1 meters in the direction of the positive x axis and 0,5 meters in
  // the direction of the negative y axis."
  CHECK(x10[idx::x] > 1.0);
  CHECK(x10[idx::y] == Approx(-0.5).margin(0.05));
}

TEST_CASE("Luukkonen section 5.1: the inverted plan flies the plan open loop", "[control][scenarios]") {
  const auto tr = quadcopter::run_scenario("luukkonen-feedforward");
  REQUIRE(tr.ok());
  // "the simulated position x is the same as the planned position x ... y and z stay as zeroes"
  const auto [all, late] = tracking_error(tr, quadcopter::luukkonen_feedforward_plan(), 6.0);
  CHECK(all < 1e-6);
  CHECK(tr.x.col(idx::y).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(tr.x.col(idx::z).cwiseAbs().maxCoeff() < 1e-6);
  // theta follows the planned acceleration: positive first, then a constant tilt against the drag
  // while coasting, then negative to stop.
  CHECK(row(tr, 1.0)[idx::theta] > 0.005);
  const double coast = quadcopter::luukkonen_feedforward_plan().axes()[0].cruise_velocity();
  CHECK(row(tr, 3.0)[idx::theta] == Approx(std::atan(Params<double>{}.Ax * coast / (Params<double>{}.m * 9.81))).epsilon(1e-4));
  CHECK(row(tr, 5.0)[idx::theta] < -0.005);
}

TEST_CASE("Luukkonen section 5.2: integrated PD (eq. 29-30, Table 3, erratum E10)", "[control][scenarios][errata]") {
  const auto tr = quadcopter::run_scenario("luukkonen-integrated-pd");
  REQUIRE(tr.ok());
  const JounceTrajectory plan = quadcopter::luukkonen_integrated_pd_plan();
  const auto [all, late] = tracking_error(tr, plan, 6.0);
  // "The position of the quadcopter is close to the planned position after 6 seconds but the
  // position keeps fluctuating close to the planned values for several seconds."
  CHECK(late < 0.06);
  CHECK(all > 0.02);  // it is not the exact feedforward: the attitude PD lags
  CHECK((row(tr, 12.0).head<3>() - plan.at(12.0).pos).norm() < 0.005);

  // E10: reading eq. (29) as d = K_DD xdd_d + K_P e + K_D e_dot + A v / m (dropping the measured
  // acceleration instead of eliminating it) makes the same gains diverge.
  const Params<double> p;
  const quadcopter::IntegratedPdGains k;
  auto naive = [&](double t, const State& x) {
    const FlatOutput f = plan.at(t);
    const Vector3<double> A(p.Ax, p.Ay, p.Az);
    const Vector3<double> d = k.kdd.cwiseProduct(f.acc) + k.kp.cwiseProduct(f.pos - x.head<3>()) +
                              k.kd.cwiseProduct(f.vel - x.segment<3>(3)) + A.cwiseProduct(x.segment<3>(3)) / p.m;
    const auto tt = quadcopter::tilt_thrust(p, d[0], d[1], d[2], 0.0);
    const auto pt = quadcopter::tilt_thrust_jet(p, f);
    const Vector3<double> eta = x.segment<3>(6);
    const Vector3<double> eta_dot = quadcopter::body_to_euler_rates(eta) * x.segment<3>(9);
    const Vector3<double> e(tt.phi - eta[0], tt.theta - eta[1], -eta[2]);
    const Vector3<double> ed(pt.phi.d - eta_dot[0], pt.theta.d - eta_dot[1], -eta_dot[2]);
    const Vector3<double> tau = Vector3<double>(p.Ixx, p.Iyy, p.Izz).cwiseProduct(k.katt_p.cwiseProduct(e) + k.katt_d.cwiseProduct(ed));
    return quadcopter::allocate(p, tt.thrust, tau).omega;
  };
  const auto bad = quadcopter::simulate(NewtonEuler<double>(p), State::Zero().eval(), naive,
                                        quadcopter::scenario_options("luukkonen-integrated-pd"));
  CHECK(tracking_error(bad, plan, 6.0).second > 1.0);
}

TEST_CASE("Luukkonen Fig. 14: checkpoint flight with seeded wind replans and arrives", "[control][scenarios]") {
  const Params<double> p;
  auto fly = [&](std::uint64_t seed) {
    const quadcopter::NewtonEulerInWindField<double> model(p, quadcopter::luukkonen_checkpoint_wind(seed));
    quadcopter::CheckpointController c(p, quadcopter::luukkonen_checkpoints());
    auto tr = quadcopter::simulate(model, State::Zero().eval(), c, quadcopter::scenario_options("luukkonen-checkpoints"));
    return std::make_pair(std::move(tr), c);
  };
  auto [tr, c] = fly(quadcopter::kCheckpointWindSeed);
  REQUIRE(tr.ok());
  CHECK(c.reached());
  CHECK(c.legs().size() > quadcopter::luukkonen_checkpoints().size());  // at least one replan
  CHECK((c.arrival_position() - quadcopter::luukkonen_checkpoints().back()).norm() <= c.options().radius);
  CHECK(c.arrival_time() < 30.0);
  // The realised positions differ from the plans ("marked with X"): a replanned leg starts off its target.
  bool missed = false;
  for (std::size_t i = 1; i < c.legs().size(); ++i) missed = missed || c.legs()[i].target == c.legs()[i - 1].target;
  CHECK(missed);
  // Reproducible: the same seed gives the same flight bit for bit; another seed another flight.
  auto [tr2, c2] = fly(quadcopter::kCheckpointWindSeed);
  CHECK(tr2.x == tr.x);
  auto [tr3, c3] = fly(7);
  CHECK(!(tr3.x == tr.x));
  // The same via run_scenario.
  CHECK(quadcopter::run_scenario("luukkonen-checkpoints").x == tr.x);
  // No wind: every leg lands within the radius, no replanning.
  quadcopter::CheckpointController calm(p, quadcopter::luukkonen_checkpoints());
  const auto trc = quadcopter::simulate(NewtonEuler<double>(p), State::Zero().eval(), calm,
                                        quadcopter::scenario_options("luukkonen-checkpoints"));
  CHECK(calm.legs().size() == quadcopter::luukkonen_checkpoints().size());
  CHECK((calm.arrival_position() - quadcopter::luukkonen_checkpoints().back()).norm() < 2e-3);  // sampled at 1 kHz
}

TEST_CASE("The wind field is a smooth function of position, differentiable by AutoDiff", "[control]") {
  const quadcopter::WindField w = quadcopter::luukkonen_checkpoint_wind();
  const auto f = w.force(1.0, 2.0);
  CHECK(f.norm() > 0.0);
  CHECK(f.norm() < 0.01 + 4 * 0.015);
  const quadcopter::NewtonEulerInWindField<double> model(Params<double>{}, w);
  State x = State::Zero();
  x[0] = 1.0, x[1] = 2.0;
  const auto lin = quadcopter::linearize(model, x, model.hover_input());
  const double h = 1e-6;
  const double dfx_dx = (w.force(1.0 + h, 2.0)[0] - w.force(1.0 - h, 2.0)[0]) / (2 * h);
  CHECK(lin.A(idx::vx, idx::x) == Approx(dfx_dx / Params<double>{}.m).epsilon(1e-6));
  const quadcopter::NewtonEulerInWindField<float> mf = model.cast<float>();
  CHECK(mf.derivative(x.cast<float>().eval(), model.hover_input().cast<float>().eval())[idx::vx] ==
        Approx(f[0] / 0.468).epsilon(1e-4));
}

TEST_CASE("Tang & Phelps section 3.2 on the printed linear model: rests uncontrolled, LQR settles by 6 s", "[control][scenarios]") {
  const auto un = quadcopter::run_scenario("tang-phelps-uncontrolled");
  REQUIRE(un.ok());
  const auto x0 = quadcopter::tang_phelps_printed_linearization(true).x0;
  CHECK((un.x.row(un.t.size() - 1).transpose() - x0).norm() < 1e-12);  // erratum TP10: X0 is an equilibrium
  const auto lq = quadcopter::run_scenario("tang-phelps-lqr");
  REQUIRE(lq.ok());
  REQUIRE(lq.t.size() == 501);  // the paper's 501 samples over 10 s
  const State x6 = row(lq, 6.0), x8 = row(lq, 8.0);
  CHECK(x6.head<3>().norm() < 5e-3);
  CHECK(x6.segment<3>(6).norm() < 5e-3);
  CHECK(x8.segment<3>(3).norm() < 1e-2);
  // The same as the matrix exponential of the closed loop (linear_response), to integration accuracy.
  const auto lin = quadcopter::tang_phelps_printed_linearization(true);
  const auto model = quadcopter::tang_phelps_printed_model();
  const auto ctrl = quadcopter::tang_phelps_lqr_controller(model);
  const auto ref = quadcopter::linear_response(lin.A, lin.B, ctrl.gain(), x0, 10.0, 501);
  CHECK((lq.x - ref.x).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("Continuous control is RK4 of the closed loop (order 4), sampled control is order 1", "[control][simulate]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  quadcopter::PdController pd(p);
  const State x0 = quadcopter::luukkonen_pd_initial_state();
  auto run = [&](double dt, quadcopter::ControlMode mode) {
    quadcopter::SimulateOptions o;
    o.t_final = 2.0;
    o.dt = dt;
    o.control = mode;
    return State(quadcopter::simulate(model, x0, pd, o).x.bottomRows(1).transpose());
  };
  const State ref = run(1e-4, quadcopter::ControlMode::continuous);
  const double ec1 = (run(0.02, quadcopter::ControlMode::continuous) - ref).norm();
  const double ec2 = (run(0.01, quadcopter::ControlMode::continuous) - ref).norm();
  const double es1 = (run(0.02, quadcopter::ControlMode::sampled) - ref).norm();
  const double es2 = (run(0.01, quadcopter::ControlMode::sampled) - ref).norm();
  CHECK(std::log2(ec1 / ec2) == Approx(4.0).margin(0.3));
  CHECK(std::log2(es1 / es2) == Approx(1.0).margin(0.2));
  // A continuous closed loop has no sampling period (the variable-step methods: test_closed_loop.cpp).
  quadcopter::SimulateOptions bad;
  bad.method = quadcopter::Method::rk45;
  bad.control = quadcopter::ControlMode::continuous;
  bad.control_dt = 0.01;
  CHECK_THROWS_WITH(quadcopter::simulate(model, x0, pd, bad), Catch::Contains("no control_dt"));
  CHECK_THROWS_WITH(quadcopter::control_mode_from_string("zero"), Catch::Contains("sampled"));
}

TEST_CASE("A controller through the virtual interface flies exactly like the concrete type", "[control]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  quadcopter::IntegratedPdController c(p, quadcopter::luukkonen_integrated_pd_plan());
  quadcopter::Controller& base = c;
  auto erased = [&](double t, const State& x) { return base.compute(t, x); };
  const auto opt = quadcopter::scenario_options("luukkonen-integrated-pd");
  CHECK(quadcopter::simulate(model, State::Zero().eval(), erased, opt).x ==
        quadcopter::simulate(model, State::Zero().eval(), c, opt).x);
}

TEST_CASE("Scenarios: every name runs, unknown names list the valid ones", "[scenarios]") {
  CHECK(quadcopter::scenario_specs().size() == 9);
  for (const auto& s : quadcopter::scenario_specs()) {
    quadcopter::SimulateOptions o = quadcopter::scenario_options(s.name);
    o.t_final = 0.5;
    const quadcopter::ScenarioTrajectory tr = quadcopter::run_scenario_any(s.name, o);
    CHECK(std::visit([](const auto& t) { return t.ok(); }, tr));
    CHECK(std::visit([](const auto& t) { return static_cast<int>(t.x.cols()); }, tr) == s.states);
    if (s.states == quadcopter::kStateSize) CHECK(quadcopter::run_scenario(s.name, o).ok());
  }
  CHECK_THROWS_WITH(quadcopter::run_scenario("luukkonen"), Catch::Contains("se3-figure-eight"));
  // The 12-state entry point refuses a quaternion scenario before running it, and names the other.
  CHECK_THROWS_WITH(quadcopter::run_scenario("se3-flip"), Catch::Contains("run_scenario_any"));
}

TEST_CASE("Rotor limits in closed loop: commands stay in bounds and the saturation is reported", "[control]") {
  Params<double> p;
  p.omega_max = 625.0;  // 0.7 % above hover: the section 4 recovery asks for up to 626 rad/s
  const NewtonEuler<double> model(p);
  quadcopter::PdController pd(p);
  quadcopter::SimulateOptions o = quadcopter::scenario_options("luukkonen-pd");
  const auto tr = quadcopter::simulate(model, quadcopter::luukkonen_pd_initial_state(), pd, o);
  REQUIRE(tr.ok());  // never an infeasible command: allocate keeps every rotor within [0, omega_max]
  CHECK(tr.u.maxCoeff() <= 625.0);
  CHECK(tr.u.minCoeff() >= 0.0);
  int saturated = 0, yaw_only = 0;
  for (Eigen::Index i = 0; i < tr.t.size(); ++i) {
    const auto a = pd.command(tr.t[i], tr.x.row(i).transpose()).allocation;
    saturated += a.feasible() ? 0 : 1;
    yaw_only += a.saturated == quadcopter::kSaturatedYaw ? 1 : 0;
  }
  CHECK(saturated > 0);
  CHECK(yaw_only > 0);  // yaw is the first command given up
  CHECK(std::abs(row(tr, 10.0)[idx::z]) < 0.05);  // still recovers
}
