// quadcopter::wind (disturbance/wind.hpp): the Dryden realisation's variance and determinism, the
// gust's shape, sums, bad input. Its spectrum against MIL-F-8785C (Welch): tests/python/test_wind.py.
#include <catch2/catch.hpp>

#include <cmath>

#include <quadcopter/disturbance/wind.hpp>

namespace qw = quadcopter::wind;

namespace {
qw::Dryden::Spec spec(std::uint64_t seed) {
  qw::Dryden::Spec s;
  s.sigma = Eigen::Vector3d(1.5, 1.0, 0.5);
  s.scale = Eigen::Vector3d(40.0, 20.0, 5.0);
  s.airspeed = 8.0;
  s.seed = seed;
  return s;
}
}  // namespace

TEST_CASE("Dryden: the grid's variance is the realised spectrum's, close to sigma^2, seeded, periodic", "[wind]") {
  const qw::Dryden d(spec(1));
  const std::int64_t n = d.grid_size();
  REQUIRE(n == 102400);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  for (std::int64_t j = 0; j < n; ++j) {
    const Eigen::Vector3d v = d.velocity(static_cast<double>(j) * d.spec().dt);
    mean += v;
    sq += v.cwiseProduct(v);
  }
  mean /= static_cast<double>(n);
  sq /= static_cast<double>(n);
  for (int a = 0; a < 3; ++a) {
    CHECK(std::abs(mean[a]) < 1e-12);                                            // no DC term
    CHECK(sq[a] == Approx(d.realised_variance()[a]).epsilon(1e-9));              // Parseval
    const double s2 = d.spec().sigma[a] * d.spec().sigma[a];
    CHECK(d.realised_variance()[a] == Approx(s2).epsilon(0.02));  // the spectrum off the grid: < 2 %
  }
  const qw::Dryden same(spec(1)), other(spec(2));
  for (double t : {0.0, 0.123, 17.5, 1000.0}) {
    CHECK(same.velocity(t) == d.velocity(t));
    CHECK((other.velocity(t) - d.velocity(t)).norm() > 1e-3);
    // periodic, up to the rounding of t + k period (about 1e-13 s here)
    CHECK((d.velocity(t + d.spec().period) - d.velocity(t)).norm() < 1e-9);
    CHECK((d.velocity(t - 3.0 * d.spec().period) - d.velocity(t)).norm() < 1e-9);
  }
  const qw::Dryden copy = d;  // shares the immutable grid
  CHECK(copy.velocity(3.3) == d.velocity(3.3));
  CHECK(d.velocity(std::nan("")).allFinite());  // a non-finite t reads the grid's start, never outside it
}

TEST_CASE("Gust: 1 - cosine rise, hold and return, and Sum adds its parts", "[wind]") {
  const qw::Gust g(Eigen::Vector3d(2.0, 0.0, -1.0), 1.0, 0.5, 0.25);
  CHECK(g.shape(0.5) == 0.0);
  CHECK(g.shape(1.25) == Approx(0.5));
  CHECK(g.shape(1.5) == 1.0);
  CHECK(g.shape(1.7) == 1.0);
  CHECK(g.shape(2.0) == Approx(0.5));  // the mirrored rise: 1.75 + 0.25
  CHECK(g.shape(2.5) == 0.0);
  CHECK(g.velocity(1.25).isApprox(Eigen::Vector3d(1.0, 0.0, -0.5)));
  const qw::Constant c(Eigen::Vector3d(0.5, 0.5, 0.0));
  const qw::Dryden d(spec(4));
  const qw::Sum s({c, g, d});
  for (double t : {0.0, 1.2, 9.0}) CHECK((s.velocity(t) - (c.velocity(t) + g.velocity(t) + d.velocity(t))).norm() < 1e-14);
}

TEST_CASE("wind: bad parameters throw std::invalid_argument", "[wind]") {
  auto bad = [](auto edit) {
    qw::Dryden::Spec s = spec(0);
    edit(s);
    return s;
  };
  CHECK_THROWS_AS(qw::Dryden(bad([](auto& s) { s.sigma[1] = -0.1; })), std::invalid_argument);
  CHECK_THROWS_AS(qw::Dryden(bad([](auto& s) { s.scale[2] = 0.0; })), std::invalid_argument);
  CHECK_THROWS_AS(qw::Dryden(bad([](auto& s) { s.airspeed = -1.0; })), std::invalid_argument);
  CHECK_THROWS_AS(qw::Dryden(bad([](auto& s) { s.dt = 0.3, s.period = 1.0; })), std::invalid_argument);
  CHECK_THROWS_WITH(qw::Dryden(bad([](auto& s) { s.dt = 0.01, s.period = 200.14; })),  // 2 x 10007 points
                    Catch::Contains("20250 is the next"));
  CHECK(qw::Dryden::smooth(102400));
  CHECK(!qw::Dryden::smooth(2 * 10007));
  // Finite settings whose spectrum overflows or underflows double precision (issue 32, R11): refused,
  // not built as a NaN or infinite wind.
  for (auto change : {+[](qw::Dryden::Spec& s) { s.sigma = Eigen::Vector3d::Constant(1e154); },
                      +[](qw::Dryden::Spec& s) { s.scale = Eigen::Vector3d::Constant(1e155); },
                      +[](qw::Dryden::Spec& s) { s.airspeed = 1e-100; }}) {
    qw::Dryden::Spec s;
    s.period = 64.0, s.dt = 0.01;
    change(s);
    CHECK_THROWS_WITH(qw::Dryden(s), Catch::Contains("the realisation is not finite"));
  }
  CHECK_THROWS_AS(qw::Gust(Eigen::Vector3d::Ones(), 0.0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(qw::Constant(Eigen::Vector3d(1.0, std::nan(""), 0.0)), std::invalid_argument);
}
