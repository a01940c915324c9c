// linearize()'s forward-mode scalar (quadcopter::Dual, dual.hpp) against the one it replaced, Eigen's
// AutoDiffScalar: the same Jacobians bit for bit on every kind of model (the papers', the quaternion
// model with every aerodynamic and ground term, motors with normalised commands, a time-varying wind,
// a wind field), and its own rules against closed forms.
#include "eigen_linearize.hpp"
#include "every_term_params.hpp"
#include "test_support.hpp"

using namespace qct;
using quadcopter::Dual;

namespace {

template <class Model>
void check_bitwise(const Model& model, const typename Model::State& x, const typename Model::Input& u,
                   double t = 0.0) {
  const auto got = quadcopter::linearize(model, x, u, t);
  const auto want = qct::linearize_eigen(model, x, u, t);
  REQUIRE(want.A.allFinite());
  REQUIRE(want.B.allFinite());
  CHECK((got.A.array() == want.A.array()).all());
  CHECK((got.B.array() == want.B.array()).all());
  CHECK(quadcopter::state_jacobian(model, x, u, t) == got.A);
}

}  // namespace

TEST_CASE("Dual's Jacobians are Eigen AutoDiffScalar's, bit for bit, on every kind of model", "[linearize][dual]") {
  const Input w(630, 605, 612, 640);
  const Params<double> p = every_term_params();
  State x = generic_state();
  x[2] = 0.05;  // inside the ground effect's and the contact's reach
  check_bitwise(NewtonEuler<double>(), generic_state(), w);
  check_bitwise(NewtonEuler<double>(p), x, w);
  check_bitwise(quadcopter::EulerLagrange<double>(), generic_state(), w);
  check_bitwise(quadcopter::TangPhelps<double>(), generic_state(), w);
  check_bitwise(quadcopter::NewtonEulerInWindField<double>(p, quadcopter::WindField::random(7, 0.3, 0.2, 3.0)),
                generic_state(), w);
  using Q = quadcopter::NewtonEulerQuaternion<double>;
  Q::State xq = quadcopter::euler_to_quaternion_state(generic_state());
  xq[2] = -0.02;  // in contact
  check_bitwise(Q(p), xq, w);
  Params<double> pm = p;
  pm.motor_offset = 150.0, pm.motor_gain = 700.0;  // normalised commands
  using MQ = quadcopter::WithMotors<Q>;
  check_bitwise(MQ(pm), MQ::with_rotor_speeds(xq, w), Input(0.7, 0.2, -0.1, 1.1));
  namespace qw = quadcopter::wind;
  qw::Sum gust;
  gust.add(qw::Gust(Eigen::Vector3d(2.0, -1.0, 0.5), 0.1, 0.4));
  check_bitwise(quadcopter::WithWind<NewtonEuler<double>>(NewtonEuler<double>(p), gust), generic_state(), w, 0.3);
}

TEST_CASE("Dual's rules equal their closed forms", "[dual]") {
  using D = Dual<2>;
  const D x(0.7, 0), y(-1.3, 1);
  const auto d = [](const D& f, int i) { return f.derivatives()[static_cast<std::size_t>(i)]; };
  const D q = x / y;
  CHECK(q.value() == 0.7 / -1.3);
  CHECK(d(q, 0) == Approx(1.0 / -1.3).epsilon(1e-15));
  CHECK(d(q, 1) == Approx(-0.7 / (1.3 * 1.3)).epsilon(1e-15));
  const D a = atan2(y, x);
  CHECK(d(a, 0) == Approx(1.3 / (0.49 + 1.69)).epsilon(1e-15));  // -y / (x^2 + y^2)
  CHECK(d(a, 1) == Approx(0.7 / (0.49 + 1.69)).epsilon(1e-15));  // x / (x^2 + y^2)
  D s, c;
  quadcopter::sin_cos(x * y, s, c);
  CHECK(s.value() == std::sin(0.7 * -1.3));
  CHECK(d(s, 0) == Approx(-1.3 * std::cos(0.7 * -1.3)).epsilon(1e-15));
  CHECK(d(c, 1) == Approx(0.7 * -std::sin(0.7 * -1.3)).epsilon(1e-15));
  CHECK(d(sqrt(x), 0) == Approx(0.5 / std::sqrt(0.7)).epsilon(1e-15));
  CHECK(d(abs(y), 1) == -1.0);
  CHECK(d(exp(x) * log(x), 0) == Approx(std::exp(0.7) * (std::log(0.7) + 1.0 / 0.7)).epsilon(1e-14));
  CHECK(d(pow(x, 3.0), 0) == Approx(3.0 * 0.49).epsilon(1e-15));
  CHECK(d(2.0 - x, 0) == -1.0);
  CHECK(d(1.0 / y, 1) == Approx(-1.0 / 1.69).epsilon(1e-15));
  CHECK(d(quadcopter::wrap_angle(D(7.0, 0)), 0) == 1.0);  // rounding is a constant
  CHECK(quadcopter::value_of(x) == 0.7);
  // In Eigen's matrices: a rotation's derivative along its angle is its generator.
  Eigen::Matrix<D, 3, 1> v(D(1.0), D(2.0), D(3.0));
  const Eigen::Matrix<D, 3, 1> r = Eigen::AngleAxis<D>(x, Eigen::Matrix<D, 3, 1>::UnitZ()) * v;
  CHECK(d(r[0], 0) == Approx(-std::sin(0.7) * 1.0 - std::cos(0.7) * 2.0).epsilon(1e-14));
  CHECK(d(v.squaredNorm(), 0) == 0.0);
}
