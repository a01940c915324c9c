// The batch engine at ONE x86-64 level (batch/isa.hpp): this source is compiled into one executable
// per level, the whole executable with that level's flags (quadcopter_batch_isa_<level>,
// tests/cpp/CMakeLists.txt), and run through isa_launcher, which skips it (exit 77) on a CPU that
// lacks the level. At every level: the vectorised sincos meets its ULP bound, a batched rollout
// (each drone in its own gusty wind) equals the single-drone engine of the same executable to rounding and is bit-identical for any
// thread count, and the level's results equal the baseline level's bit for bit: the baseline
// executable writes its results to $QCT_BATCH_ISA_DIR, the others read and compare them (a ctest
// fixture orders them).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include <quadcopter/batch/isa.hpp>
#include <quadcopter/batch/rollout.hpp>

#include "batch_support.hpp"

namespace {

namespace qb = quadcopter::batch;
using qct_batch::Batch;
using qct_batch::rel_diff;
using quadcopter::NewtonEuler;
using quadcopter::StateVector;

/// |y - ref| in units of the spacing of T at ref.
template <class T>
double ulp_error(T y, long double ref) {
  const T r = static_cast<T>(ref);
  const T a = std::abs(r);
  const T ulp = std::nextafter(a, std::numeric_limits<T>::infinity()) - a;
  return static_cast<double>(std::abs(static_cast<long double>(y) - ref) / static_cast<long double>(ulp));
}

/// Max ULP error of sincos_lanes over `count` points: a uniform grid on [lo, hi] and as many random ones.
template <class T>
std::pair<double, double> max_ulp(double lo, double hi, int count) {
  constexpr int W = qb::kDefaultWidth<T>;
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> dist(lo, hi);
  double es = 0, ec = 0;
  T x[W], s[W], c[W];
  for (int i = 0; i < count; i += W) {
    for (int l = 0; l < W; ++l)
      x[l] = static_cast<T>((i / W) % 2 ? dist(gen) : lo + (hi - lo) * (i + l) / count);
    qb::sincos_lanes<T, W>(x, s, c);
    for (int l = 0; l < W; ++l) {
      // double's reference in long double (x86: 64-bit mantissa); float's in double.
      const long double xs = x[l];
      const long double rs = sizeof(T) == 8 ? std::sin(xs) : static_cast<long double>(std::sin(static_cast<double>(x[l])));
      const long double rc = sizeof(T) == 8 ? std::cos(xs) : static_cast<long double>(std::cos(static_cast<double>(x[l])));
      es = std::max(es, ulp_error(s[l], rs));
      ec = std::max(ec, ulp_error(c[l], rc));
    }
  }
  return {es, ec};
}

/// Per-drone winds for the cross-level comparison: a 1 - cosine gust of its own amplitude and start
/// plus a constant, read by each lane at every stage. Not Dryden: its realisation is built in the
/// unit that constructs it, and Eigen's FFT rounds differently where the unit has FMA (1 ulp), so
/// each executable would fly another realisation; the extension builds it once, at baseline.
std::vector<quadcopter::wind::Sum> level_winds(int n) {
  std::vector<quadcopter::wind::Sum> w;
  for (int i = 0; i < n; ++i) {
    const double a = 0.1 * i;
    w.emplace_back(std::vector<quadcopter::wind::Sum::Part>{
        quadcopter::wind::Gust(Eigen::Vector3d(1.0 + a, -0.5 * a, 0.3), 0.05 + 0.003 * i, 0.2, 0.05),
        quadcopter::wind::Constant(Eigen::Vector3d(0.2, 0.1 * a, 0.0))});
  }
  return w;
}

/// The batch of the cross-level comparison and its final states at this level (rk4, 400 steps,
/// each drone in its own wind).
template <class T>
std::vector<T> level_rollout(const Batch<T>& b, int threads) {
  qb::RolloutOptions opt;
  opt.steps = 400;
  opt.threads = threads;
  qb::RolloutProblem<T> pb = b.problem();
  const std::vector<quadcopter::wind::Sum> winds = level_winds(b.n);
  pb.wind = winds.data();
  pb.n_wind = b.n;
  std::vector<T> xf(12 * static_cast<std::size_t>(b.n));
  REQUIRE(qb::rollout<T>(pb, opt, xf.data()).ok());
  return xf;
}

/// Baseline: writes `xf` to $QCT_BATCH_ISA_DIR/baseline_<type>.bin. Other levels: reads it back
/// (empty when the variable is unset or the file is missing).
template <class T>
std::vector<T> baseline_results(const std::vector<T>& xf) {
  const char* dir = std::getenv("QCT_BATCH_ISA_DIR");
  if (!dir) return {};
  const std::string path = std::string(dir) + "/baseline_" + (sizeof(T) == 4 ? "float" : "double") + ".bin";
  if (qb::kCompiledIsa == qb::Isa::baseline) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(xf.data()),
                                                static_cast<std::streamsize>(xf.size() * sizeof(T)));
    return xf;
  }
  std::vector<T> ref(xf.size());
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(ref.data()), static_cast<std::streamsize>(ref.size() * sizeof(T))))
    return {};
  return ref;
}

template <class T>
void check_level(double tol) {
  const Batch<T> b(45, 17);  // 45: the last chunk is partly padding at every level
  const std::vector<T> xf = level_rollout(b, 1);
  for (int threads : {2, 3, 5}) {
    INFO("threads " << threads);
    CHECK(level_rollout(b, threads) == xf);  // bit-identical for any thread count at this level
  }
  double worst = 0;  // against the single-drone engine of this executable (same level)
  const std::vector<quadcopter::wind::Sum> winds = level_winds(b.n);
  for (int i = 0; i < b.n; ++i) {
    const quadcopter::WithWind<NewtonEuler<T>> model(NewtonEuler<T>(b.params[i].template cast<T>()),
                                                     winds[static_cast<std::size_t>(i)]);
    StateVector<T> x = b.state(i);
    for (int s = 0; s < 400; ++s) x = quadcopter::rk4_step(model, s * 1e-3, x, b.input(i), T(1e-3));
    worst = std::max(worst, rel_diff<T>(Eigen::Map<const StateVector<T>>(&xf[12 * i]), x));
  }
  INFO("level " << qb::isa_name(qb::kCompiledIsa) << ": max relative difference batch vs single drone " << worst);
  CHECK(worst <= tol);
  const std::vector<T> ref = baseline_results(xf);
  if (ref.empty()) {
    WARN("no baseline results (QCT_BATCH_ISA_DIR unset or the baseline executable did not run): not compared");
    return;
  }
  double vs_base = 0;
  for (int i = 0; i < b.n; ++i)
    vs_base = std::max(vs_base, rel_diff<T>(Eigen::Map<const StateVector<T>>(&xf[12 * i]),
                                            Eigen::Map<const StateVector<T>>(&ref[12 * i])));
  std::printf("level %s, %s: max relative difference from the baseline level %.3g\n", qb::isa_name(qb::kCompiledIsa),
              sizeof(T) == 4 ? "float" : "double", vs_base);
  CHECK(xf == ref);  // bit for bit: no FMA contraction, and IEEE operations give the same bits at any width
}

}  // namespace

TEST_CASE("the executable's level is the one it was built for, and the CPU runs it", "[batch][isa]") {
  const char* expected = std::getenv("QCT_EXPECTED_ISA");
  if (expected) CHECK(std::string(qb::isa_name(qb::kCompiledIsa)) == expected);
  CHECK(qb::cpu_supports(qb::kCompiledIsa));
  CHECK(qb::kDefaultWidth<double> == qb::register_bytes(qb::kCompiledIsa) / 8);
  CHECK(alignof(qb::Lanes<double, qb::kDefaultWidth<double>>) == static_cast<std::size_t>(qb::register_bytes(qb::kCompiledIsa)));
}

TEST_CASE("vectorised sincos: error bound in ULP at this level", "[batch][sincos]") {
  // Angles met in flight: |x| <= 2 pi densely; yaw may wind, so also |x| <= 1e4 (float) / 1e5 (double).
  const auto d_small = max_ulp<double>(-2 * M_PI, 2 * M_PI, 1 << 20);
  const auto d_large = max_ulp<double>(-1e5, 1e5, 1 << 19);
  const auto f_small = max_ulp<float>(-2 * M_PI, 2 * M_PI, 1 << 20);
  const auto f_large = max_ulp<float>(-1e4, 1e4, 1 << 19);
  std::printf("sincos max error [ULP]: double |x|<=2pi sin %.3f cos %.3f; |x|<=1e5 sin %.3f cos %.3f\n",
              d_small.first, d_small.second, d_large.first, d_large.second);
  std::printf("                        float  |x|<=2pi sin %.3f cos %.3f; |x|<=1e4 sin %.3f cos %.3f\n",
              f_small.first, f_small.second, f_large.first, f_large.second);
  CHECK(d_small.first <= 1.0);
  CHECK(d_small.second <= 1.0);
  CHECK(d_large.first <= 1.0);
  CHECK(d_large.second <= 1.0);
  CHECK(f_small.first <= 2.0);
  CHECK(f_small.second <= 2.0);
  CHECK(f_large.first <= 3.0);
  CHECK(f_large.second <= 3.0);
}

TEST_CASE("a batch of one drone equals the same drone in a full batch", "[batch][isa]") {
  // Its chunk's other lanes repeat it; lanes never interact, so the bits are the same.
  const Batch<double> big(40, 23);
  qb::RolloutOptions opt;
  opt.steps = 300;
  std::vector<double> xf_big(12 * 40);
  REQUIRE(qb::rollout<double>(big.problem(), opt, xf_big.data()).ok());
  const int small_n = 1;
  qb::RolloutProblem<double> pb = big.problem();
  pb.n = small_n;  // the first drones of the same batch
  pb.n_params = small_n;
  std::vector<double> xf_small(12 * static_cast<std::size_t>(small_n));
  REQUIRE(qb::rollout<double>(pb, opt, xf_small.data()).ok());
  const std::vector<double> head(xf_big.begin(), xf_big.begin() + 12 * small_n);
  CHECK(xf_small == head);
}

TEST_CASE("rollout at this level: equals the baseline level bit for bit and the single drone to rounding",
          "[batch][isa]") {
  // The single-drone engine uses libm's sin/cos, the batch the lanes' sincos: 1e-12 (double) and
  // 1e-5 (float) relative after 400 RK4 steps.
  SECTION("double") { check_level<double>(1e-12); }
  SECTION("float") { check_level<float>(1e-5); }
}
