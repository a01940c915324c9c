// The ground (models/ground.hpp): Cheeseman-Bennett's gain and its validity limit, hover in ground
// effect, the righting moment of a tilted drone, the contact's static penetration, energy kept by an
// undamped bounce, Coulomb sliding, Jacobians through the contact, and the papers' models refusing it.
#include "test_support.hpp"

using namespace qct;
using quadcopter::NewtonEulerQuaternion;

namespace {

Params<double> ground_params() {
  Params<double> p;
  p.rotor_radius = 0.1;
  p.ground_stiffness = 1e4, p.ground_damping = 50.0, p.ground_friction = 0.5;
  return p;
}

template <class M>
typename M::State fly(const M& m, typename M::State x, const Input& u, double t_final, double dt = 1e-4) {
  quadcopter::SimulateOptions opt;
  opt.t_final = t_final, opt.dt = dt, opt.record_every = 1000000;
  const auto tr = quadcopter::simulate(m, x, [&](double, const typename M::State&) { return u; }, opt);
  REQUIRE(tr.ok());
  return tr.x.template bottomRows<1>().transpose();
}

}  // namespace

TEST_CASE("ground: Cheeseman-Bennett's gain, held at its validity limit h = R/2", "[ground]") {
  using quadcopter::ground_effect_gain;
  const double R = 0.1;
  CHECK(ground_effect_gain(R, R) == Approx(16.0 / 15.0));
  CHECK(ground_effect_gain(R, 2 * R) == Approx(64.0 / 63.0));
  CHECK(ground_effect_gain(R, 100 * R) == Approx(1.0).margin(1e-5));
  CHECK(ground_effect_gain(R, 0.5 * R) == Approx(4.0 / 3.0));
  CHECK(ground_effect_gain(R, 0.3 * R) == Approx(4.0 / 3.0));  // below the limit: held
  CHECK(ground_effect_gain(R, -1.0) == Approx(4.0 / 3.0));
  // Hover in ground effect takes omega_OGE / sqrt(gain): at h = R the drone holds with 16/15 less w^2.
  Params<double> p;
  p.rotor_radius = R;
  const NewtonEuler<double> m(p);
  State x = m.hover_state();
  x[quadcopter::idx::z] = R;  // hubs at the centre of mass's height ("+" layout, level)
  const Input w = m.hover_input() / std::sqrt(16.0 / 15.0);
  CHECK(std::abs(m.derivative(x, w)[quadcopter::idx::vz]) < 1e-12);
  // Off by default: the same law as before, bit for bit.
  CHECK(NewtonEuler<double>{}.derivative(generic_state(), w) ==
        NewtonEuler<double>(Params<double>{}).derivative(generic_state(), w));
}

TEST_CASE("ground: a tilted drone in ground effect feels a righting moment, in both attitude models", "[ground]") {
  Params<double> p;
  p.rotor_radius = 0.1;
  const NewtonEuler<double> ne(p);
  const NewtonEulerQuaternion<double> nq(p);
  for (const double phi : {0.2, -0.2}) {
    State x = ne.hover_state();
    x[quadcopter::idx::z] = 0.08;
    x[quadcopter::idx::phi] = phi;
    const State xd = ne.derivative(x, ne.hover_input());
    CHECK(xd[quadcopter::idx::p] * phi < 0.0);  // rolls back towards level
    const auto xq = quadcopter::euler_to_quaternion_state(x);
    const auto xqd = nq.derivative(xq, nq.hover_input());
    CHECK(xqd[10] == Approx(xd[quadcopter::idx::p]).epsilon(1e-12));  // the same moment from the quaternion's R
    CHECK(xqd[5] == Approx(xd[5]).epsilon(1e-12));
  }
}

TEST_CASE("ground: contact rests at m g / k, bounces elastically without damping, slides with Coulomb friction", "[ground]") {
  const Input off = Input::Zero();
  // Dropped from 0.3 m with the rotors off: it lands and rests with the static penetration m g / k.
  Params<double> p = ground_params();
  p.rotor_radius = 0.0;
  const NewtonEulerQuaternion<double> m(p);
  auto x = m.hover_state(Eigen::Vector3d(0.0, 0.0, 0.3));
  const auto rest = fly(m, x, off, 3.0);
  CHECK(rest[2] == Approx(-p.m * p.g / p.ground_stiffness).epsilon(1e-6));
  CHECK(std::abs(rest[5]) < 1e-9);
  // No damping, friction or drag: the bounce returns to the drop height (energy), to RK4's error.
  Params<double> e = p;
  e.ground_damping = 0.0, e.ground_friction = 0.0, e.Ax = e.Ay = e.Az = 0.0;
  const NewtonEulerQuaternion<double> elastic(e);
  double top = -1.0;
  auto xe = elastic.hover_state(Eigen::Vector3d(0.0, 0.0, 0.2));
  for (int k = 0; k < 5000; ++k) {  // 0.5 s: down (0.2 s), contact (~0.02 s), back up (0.2 s)
    xe = quadcopter::rk4_step(elastic, xe, off, 1e-4);
    if (k > 2500) top = std::max(top, xe[2]);
  }
  CHECK(top == Approx(0.2).margin(1e-4));
  // Sliding at 1 m/s on the ground: Coulomb deceleration mu g (the regularisation only below 0.01 m/s).
  Params<double> s = p;
  s.Ax = s.Ay = s.Az = 0.0;
  const NewtonEulerQuaternion<double> slide(s);
  auto xs = slide.hover_state(Eigen::Vector3d(0.0, 0.0, -s.m * s.g / s.ground_stiffness));
  xs[3] = 1.0;
  const auto after = fly(slide, xs, off, 0.1);
  CHECK(after[3] == Approx(1.0 - s.ground_friction * s.g * 0.1).epsilon(2e-3));
  const auto stopped = fly(slide, xs, off, 1.0);
  CHECK(std::abs(stopped[3]) < 1e-3);
  CHECK(stopped[0] == Approx(1.0 / (2.0 * s.ground_friction * s.g)).epsilon(0.01));  // v^2 / (2 mu g)
}

TEST_CASE("ground: exact Jacobians through the contact and the ground effect, refused by the papers' models", "[ground]") {
  const NewtonEuler<double> m(ground_params());
  State x = generic_state();
  x[quadcopter::idx::z] = -0.002;  // in contact, sliding, tilted: every term on
  const Input w = m.hover_input();
  const auto lin = quadcopter::linearize(m, x, w);
  for (int j = 0; j < 12; ++j) {
    State dx = State::Zero();
    const double h = 1e-7;
    dx[j] = h;
    const State fd = (m.derivative(State(x + dx), w) - m.derivative(State(x - dx), w)) / (2 * h);
    CHECK((lin.A.col(j) - fd).cwiseAbs().maxCoeff() < 1e-4 * std::max(1.0, fd.cwiseAbs().maxCoeff()));
  }
  CHECK_THROWS_WITH(quadcopter::EulerLagrange<double>(ground_params()), Catch::Contains("ground"));
  Params<double> bad;
  bad.rotor_radius = -0.1;
  CHECK_THROWS_AS(NewtonEuler<double>(bad), std::invalid_argument);
}
