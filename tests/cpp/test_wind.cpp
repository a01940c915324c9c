// quadcopter::wind (disturbance/wind.hpp): the Dryden realisation's variance and determinism, the
// gust's shape, sums, bad input. Its spectrum against MIL-F-8785C (Welch): tests/python/test_wind.py.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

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
  CHECK_THROWS_WITH(qw::Dryden(bad([](auto& s) { s.offset = std::nan(""); })), Catch::Contains("offset must be finite"));
  CHECK_THROWS_WITH(qw::Dryden(spec(0)).shifted(INFINITY), Catch::Contains("offset must be finite"));
  CHECK_THROWS_WITH(qw::Dryden(spec(0)).fleet(0), Catch::Contains("1 <= n <= grid_size()"));
  CHECK_THROWS_WITH(qw::Dryden(spec(0)).fleet(102401), Catch::Contains("1 <= n <= grid_size()"));
  CHECK_THROWS_WITH(qw::Dryden(bad([](auto& s) { s.dt = 0.01, s.period = 1.0, s.offset = 1e307; })),
                    Catch::Contains("offset / dt must be finite"));
  CHECK_THROWS_AS(qw::Gust(Eigen::Vector3d::Ones(), 0.0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(qw::Constant(Eigen::Vector3d(1.0, std::nan(""), 0.0)), std::invalid_argument);
}

TEST_CASE("Dryden fleets: offsets read one realisation later, on one shared grid, apart from each other",
          "[wind][fleet]") {
  qw::Dryden::Spec s = spec(6);
  s.period = 256.0;
  const qw::Dryden d(s);
  // The wrap equals the fmod form it replaces, bit for bit, on every side of the period, and at()
  // reads the grid where it says.
  const std::int64_t n = d.grid_size();
  const double nd = static_cast<double>(n);
  for (double q : {0.0, -0.0, 0.5, 17.25, nd - 0.25, nd, nd + 0.5, std::nextafter(2.0 * nd, 0.0), 2.0 * nd, 2.0 * nd + 0.1,
                   -0.25, -1e-300, -nd, -1e6, 3.7e7, 1e300, double(INFINITY), -double(INFINITY), std::nan("")}) {
    double r = std::fmod(q, nd);
    if (r < 0.0) r += nd;
    if (!(r < nd)) r = 0.0;
    const double w = qw::Dryden::wrap(q, n);
    CHECK(std::memcmp(&w, &r, sizeof w) == 0);  // the same bits, the sign of a zero included
    CHECK(qw::Dryden::at(d.grid(), n, q) == qw::Dryden::at(d.grid(), n, r));
  }
  CHECK(qw::Dryden::at(d.grid(), n, 7.0) == Eigen::Vector3d(d.grid()[21], d.grid()[22], d.grid()[23]));
  // An offset reads the realisation later: a shifted copy shares the grid, a Dryden built with the
  // offset has its own grid with the same values, and both give the same bits.
  s.offset = 12.5;
  const qw::Dryden built(s), copy = d.shifted(12.5);
  CHECK(copy.grid() == d.grid());
  CHECK(built.grid() != d.grid());
  CHECK(copy.spec().offset == 12.5);
  for (double t : {0.0, 0.37, 100.0, 243.4, 300.0}) {
    CHECK(copy.velocity(t) == built.velocity(t));
    CHECK((copy.velocity(t) - d.velocity(t + 12.5)).norm() < 1e-9);  // rounding of t / dt + offset / dt
  }
  // fleet(n): drone i at i period / n, one grid. Over one period on the grid points, two members'
  // correlation is the realisation's circular autocorrelation at their lag: sum_k Phi_k cos(omega_k
  // tau) / sum_k Phi_k over its spectrum, whatever the phases. Checked to rounding, and that sum
  // against the Dryden forms' autocorrelation (1 - V tau / 2 L) exp(-V tau / L) at tau = L_w / V.
  const std::vector<qw::Dryden> f = d.fleet(4);
  REQUIRE(f.size() == 4);
  for (int i = 0; i < 4; ++i) {
    CHECK(f[static_cast<std::size_t>(i)].grid() == d.grid());
    CHECK(f[static_cast<std::size_t>(i)].spec().offset == 64.0 * i);
  }
  CHECK(f[0].velocity(1.0) == d.velocity(1.0));
  auto correlation = [&](const qw::Dryden& a, const qw::Dryden& b, int axis) {
    double ab = 0, aa = 0, bb = 0;
    for (std::int64_t k = 0; k < n; ++k) {
      const double tk = static_cast<double>(k) * d.spec().dt, x = a.velocity(tk)[axis], y = b.velocity(tk)[axis];
      ab += x * y, aa += x * x, bb += y * y;
    }
    return ab / std::sqrt(aa * bb);
  };
  auto realised = [&](double tau, int axis) {
    const double d_omega = 2.0 * 3.14159265358979323846 / d.spec().period;
    double num = 0, den = 0;
    for (std::int64_t k = 1; k < n / 2; ++k) {
      const double omega = static_cast<double>(k) * d_omega, p = d.psd(axis, omega);
      num += p * std::cos(omega * tau), den += p;
    }
    return num / den;
  };
  for (int axis = 0; axis < 3; ++axis) {
    CHECK(correlation(f[0], f[1], axis) == Approx(realised(64.0, axis)).margin(1e-9));
    CHECK(correlation(f[1], f[3], axis) == Approx(realised(128.0, axis)).margin(1e-9));
    CHECK(std::abs(realised(64.0, axis)) < 0.05);  // a lag of 64 s >> L / V (5, 2.5 and 0.6 s)
  }
  const double tau = 0.63, x = s.airspeed * tau / s.scale[2];  // a whole number of grid steps, about L_w / V
  CHECK(correlation(d, d.shifted(tau), 2) == Approx(realised(tau, 2)).margin(1e-6));
  CHECK(realised(tau, 2) == Approx((1.0 - x / 2.0) * std::exp(-x)).margin(0.02));
}
