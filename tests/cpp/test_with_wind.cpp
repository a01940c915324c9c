// A time-varying wind composed onto a model (models/with_wind.hpp): the same law as the constant
// wind of Params, the exact drift of a level drone in wind, convergence of RK4 through a gust,
// Jacobians at the wind of an instant, every integrator on one Dryden realisation.
#include <quadcopter/cvode.hpp>

#include "test_support.hpp"

using namespace qct;
using quadcopter::NewtonEulerQuaternion;
using quadcopter::WithMotors;
using quadcopter::WithWind;
namespace qw = quadcopter::wind;
using Vec3 = Eigen::Vector3d;

namespace {

Params<double> aero_params() {  // every aerodynamic coefficient on (RotorPy's hummingbird magnitudes)
  Params<double> p;
  p.c_Dx = 0.5e-2, p.c_Dy = 0.5e-2, p.c_Dz = 1e-2;
  p.k_d = 1.19e-4, p.k_z = 2.32e-4, p.k_h = 3.39e-3, p.k_flap = 1e-4;
  return p;
}

Params<double> with_wind(Params<double> p, const Vec3& w) {
  p.wind_x = w[0], p.wind_y = w[1], p.wind_z = w[2];
  return p;
}

Eigen::Matrix<double, 13, 1> generic_qstate() {
  Eigen::Matrix<double, 13, 1> x;
  x << 0.3, -0.2, 1.5, 2.4, -1.7, 0.6, 0.9, 0.1, -0.3, 0.2, 0.8, -0.5, 1.2;
  x.segment<4>(6).normalize();
  return x;
}

qw::Dryden dryden(std::uint64_t seed) {
  qw::Dryden::Spec s;
  s.sigma = Vec3(1.5, 1.0, 0.5), s.scale = Vec3(40.0, 20.0, 5.0), s.airspeed = 8.0, s.seed = seed, s.period = 64.0;
  return qw::Dryden(s);
}

}  // namespace

TEST_CASE("with_wind: a time-varying wind is the constant wind of Params at each instant", "[with_wind]") {
  static_assert(quadcopter::is_time_varying_v<WithWind<NewtonEuler<double>>>);
  static_assert(!quadcopter::is_time_varying_v<NewtonEuler<double>>);
  static_assert(quadcopter::is_model_v<WithWind<NewtonEuler<double>>>);
  static_assert(quadcopter::is_differentiable_v<WithWind<NewtonEulerQuaternion<double>>>);
  const Input w(610, 620, 630, 640);
  const qw::Sum wind({qw::Constant(Vec3(2.0, -1.0, 0.3)), qw::Gust(Vec3(0.0, 3.0, 0.0), 1.0, 0.5), dryden(3)});
  for (const double t : {0.0, 0.7, 1.25, 3.0, 17.3}) {
    const Vec3 v = wind.velocity(t);
    // Euler-angle model; the parameters' own constant wind adds to the time-varying one.
    const Params<double> p0 = with_wind(Params<double>{}, Vec3(0.5, 0.0, 0.0));
    const WithWind<NewtonEuler<double>> m(NewtonEuler<double>(p0), wind);
    const NewtonEuler<double> ref(with_wind(p0, Vec3(0.5 + v[0], v[1], v[2])));
    CHECK(m.derivative(t, generic_state(), w) == ref.derivative(generic_state(), w));  // bit for bit
    // Quaternion model with every aerodynamic term (they act on the airspeed too), and with motors.
    const WithWind<NewtonEulerQuaternion<double>> mq(NewtonEulerQuaternion<double>(aero_params()), wind);
    const NewtonEulerQuaternion<double> refq(with_wind(aero_params(), v));
    CHECK(mq.derivative(t, generic_qstate(), w) == refq.derivative(generic_qstate(), w));
    Params<double> pm = aero_params();
    pm.tau_m = 0.03, pm.omega_max = 900.0;
    using MQ = WithMotors<NewtonEulerQuaternion<double>>;
    const WithWind<MQ> mm(MQ(pm), wind);
    const MQ refm(with_wind(pm, v));
    const MQ::State xm = MQ::with_rotor_speeds(generic_qstate(), w);
    const Input cmd(700, 500, 620, 640);
    CHECK(mm.derivative(t, xm, cmd) == refm.derivative(xm, cmd));
    // Exact Jacobians at the wind of the instant.
    const auto lin = quadcopter::linearize(mq, generic_qstate(), w, t);
    const auto lin_ref = quadcopter::linearize(refq, generic_qstate(), w);
    CHECK((lin.A - lin_ref.A).cwiseAbs().maxCoeff() == 0.0);
    CHECK((lin.B - lin_ref.B).cwiseAbs().maxCoeff() == 0.0);
  }
  // The Params wind alone: WithWind with no parts is the base model.
  const WithWind<NewtonEuler<double>> none(NewtonEuler<double>{}, qw::Sum{});
  CHECK(none.derivative(4.0, generic_state(), w) == NewtonEuler<double>{}.derivative(generic_state(), w));
  CHECK_THROWS_AS((WithWind<NewtonEuler<double>>(NewtonEuler<double>{}, std::shared_ptr<const qw::Sum>{})),
                  std::invalid_argument);
}

TEST_CASE("with_wind: a level hovering drone drifts with the wind, v(t) = w (1 - exp(-A t / m))", "[with_wind]") {
  // Level attitude, thrust m g: the vertical dynamics balance and nothing turns the drone (the drag of
  // eq. 21 is a force through the centre of mass), so v_x_dot = -(A_x / m)(v_x - w) exactly.
  const Params<double> p;  // Luukkonen's Table 1: A = 0.25 kg/s, m = 0.468 kg
  const WithWind<NewtonEuler<double>, qw::Constant> m(NewtonEuler<double>(p), qw::Constant(Vec3(2.0, -1.0, 0.0)));
  quadcopter::SimulateOptions opt;
  opt.t_final = 3.0, opt.dt = 1e-3;
  const Input u = m.hover_input();
  const auto tr = quadcopter::simulate(m, m.hover_state(), [&](double, const State&) { return u; }, opt);
  REQUIRE(tr.ok());
  const double decay = 1.0 - std::exp(-p.Ax / p.m * 3.0);
  const State xf = tr.x.bottomRows<1>().transpose();
  CHECK(xf[quadcopter::idx::vx] == Approx(2.0 * decay).margin(1e-10));
  CHECK(xf[quadcopter::idx::vy] == Approx(-1.0 * decay).margin(1e-10));
  CHECK(std::abs(xf[quadcopter::idx::vz]) < 1e-12);
  CHECK(xf.segment<3>(quadcopter::idx::euler).cwiseAbs().maxCoeff() < 1e-12);
  // Position: the integral, w (t - (m/A)(1 - exp(-A t / m))).
  CHECK(xf[quadcopter::idx::x] == Approx(2.0 * (3.0 - p.m / p.Ax * decay)).margin(1e-9));
}

TEST_CASE("with_wind: RK4 through a 1-cosine gust converges at order 4, every method agrees", "[with_wind]") {
  // The gust is smooth within each step when its corners (t = 0.5, 1.0) are step boundaries.
  const qw::Gust gust(Vec3(3.0, 0.0, 1.0), 0.5, 0.5);
  const WithWind<NewtonEuler<double>, qw::Gust> m(NewtonEuler<double>{}, gust);
  const Input u = m.hover_input() + Input(2.0, -1.0, 2.0, -1.0);  // a slow yaw and climb
  auto run = [&](quadcopter::Method method, double dt) {
    quadcopter::SimulateOptions opt;
    opt.t_final = 2.0, opt.dt = dt, opt.method = method, opt.rtol = 1e-10, opt.atol = 1e-12;
    const auto tr = quadcopter::simulate(m, m.hover_state(), [&](double, const State&) { return u; }, opt);
    REQUIRE(tr.ok());
    return State(tr.x.bottomRows<1>().transpose());
  };
  const State a = run(quadcopter::Method::rk4, 0.02), b = run(quadcopter::Method::rk4, 0.01),
              c = run(quadcopter::Method::rk4, 0.005);
  const double order = std::log2((a - b).norm() / (b - c).norm());
  CHECK(order == Approx(4.0).margin(0.15));
  // The gust moved the drone (the wind reaches the law), and the adaptive methods agree with RK4.
  CHECK(c[quadcopter::idx::vx] > 0.5);
  for (const auto method : {quadcopter::Method::rk45, quadcopter::Method::cvode_bdf, quadcopter::Method::cvode_adams})
    CHECK((run(method, 0.1) - c).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("with_wind: Dryden turbulence, reproducible per seed, the same flight in every integrator", "[with_wind]") {
  using M = WithWind<NewtonEulerQuaternion<double>, qw::Dryden>;
  auto run = [](std::uint64_t seed, quadcopter::Method method) {
    const M m(NewtonEulerQuaternion<double>{}, dryden(seed));
    quadcopter::SimulateOptions opt;
    opt.t_final = 2.0, opt.dt = 1e-3, opt.method = method, opt.rtol = 1e-9, opt.atol = 1e-10;
    opt.max_step = 0.005;  // the interpolated grid has a kink every 0.01 s
    const auto u = m.hover_input();
    const auto tr = quadcopter::simulate(m, m.hover_state(), [&](double, const M::State&) { return u; }, opt);
    REQUIRE(tr.ok());
    return M::State(tr.x.bottomRows<1>().transpose());
  };
  const M::State a = run(7, quadcopter::Method::rk4);
  CHECK(run(7, quadcopter::Method::rk4) == a);          // same seed: the same flight, bit for bit
  CHECK((run(8, quadcopter::Method::rk4) - a).norm() > 1e-3);  // another seed: another one
  CHECK(a.segment<3>(3).norm() > 1e-2);                  // the turbulence pushed it
  for (const auto method : {quadcopter::Method::rk45, quadcopter::Method::cvode_bdf})
    CHECK((run(7, method) - a).cwiseAbs().maxCoeff() < 1e-6);
  // float and AutoDiff share the realisation (one grid, not a copy).
  const M m(NewtonEulerQuaternion<double>{}, dryden(7));
  const auto mf = m.cast<float>();
  CHECK(mf.shared_wind() == m.shared_wind());
  const auto xd = m.derivative(1.3, m.hover_state(), m.hover_input());
  const auto xdf = mf.derivative(1.3, m.hover_state().cast<float>(), m.hover_input().cast<float>());
  CHECK((xdf.cast<double>() - xd).cwiseAbs().maxCoeff() < 1e-5);
}
