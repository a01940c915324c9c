// Batched rollouts (include/quadcopter/batch/rollout.hpp): RK4 time per drone-step for
// N = 1 ... 65,536 drones, float and double, one thread and every core; and the LQR design
// (CARE solve on the exact hover linearisation). One benchmark sample is one rollout of
// steps = max(kMinSteps, kWork / N) steps (kWork = 2^18 drone-steps), named "... N=<n> steps=<s>",
// so every figure is mean / (N steps); benchmarks/run.sh turns them into ns per drone-step and
// M drone-steps/s. "batch rk4 euler|quaternion<T> N=16384 steps=200 threads=2" compare the two
// models on the lanes; "batch rk4 calm|dryden<T> N=4096" the cost of per-drone turbulence. Set-up (validating and packing the drones, starting the threads) is inside the
// sample, as a user of rollout() pays it; kMinSteps keeps it a small part of the large batches.
#define CATCH_CONFIG_ENABLE_BENCHMARKING
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <quadcopter/batch/rollout.hpp>
#include <quadcopter/control/lqr.hpp>
#include <quadcopter/quadcopter.hpp>

namespace {

namespace qb = quadcopter::batch;
constexpr std::int64_t kWork = std::int64_t(1) << 18;  // drone-steps per sample (at least)
constexpr std::int64_t kMinSteps = 64;

std::int64_t steps_for(std::int64_t n) { return std::max(kMinSteps, kWork / n); }

/// N drones of Model (NewtonEuler: 12 states; NewtonEulerQuaternion: the same initial states
/// converted by euler_to_quaternion_state, 13), constant rotor speeds near hover.
template <class T, template <class> class Model = quadcopter::NewtonEuler>
struct Problem {
  static constexpr int kN = Model<double>::kStates;
  std::vector<T> x0, omega, xf;
  std::vector<quadcopter::wind::Sum> winds;  ///< empty: calm; else one per drone
  std::int64_t n;
  explicit Problem(std::int64_t n_) : x0(kN * n_), omega(4 * n_), xf(kN * n_), n(n_) {
    const double wh = quadcopter::hover_speed(quadcopter::Params<double>{});
    for (std::int64_t i = 0; i < n; ++i) {
      const double a = 0.1 * std::sin(0.37 * double(i));
      const double s[12] = {0.3, -0.2, 1.5, 0.4, -0.7, 0.2, 0.15 + a, -0.25, 0.6, 0.8, -0.5, 1.2};
      const quadcopter::StateVector<double> x12 = Eigen::Map<const quadcopter::StateVector<double>>(s);
      Eigen::Matrix<double, kN, 1> x;
      if constexpr (kN == 13)
        x = quadcopter::euler_to_quaternion_state(x12);
      else
        x = x12;
      for (int j = 0; j < kN; ++j) x0[kN * i + j] = T(x[j]);
      const double w[4] = {wh * 1.002, wh * 0.999, wh * 1.001, wh * 0.997};
      for (int j = 0; j < 4; ++j) omega[4 * i + j] = T(w[j]);
    }
  }
  double run(int threads, std::int64_t steps) {
    qb::RolloutProblem<T> pb;
    pb.n = n;
    pb.x0 = x0.data();
    pb.drive = qb::ConstantSpeeds<T>{omega.data()};
    if (!winds.empty()) {
      pb.wind = winds.data();
      pb.n_wind = static_cast<std::int64_t>(winds.size());
    }
    qb::RolloutOptions opt;
    opt.dt = 1e-3;
    opt.steps = steps;
    opt.threads = threads;
    qb::rollout<Model>(pb, opt, xf.data());
    return double(xf[0] + xf[kN * (n - 1) + 8]);
  }
  double run(int threads) { return run(threads, steps_for(n)); }
};

template <class T>
void bench_sizes(const char* type) {
  const int all = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  {  // the single-drone rk4_step on the same state and input: the small-N reference
    Problem<T> p(1);
    const quadcopter::NewtonEuler<T> model;
    const std::string name = std::string("batch single<") + type + "> N=1 steps=" + std::to_string(steps_for(1)) +
                             " threads=1";
    BENCHMARK(name.c_str()) {
      quadcopter::StateVector<T> x = Eigen::Map<const quadcopter::StateVector<T>>(p.x0.data());
      const quadcopter::RotorSpeeds<T> u = Eigen::Map<const quadcopter::RotorSpeeds<T>>(p.omega.data());
      for (std::int64_t s = 0; s < steps_for(1); ++s) x = quadcopter::rk4_step(model, x, u, T(1e-3));
      return double(x[0] + x[8]);
    };
  }
  for (std::int64_t n : {std::int64_t(1), std::int64_t(16), std::int64_t(64), std::int64_t(256), std::int64_t(4096),
                         std::int64_t(65536)}) {
    Problem<T> p(n);
    for (int threads : {1, all}) {
      if (threads == all && all == 1) continue;
      const std::string name = std::string("batch rk4<") + type + "> N=" + std::to_string(n) +
                               " steps=" + std::to_string(steps_for(n)) + " threads=" + std::to_string(threads);
      BENCHMARK(name.c_str()) { return p.run(threads); };
    }
  }
}

/// The trigonometry of one RK4 drone-step alone: 4 stages x 3 angles = 12 sincos_lanes (one per
/// angle and stage since EulerTrig shares each angle's pair) on N drones' worth of independent
/// angles, so that the fraction of a step spent in sin/cos is this over the rk4 figure.
template <class T>
void bench_trig(const char* type, std::int64_t n) {
  constexpr int W = qb::kDefaultWidth<T>;
  const std::int64_t chunks = (n + W - 1) / W;
  std::vector<qb::Lanes<T, W>> angles(static_cast<std::size_t>(3 * chunks));
  for (std::size_t i = 0; i < angles.size(); ++i)
    for (int l = 0; l < W; ++l) angles[i][l] = T(0.1 * std::sin(0.37 * double(i * W + l)));
  const std::string name = std::string("batch trig<") + type + "> N=" + std::to_string(chunks * W) +
                           " steps=1 threads=1";
  BENCHMARK(name.c_str()) {
    qb::Lanes<T, W> acc(T(0));
    for (int stage = 0; stage < 4; ++stage) {
      const qb::Lanes<T, W> shift(T(1e-3) * T(stage));  // four stages, four different arguments
      for (const auto& a : angles) {  // independent evaluations: throughput, as in the step
        qb::Lanes<T, W> s, c;
        sin_cos(a + shift, s, c);
        acc += s + c;
      }
    }
    return acc[0];
  };
}

}  // namespace

TEST_CASE("batched RK4 per drone-step", "[benchmark][batch]") {
  std::printf("batch kernels compiled for %s: %d float / %d double lanes\n", qb::isa_name(qb::kCompiledIsa),
              qb::kDefaultWidth<float>, qb::kDefaultWidth<double>);
  bench_sizes<float>("float");
  bench_sizes<double>("double");
  bench_trig<float>("float", 4096);
  bench_trig<double>("double", 4096);
}

// The quaternion model on the lanes against NewtonEuler: N = 16,384 drones, 200 steps, 2 threads,
// float and double (the figures of benchmarks/README.md). The quaternion right-hand side has no
// sine or cosine; it has 13 states instead of 12 and a projection (sqrt, 4 divisions) per step.
template <class T>
void bench_models(const char* type) {
  constexpr std::int64_t n = 16384, steps = 200;
  Problem<T, quadcopter::NewtonEuler> euler(n);
  Problem<T, quadcopter::NewtonEulerQuaternion> quat(n);
  const std::string tail = std::string("<") + type + "> N=16384 steps=200 threads=2";
  BENCHMARK(("batch rk4 euler" + tail).c_str()) { return euler.run(2, steps); };
  BENCHMARK(("batch rk4 quaternion" + tail).c_str()) { return quat.run(2, steps); };
}

// The cost of per-drone wind (RolloutProblem::wind): N = 4096 drones, each in its own Dryden
// realisation (16 s period at 5 ms), and the same drones in one fleet (Dryden::fleet: one realisation
// of the default 1024 s period at 10 ms, drone i at i period / N), against the same drones calm;
// 1 thread and every core.
template <class T>
void bench_wind(const char* type) {
  constexpr std::int64_t n = 4096;
  const int all = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Problem<T> calm(n), windy(n), fleet(n);
  for (std::int64_t i = 0; i < n; ++i) {
    quadcopter::wind::Dryden::Spec spec;
    spec.seed = static_cast<std::uint64_t>(i), spec.period = 16.0, spec.dt = 0.005;
    windy.winds.emplace_back(std::vector<quadcopter::wind::Sum::Part>{quadcopter::wind::Dryden(spec)});
  }
  for (const quadcopter::wind::Dryden& d : quadcopter::wind::Dryden(quadcopter::wind::Dryden::Spec{}).fleet(n))
    fleet.winds.emplace_back(std::vector<quadcopter::wind::Sum::Part>{d});
  for (int threads : {1, all}) {
    if (threads == all && all == 1) continue;
    const std::string tail = std::string("<") + type + "> N=4096 steps=" + std::to_string(steps_for(n)) +
                             " threads=" + std::to_string(threads);
    BENCHMARK(("batch rk4 calm" + tail).c_str()) { return calm.run(threads); };
    BENCHMARK(("batch rk4 dryden" + tail).c_str()) { return windy.run(threads); };
    BENCHMARK(("batch rk4 fleet" + tail).c_str()) { return fleet.run(threads); };
  }
}

TEST_CASE("batched RK4 in per-drone Dryden winds", "[benchmark][batch][wind]") {
  bench_wind<float>("float");
  bench_wind<double>("double");
}

TEST_CASE("batched RK4: quaternion vs NewtonEuler", "[benchmark][batch][quaternion]") {
  bench_models<float>("float");
  bench_models<double>("double");
}

TEST_CASE("LQR design", "[benchmark][lqr]") {
  const quadcopter::NewtonEuler<double> model;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(12, 12), R = Eigen::MatrixXd::Identity(4, 4);
  BENCHMARK("design_hover_lqr (linearise + CARE)") {
    return quadcopter::design_hover_lqr(model, Q, R).gain()(0, 0);
  };
  const auto lin = quadcopter::linearize(model, model.hover_state(), model.hover_input());
  BENCHMARK("lqr (CARE solve, 12 states, 4 inputs)") { return quadcopter::lqr(lin.A, lin.B, Q, R).K(0, 0); };
}
