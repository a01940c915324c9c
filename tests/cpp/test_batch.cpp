// The batched engine (include/quadcopter/batch): the lane scalar compiles the shared model code,
// the vectorised sincos meets its ULP bound, batched rollouts equal the single-drone engine to
// rounding, results do not depend on the thread count, per-drone inputs/params and the in-loop
// feedback behave, and errors surface as exceptions or per-drone statuses.
#include "compiled_once.hpp"  // lqr() compiled once; first
#include <atomic>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <quadcopter/batch/env.hpp>
#include <quadcopter/batch/rollout.hpp>
#include <quadcopter/control/lqr.hpp>

#include "batch_support.hpp"
#include "test_support.hpp"

using quadcopter::batch::Lanes;
using LD = Lanes<double, 4>;
using LF = Lanes<float, 8>;

// Explicit instantiation: the SAME templated model code for lane scalars (LD, LF: two registers
// of lanes, a width the arithmetic tests below use; the rollouts at the width they run at).
template struct quadcopter::Params<LD>;
template struct quadcopter::Params<LF>;
template class quadcopter::NewtonEuler<LD>;
template class quadcopter::NewtonEuler<LF>;
template struct quadcopter::EulerTrig<LD>;
template struct quadcopter::EulerTrig<LF>;
#define QUADCOPTER_INSTANTIATE_LANE_STEPS(S)                                                        \
  template quadcopter::StateVector<S> quadcopter::euler_step(const quadcopter::NewtonEuler<S>&,    \
      const quadcopter::StateVector<S>&, const quadcopter::RotorSpeeds<S>&, const S&) noexcept;     \
  template quadcopter::StateVector<S> quadcopter::rk4_step(const quadcopter::NewtonEuler<S>&,      \
      const quadcopter::StateVector<S>&, const quadcopter::RotorSpeeds<S>&, const S&) noexcept;     \
  template quadcopter::Matrix3<S> quadcopter::rotation_WB(const quadcopter::EulerTrig<S>&) noexcept;
QUADCOPTER_INSTANTIATE_LANE_STEPS(LD)
QUADCOPTER_INSTANTIATE_LANE_STEPS(LF)
template quadcopter::batch::RolloutReport quadcopter::batch::rollout<quadcopter::NewtonEuler, double, quadcopter::batch::kDefaultWidth<double>>(
    const quadcopter::batch::RolloutProblem<double>&, const quadcopter::batch::RolloutOptions&, double*, double*);
template quadcopter::batch::RolloutReport quadcopter::batch::rollout<quadcopter::NewtonEuler, float, quadcopter::batch::kDefaultWidth<float>>(
    const quadcopter::batch::RolloutProblem<float>&, const quadcopter::batch::RolloutOptions&, float*, float*);
template void quadcopter::batch::env_step<double, quadcopter::batch::kDefaultWidth<double>>(
    const quadcopter::batch::EnvSpec&, const quadcopter::batch::EnvArrays<double>&, const double*, const std::uint8_t*,
    const quadcopter::batch::EnvOutputs&);
template void quadcopter::batch::env_step<float, quadcopter::batch::kDefaultWidth<float>>(
    const quadcopter::batch::EnvSpec&, const quadcopter::batch::EnvArrays<float>&, const double*, const std::uint8_t*,
    const quadcopter::batch::EnvOutputs&);
template class quadcopter::NewtonEulerQuaternion<LD>;
template class quadcopter::NewtonEulerQuaternion<LF>;
template quadcopter::batch::RolloutReport quadcopter::batch::rollout<quadcopter::NewtonEulerQuaternion, double, quadcopter::batch::kDefaultWidth<double>>(
    const quadcopter::batch::RolloutProblem<double>&, const quadcopter::batch::RolloutOptions&, double*, double*);
template quadcopter::batch::RolloutReport quadcopter::batch::rollout<quadcopter::NewtonEulerQuaternion, float, quadcopter::batch::kDefaultWidth<float>>(
    const quadcopter::batch::RolloutProblem<float>&, const quadcopter::batch::RolloutOptions&, float*, float*);

long qct_allocation_count();  // test_alloc.cpp: heap allocations so far (global operator new)

namespace {

namespace qb = quadcopter::batch;
using qct_batch::Batch;
using qct_batch::rel_diff;
using quadcopter::NewtonEuler;
using quadcopter::Params;
using quadcopter::RotorSpeeds;
using quadcopter::StateVector;

template <class T>
void check_against_single(qb::Step method, double tol) {
  const int n = 37, steps = 400;  // 37: the last chunk is partly padding
  const Batch<T> b(n, 11);
  qb::RolloutOptions opt;
  opt.dt = 1e-3;
  opt.steps = steps;
  opt.method = method;
  opt.threads = 2;
  std::vector<T> xf(12 * n);
  const qb::RolloutReport rep = qb::rollout<T>(b.problem(), opt, xf.data());
  REQUIRE(rep.ok());
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const NewtonEuler<T> model(b.params[i].template cast<T>());
    StateVector<T> x = b.state(i);
    for (int s = 0; s < steps; ++s)
      x = method == qb::Step::rk4 ? quadcopter::rk4_step(model, x, b.input(i), T(opt.dt))
                                  : quadcopter::euler_step(model, x, b.input(i), T(opt.dt));
    worst = std::max(worst, rel_diff<T>(Eigen::Map<const StateVector<T>>(&xf[12 * i]), x));
  }
  INFO("max relative difference batched vs single-drone: " << worst);
  CHECK(worst <= tol);
}

}  // namespace

// The quaternion model's batches: its x0 from a Batch, simulate() of one drone.
namespace {
using quadcopter::NewtonEulerQuaternion;
template <class T>
using QState = quadcopter::QuaternionStateVector<T>;

/// b's drones with their attitudes as quaternions (euler_to_quaternion_state in double, then T).
template <class T>
std::vector<T> quaternion_x0(const Batch<T>& b) {
  std::vector<T> q(13 * static_cast<std::size_t>(b.n));
  for (int i = 0; i < b.n; ++i) {
    const QState<double> x = quadcopter::euler_to_quaternion_state(StateVector<double>(b.state(i).template cast<double>()));
    for (int j = 0; j < 13; ++j) q[13 * i + j] = static_cast<T>(x[j]);
  }
  return q;
}

template <class T>
double rel_diff13(const QState<T>& a, const QState<T>& b) {
  return static_cast<double>((a - b).template lpNorm<Eigen::Infinity>() /
                             std::max(T(1), b.template lpNorm<Eigen::Infinity>()));
}

/// simulate() of one quaternion drone (fixed steps, constant rotor speeds): its final state.
QState<double> simulate_quaternion(const Params<double>& p, const QState<double>& x0, const RotorSpeeds<double>& w,
                                   quadcopter::Method method, int steps, double dt) {
  quadcopter::SimulateOptions so;
  so.method = method;
  so.dt = dt;
  so.t_final = steps * dt;
  const auto traj = quadcopter::simulate(NewtonEulerQuaternion<double>(p), x0, quadcopter::constant_input(w), so);
  REQUIRE(traj.ok());
  REQUIRE(traj.steps == steps);
  return traj.x.row(traj.x.rows() - 1).transpose();
}

struct QuaternionVsSimulate {
  double worst = 0;
  int identical = 0;
};

/// Batch of 37 drones (per-drone params, the last chunk partly padding) against simulate() per
/// drone. dt = 2^-10: simulate()'s step t_{k+1} - t_k is then exactly dt, as the batch's.
template <class T>
QuaternionVsSimulate quaternion_against_simulate(qb::Step method) {
  const int n = 37, steps = 512;
  const double dt = 1.0 / 1024;
  const Batch<T> b(n, 11);
  const std::vector<T> q0 = quaternion_x0(b);
  qb::RolloutProblem<T> pb = b.problem();
  pb.x0 = q0.data();
  qb::RolloutOptions opt;
  opt.dt = dt;
  opt.steps = steps;
  opt.method = method;
  opt.threads = 2;
  std::vector<T> xf(13 * n);
  const qb::RolloutReport rep = qb::rollout<NewtonEulerQuaternion>(pb, opt, xf.data());
  REQUIRE(rep.ok());
  QuaternionVsSimulate r;
  for (int i = 0; i < n; ++i) {
    QState<double> x0;
    for (int j = 0; j < 13; ++j) x0[j] = static_cast<double>(q0[13 * i + j]);
    const QState<double> x = simulate_quaternion(b.params[i], x0, b.input(i).template cast<double>(),
                                                 method == qb::Step::rk4 ? quadcopter::Method::rk4 : quadcopter::Method::euler,
                                                 steps, dt);
    const QState<double> xb = Eigen::Map<const QState<T>>(&xf[13 * i]).template cast<double>();
    r.worst = std::max(r.worst, rel_diff13<double>(xb, x));
    r.identical += xb == x;
  }
  return r;
}

/// Four drones of `b` (its first four) in the lanes of one chunk: their Params, states and rotor speeds.
struct LaneCase {
  quadcopter::Params<LD> p;
  StateVector<LD> x;
  RotorSpeeds<LD> u;
  explicit LaneCase(const Batch<double>& b) {
    for (int l = 0; l < 4; ++l) {
      p.m[l] = b.params[l].m, p.Ixx[l] = b.params[l].Ixx, p.Iyy[l] = b.params[l].Iyy;
      p.Ax[l] = b.params[l].Ax, p.k[l] = b.params[l].k, p.b[l] = b.params[l].b;
      for (int j = 0; j < 12; ++j) x[j][l] = b.x0[12 * l + j];
      for (int j = 0; j < 4; ++j) u[j][l] = b.omega[4 * l + j];
    }
  }
};
}  // namespace

TEST_CASE("Lanes: arithmetic is lane-wise and broadcasts scalars", "[batch]") {
  LD a, b;
  for (int l = 0; l < 4; ++l) a[l] = l + 1, b[l] = 2 * l - 3;
  const LD c = (a + b) * a / LD(2) - (-b) + 1.5;
  for (int l = 0; l < 4; ++l) CHECK(c[l] == ((a[l] + b[l]) * a[l] / 2 + b[l] + 1.5));
  const LD r = sqrt(abs(b));
  for (int l = 0; l < 4; ++l) CHECK(r[l] == std::sqrt(std::abs(b[l])));
  CHECK(quadcopter::value_of(a) == 1.0);  // boundary code reads lane 0
}

TEST_CASE("NewtonEuler<Lanes> equals NewtonEuler<double> lane by lane", "[batch]") {
  const Batch<double> b(4, 3);
  const LaneCase c(b);
  const StateVector<LD>& x = c.x;
  const RotorSpeeds<LD>& u = c.u;
  const NewtonEuler<LD> ml(c.p);
  const StateVector<LD> xd = ml.derivative(x, u);
  const StateVector<LD> x1 = quadcopter::rk4_step(ml, x, u, LD(1e-3));
  for (int l = 0; l < 4; ++l) {
    const NewtonEuler<double> m(b.params[l]);
    const StateVector<double> d = m.derivative(b.state(l), b.input(l));
    const StateVector<double> s1 = quadcopter::rk4_step(m, b.state(l), b.input(l), 1e-3);
    StateVector<double> dl, s1l;
    for (int j = 0; j < 12; ++j) dl[j] = xd[j][l], s1l[j] = x1[j][l];
    CHECK(rel_diff<double>(dl, d) <= 1e-14);
    CHECK(rel_diff<double>(s1l, s1) <= 1e-15);
  }
}

TEST_CASE("ISA levels: names, the CPU's levels and the QUADCOPTER_BATCH_ISA selection", "[batch][isa]") {
  for (qb::Isa isa : qb::kIsaLevels) {
    qb::Isa parsed = qb::Isa::avx512;
    CHECK(qb::parse_isa(qb::isa_name(isa), parsed));
    CHECK(parsed == isa);
  }
  qb::Isa ignored;
  CHECK_FALSE(qb::parse_isa("AVX2", ignored));  // exact, lower-case names only
  CHECK_FALSE(qb::parse_isa(nullptr, ignored));
  // The CPU's levels nest, and the tests themselves are built for the baseline.
  CHECK(qb::cpu_supports(qb::Isa::baseline));
  if (qb::cpu_supports(qb::Isa::avx512)) CHECK(qb::cpu_supports(qb::Isa::avx2));
  CHECK(qb::cpu_supports(qb::best_cpu_isa()));
  CHECK(qb::kCompiledIsa == qb::Isa::baseline);
  CHECK(qb::kDefaultWidth<double> == 2);  // one SSE2 register
  CHECK(qb::kDefaultWidth<float> == 4);
  // The variable only lowers the level; a wider or unknown value keeps the best, with a warning.
  std::string w;
  CHECK(qb::select_isa(qb::Isa::avx2, nullptr, &w) == qb::Isa::avx2);
  CHECK(qb::select_isa(qb::Isa::avx2, "", &w) == qb::Isa::avx2);
  CHECK(w.empty());
  CHECK(qb::select_isa(qb::Isa::avx512, "avx2", &w) == qb::Isa::avx2);
  CHECK(qb::select_isa(qb::Isa::avx2, "baseline", &w) == qb::Isa::baseline);
  CHECK(w.empty());
  CHECK(qb::select_isa(qb::Isa::avx2, "avx512", &w) == qb::Isa::avx2);
  CHECK(w.find("at most avx2") != std::string::npos);
  w.clear();
  CHECK(qb::select_isa(qb::Isa::baseline, "sse9", &w) == qb::Isa::baseline);
  CHECK(w.find("'sse9' is not one of") != std::string::npos);
  // Where a level's kernels are missing: the next lower one, else the next higher one.
  const bool all[3] = {true, true, true}, no_avx2[3] = {true, false, true}, wide_only[3] = {false, true, true},
             none[3] = {false, false, false};
  CHECK(qb::nearest_available(qb::Isa::avx2, all) == qb::Isa::avx2);
  CHECK(qb::nearest_available(qb::Isa::avx2, no_avx2) == qb::Isa::baseline);
  CHECK(qb::nearest_available(qb::Isa::baseline, wide_only) == qb::Isa::avx2);
  CHECK(qb::nearest_available(qb::Isa::avx512, wide_only) == qb::Isa::avx512);
  CHECK(qb::nearest_available(qb::Isa::avx512, none) == qb::Isa::avx512);
}

TEST_CASE("EulerTrig: one sin_cos per angle gives the sine and cosine of each", "[batch][sincos]") {
  LD eta[3];
  for (int l = 0; l < 4; ++l) eta[0][l] = 0.3 * l - 0.5, eta[1][l] = -0.2 * l + 0.1, eta[2][l] = 2.5 * l - 3.0;
  quadcopter::Vector3<LD> e(eta[0], eta[1], eta[2]);
  const quadcopter::EulerTrig<LD> c(e);
  for (int l = 0; l < 4; ++l) {  // the lanes' sincos: within 1 ULP of libm, which is within 1 ULP
    CHECK(std::abs(c.sphi[l] - std::sin(eta[0][l])) <= 4e-16);
    CHECK(std::abs(c.cth[l] - std::cos(eta[1][l])) <= 4e-16);
    CHECK(std::abs(c.spsi[l] - std::sin(eta[2][l])) <= 4e-16);
    CHECK(std::abs(c.cpsi[l] - std::cos(eta[2][l])) <= 4e-16);
  }
  const quadcopter::EulerTrig<double> d(quadcopter::Vector3<double>(0.4, -0.3, 2.0));
  CHECK(d.sphi == std::sin(0.4));  // double: exactly libm's
  CHECK(d.cth == std::cos(-0.3));
}

TEST_CASE("vectorised sincos: special values", "[batch][sincos]") {
  double s, c;
  qb::sincos_scalar(0.0, s, c);
  CHECK(s == 0.0);
  CHECK(c == 1.0);
  qb::sincos_scalar(-0.0, s, c);
  CHECK(std::signbit(s));
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    qb::sincos_scalar(bad, s, c);
    CHECK(std::isnan(s));
    CHECK(std::isnan(c));
  }
  // Exact quadrant boundaries and their neighbours.
  for (int k = -8; k <= 8; ++k) {
    const double x = k * M_PI / 2;
    qb::sincos_scalar(x, s, c);
    CHECK(std::abs(s - std::sin(x)) <= 1e-15);
    CHECK(std::abs(c - std::cos(x)) <= 1e-15);
  }
}

TEST_CASE("batched rk4/euler equal the single-drone engine (double 1e-12, float 1e-5)", "[batch]") {
  SECTION("rk4 double") { check_against_single<double>(qb::Step::rk4, 1e-12); }
  SECTION("rk4 float") { check_against_single<float>(qb::Step::rk4, 1e-5); }
  SECTION("euler double") { check_against_single<double>(qb::Step::euler, 1e-12); }
  SECTION("euler float") { check_against_single<float>(qb::Step::euler, 1e-5); }
}

namespace {
/// Runs pb (Model, kN states a drone) with 1 thread and then 2, 3, 7, 64 threads and block sizes 1,
/// 17, auto: every final and recorded state must be bit-identical. Returns the recorded states.
template <template <class> class Model>
std::vector<double> check_thread_invariance(const qb::RolloutProblem<double>& pb, int steps, int k) {
  constexpr int kN = Model<double>::kStates;
  const std::int64_t n = pb.n, nrec = qb::recorded_count(steps, k);
  std::vector<double> ref(kN * n), ref_rec(nrec * kN * n);
  qb::RolloutOptions opt;
  opt.steps = steps;
  opt.record_every = k;
  opt.threads = 1;
  REQUIRE(qb::rollout<Model>(pb, opt, ref.data(), ref_rec.data()).ok());
  for (int threads : {2, 3, 7, 64}) {
    for (std::int64_t block : {std::int64_t(1), std::int64_t(17), std::int64_t(0)}) {
      std::vector<double> xf(kN * n), rec(nrec * kN * n);
      opt.threads = threads;
      opt.block_steps = block;
      const auto rep = qb::rollout<Model>(pb, opt, xf.data(), rec.data());
      INFO(kN << " states, threads " << threads << ", block " << block);
      CHECK(rep.ok());
      CHECK(std::memcmp(xf.data(), ref.data(), xf.size() * sizeof(double)) == 0);
      CHECK(std::memcmp(rec.data(), ref_rec.data(), rec.size() * sizeof(double)) == 0);
    }
  }
  CHECK(std::memcmp(ref_rec.data(), pb.x0, kN * n * sizeof(double)) == 0);  // state 0 is x0
  return ref_rec;
}
}  // namespace

TEST_CASE("batched results are bit-identical for any thread count and block size", "[batch]") {
  const int n = 53, steps = 300, k = 7;
  const Batch<double> b(n, 5);
  const std::vector<double> ref_rec = check_thread_invariance<NewtonEuler>(b.problem(), steps, k);
  // The recorded states are the states at steps 0, k, 2k, ...
  const NewtonEuler<double> m(b.params[4]);
  StateVector<double> x = b.state(4);
  for (int s = 1; s <= steps; ++s) {
    x = quadcopter::rk4_step(m, x, b.input(4), 1e-3);
    if (s % k == 0) CHECK(rel_diff<double>(Eigen::Map<const StateVector<double>>(&ref_rec[(s / k) * 12 * n + 12 * 4]), x) <= 1e-12);
  }
  SECTION("the quaternion model") {
    const std::vector<double> q0 = quaternion_x0(b);
    qb::RolloutProblem<double> pb = b.problem();
    pb.x0 = q0.data();
    check_thread_invariance<NewtonEulerQuaternion>(pb, steps, k);
  }
}
TEST_CASE("per-step rotor inputs and a shared Params (both models)", "[batch]") {
  const int n = 9, steps = 120;
  Batch<float> b(n, 21);
  std::vector<float> w(static_cast<std::size_t>(steps) * n * 4);
  std::mt19937 gen(2);
  std::uniform_real_distribution<float> u(590.f, 650.f);
  for (float& v : w) v = u(gen);
  const Params<double> shared;
  qb::RolloutProblem<float> pb = b.problem();
  pb.drive = qb::PerStepSpeeds<float>{w.data()};
  pb.params = &shared;
  pb.n_params = 1;
  qb::RolloutOptions opt;
  opt.steps = steps;
  opt.dt = 2e-3;
  std::vector<float> xf(12 * n);
  REQUIRE(qb::rollout<float>(pb, opt, xf.data()).ok());
  const NewtonEuler<float> m(shared.cast<float>());
  for (int i = 0; i < n; ++i) {
    StateVector<float> x = b.state(i);
    for (int s = 0; s < steps; ++s)
      x = quadcopter::rk4_step(m, x, RotorSpeeds<float>(Eigen::Map<const RotorSpeeds<float>>(&w[4 * (s * n + i)])), 2e-3f);
    CHECK(rel_diff<float>(Eigen::Map<const StateVector<float>>(&xf[12 * i]), x) <= 1e-5);
  }
  // The quaternion model, against the single-drone fixed-step loop in double (rk4_step, then the projection).
  const std::vector<float> q0 = quaternion_x0(b);
  pb.x0 = q0.data();
  std::vector<float> xq(13 * n);
  REQUIRE(qb::rollout<NewtonEulerQuaternion>(pb, opt, xq.data()).ok());
  const NewtonEulerQuaternion<double> mq(shared);
  for (int i = 0; i < n; ++i) {
    QState<double> x = Eigen::Map<const QState<float>>(&q0[13 * i]).cast<double>();
    for (int s = 0; s < steps; ++s) {
      x = quadcopter::rk4_step(mq, x, RotorSpeeds<double>(Eigen::Map<const RotorSpeeds<float>>(&w[4 * (s * n + i)]).cast<double>()), 2e-3);
      mq.normalize_state(x);
    }
    CHECK(rel_diff13<double>(Eigen::Map<const QState<float>>(&xq[13 * i]).cast<double>(), x) <= 1e-5);
  }
}

TEST_CASE("in-loop linear feedback equals LqrController on the single-drone engine", "[batch]") {
  const Params<double> p;
  const NewtonEuler<double> model(p);
  Eigen::VectorXd q(12);
  q << 10, 10, 10, 1, 1, 1, 10, 10, 10, 1, 1, 1;
  const Eigen::MatrixXd Q = q.asDiagonal(), R = 1e-3 * Eigen::MatrixXd::Identity(4, 4);
  const auto ctrl = quadcopter::design_hover_lqr(model, Q, R);
  const int n = 11, steps = 2000;
  Batch<double> b(n, 8, 0.2);
  for (int i = 0; i < n; ++i) {
    b.params[i] = p;
    b.x0[12 * i + quadcopter::idx::psi] += 3.0 * (i % 3);  // the yaw error is wrapped
  }
  qb::LinearFeedback<double> fb;
  fb.K = ctrl.gain();
  qb::RolloutProblem<double> pb = b.problem();
  pb.drive = fb;  // no feedforward: each drone's hover speed
  qb::RolloutOptions opt;
  opt.steps = steps;
  std::vector<double> xf(12 * n);
  REQUIRE(qb::rollout<double>(pb, opt, xf.data()).ok());
  for (int i = 0; i < n; ++i) {
    StateVector<double> x = b.state(i);
    for (int s = 0; s < steps; ++s) x = quadcopter::rk4_step(model, x, ctrl(0.0, x), opt.dt);
    const StateVector<double> xb = Eigen::Map<const StateVector<double>>(&xf[12 * i]);
    INFO("drone " << i);
    CHECK(rel_diff<double>(xb, x) <= 1e-9);
    CHECK(xb.head<3>().norm() < 1.0);  // on its way back to hover (from 0.2 m/s and up to 6 rad of yaw)
  }
}

TEST_CASE("batched errors: invalid arguments throw, failures mid-run are per drone", "[batch]") {
  Batch<double> b(10, 4);
  std::vector<double> xf(12 * 10);
  qb::RolloutOptions opt;
  opt.steps = 10;
  auto throws_with = [&](qb::RolloutProblem<double> pb, qb::RolloutOptions o, const char* what) {
    INFO(what);
    CHECK_THROWS_WITH(qb::rollout<double>(pb, o, xf.data()), Catch::Contains(what));
  };
  SECTION("arguments") {
    qb::RolloutOptions o = opt;
    o.dt = 0.0;
    throws_with(b.problem(), o, "dt = 0");
    o = opt;
    o.steps = -1;
    throws_with(b.problem(), o, "steps = -1");
    qb::RolloutProblem<double> pb = b.problem();
    pb.n = 0;
    throws_with(pb, opt, "at least one drone");
    b.params[2].m = -1.0;
    throws_with(b.problem(), opt, "params[2]");
    b.params[2].m = 0.5;
    b.omega[4 * 3 + 1] = -5.0;
    throws_with(b.problem(), opt, "rotor 2 of drone 3");
    b.omega[4 * 3 + 1] = std::numeric_limits<double>::infinity();  // within omega_max = inf, not finite
    REQUIRE(std::isinf(b.params[3].omega_max));
    throws_with(b.problem(), opt, "rotor 2 of drone 3 is inf rad/s, it must be finite");
    b.omega[4 * 3 + 1] = 600.0;
    b.x0[12 * 5 + quadcopter::idx::theta] = M_PI / 2;
    throws_with(b.problem(), opt, "x0[5] is at the ZYX Euler singularity");
    b.x0[12 * 5 + quadcopter::idx::theta] = std::numeric_limits<double>::quiet_NaN();
    throws_with(b.problem(), opt, "x0[5, 7]");
  }
  SECTION("singularity and overflow mid-run") {
    for (int j = 6; j < 12; ++j) b.x0[12 * 1 + j] = 0.0;  // a pure pitch rate: through 90 deg within 0.05 s
    b.x0[12 * 1 + quadcopter::idx::q] = 40.0;
    b.x0[12 * 6 + quadcopter::idx::vx] = 1e308;     // overflows to inf
    b.x0[12 * 6 + quadcopter::idx::vy] = -1e308;
    opt.steps = 100;
    const qb::RolloutReport rep = qb::rollout<double>(b.problem(), opt, xf.data());
    CHECK_FALSE(rep.ok());
    CHECK(rep.failed() == 2);
    CHECK(rep.status[1] == qb::DroneStatus::singular);
    CHECK(rep.fail_step[1] > 0);
    CHECK(rep.fail_step[1] < 100);
    CHECK(rep.status[6] == qb::DroneStatus::non_finite);
    CHECK(rep.status[0] == qb::DroneStatus::ok);
    CHECK(rep.message().find("drone 1") != std::string::npos);
    for (int i : {0, 2, 3, 4, 5, 7, 8, 9}) CHECK(std::isfinite(xf[12 * i]));
  }
}

TEST_CASE("run_shares: threads that cannot start leave their shares to the caller", "[batch]") {
  // The third spawn and later fail as a thread limit would: the two started threads are joined
  // and every share still runs exactly once.
  for (int fail_from : {0, 2}) {
    std::vector<std::atomic<int>> ran(16);
    for (auto& r : ran) r.store(0);
    int spawned = 0;
    auto spawn = [&](auto&& fn) {
      if (spawned >= fail_from) throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again));
      ++spawned;
      return std::thread(std::forward<decltype(fn)>(fn));
    };
    const int used = qb::run_shares(
        16, [&](int s, bool) { ran[static_cast<std::size_t>(s)].fetch_add(1); }, [] {}, [] {}, spawn);
    CHECK(used == fail_from + 1);
    for (const auto& r : ran) CHECK(r.load() == 1);
  }
}

TEST_CASE("run_shares_pooled: every share once per call, from one caller or several at once", "[batch]") {
  // The pool's workers persist between calls; a caller that finds the pool busy runs on threads of
  // its own. Each share runs exactly once either way, and a share's exception reaches its caller.
  auto calls = [](int n_calls, int shares, std::vector<std::atomic<int>>& ran) {
    for (int c = 0; c < n_calls; ++c)
      qb::run_shares_pooled(shares, [&](int s) { ran[static_cast<std::size_t>(s)].fetch_add(1); });
  };
  std::vector<std::atomic<int>> a(7), b(7);
  for (auto& r : a) r.store(0);
  for (auto& r : b) r.store(0);
  std::thread other([&] { calls(300, 7, b); });
  calls(300, 7, a);
  other.join();
  for (const auto& r : a) CHECK(r.load() == 300);
  for (const auto& r : b) CHECK(r.load() == 300);
  std::atomic<int> after{0};
  CHECK_THROWS_WITH(qb::run_shares_pooled(3,
                                          [&](int s) {
                                            if (s == 1) throw std::runtime_error("share 1 failed");
                                          }),
                    "share 1 failed");
  qb::run_shares_pooled(3, [&](int) { after.fetch_add(1); });  // the pool serves on after a failed share
  CHECK(after.load() == 3);
}

TEST_CASE("rollout caps threads at 4 per hardware thread and at the chunk count", "[batch]") {
  const Batch<double> b(4096, 3);
  qb::RolloutProblem<double> pb = b.problem();
  pb.params = nullptr;  // the defaults: 4096 random draws include some that are not a rigid body
  std::vector<double> xf(12 * 4096), ref(12 * 4096);
  qb::RolloutOptions opt;
  opt.steps = 3;
  opt.threads = 1;
  REQUIRE(qb::rollout<double>(pb, opt, ref.data()).ok());
  opt.threads = 20000;
  const auto rep = qb::rollout<double>(pb, opt, xf.data());
  CHECK(rep.threads <= qb::max_threads());
  CHECK(xf == ref);
}

TEST_CASE("progress is reported on the calling thread and can cancel the run", "[batch]") {
  const Batch<float> b(64, 9);
  std::vector<float> xf(12 * 64);
  qb::RolloutOptions opt;
  opt.steps = 1000;
  opt.block_steps = 50;
  opt.threads = 2;
  const std::thread::id caller = std::this_thread::get_id();
  std::int64_t last = -1, calls = 0;
  bool same_thread = true, monotonic = true;
  opt.progress = [&](std::int64_t done, std::int64_t total) {
    same_thread = same_thread && std::this_thread::get_id() == caller;
    monotonic = monotonic && done >= last && total == 64000;
    last = done;
    ++calls;
    return true;
  };
  CHECK(qb::rollout<float>(b.problem(), opt, xf.data()).ok());
  CHECK(same_thread);
  CHECK(monotonic);
  CHECK(last == 64000);
  CHECK(calls >= 20);
  opt.progress = [&](std::int64_t, std::int64_t) { return false; };
  const auto rep = qb::rollout<float>(b.problem(), opt, xf.data());
  CHECK(rep.cancelled);
  CHECK_FALSE(rep.ok());
  opt.progress = [&](std::int64_t, std::int64_t) -> bool { throw std::runtime_error("stop here"); };
  CHECK_THROWS_WITH(qb::rollout<float>(b.problem(), opt, xf.data()), "stop here");
}

TEST_CASE("batch::rollout does not allocate once its threads run", "[alloc][batch]") {
  const int n = 40;
  std::vector<double> x0(12 * n, 0.1), omega(4 * n, 620.0), xf(13 * n), rec(13 * n * 11);
  std::vector<double> q0(13 * n, 0.1);  // the quaternion model: level attitude
  for (int i = 0; i < n; ++i) q0[13 * i + 6] = 1.0, q0[13 * i + 7] = q0[13 * i + 8] = q0[13 * i + 9] = 0.0;
  quadcopter::batch::RolloutProblem<double> pb;
  pb.n = n;
  pb.drive = quadcopter::batch::ConstantSpeeds<double>{omega.data()};
  for (int threads : {1, 2}) {
    for (const bool quaternion : {false, true}) {
      quadcopter::batch::RolloutOptions opt;
      opt.steps = 200;
      opt.block_steps = 10;
      opt.record_every = 20;
      opt.threads = threads;
      long first = -1, last = -1;
      opt.progress = [&](std::int64_t, std::int64_t) {
        last = qct_allocation_count();
        if (first < 0) first = last;
        return true;
      };
      pb.x0 = quaternion ? q0.data() : x0.data();
      INFO("threads " << threads << (quaternion ? ", NewtonEulerQuaternion" : ", NewtonEuler"));
      CHECK((quaternion ? qb::rollout<NewtonEulerQuaternion>(pb, opt, xf.data(), rec.data())
                        : qb::rollout<double>(pb, opt, xf.data(), rec.data())).ok());
      CHECK(first >= 0);
      CHECK(last == first);
    }
  }
}

namespace {
/// The final state of simulate() (rk4, the input sampled every step) with `controller`.
template <class Controller>
StateVector<double> simulate_final(const Params<double>& p, const StateVector<double>& x0, Controller& controller,
                                   int steps, double dt) {
  quadcopter::SimulateOptions so;
  so.method = quadcopter::Method::rk4;
  so.dt = dt;
  so.t_final = steps * dt;
  const auto traj = quadcopter::simulate(NewtonEuler<double>(p), x0, controller, so);
  REQUIRE(traj.ok());
  REQUIRE(traj.steps == steps);
  return traj.x.row(traj.x.rows() - 1).transpose();
}

/// Runs every drone of `b` in the batch with `pd` in the loop and compares it with simulate()
/// driven by a PdController of that drone's parameters and the same gains and set point.
double batch_pd_vs_simulate(const Batch<double>& b, const quadcopter::PdController& pd, int steps,
                            std::vector<double>& xf) {
  qb::RolloutProblem<double> pb = b.problem();
  pb.drive = pd;
  qb::RolloutOptions opt;
  opt.steps = steps;
  xf.assign(12 * b.n, 0.0);
  REQUIRE(qb::rollout<double>(pb, opt, xf.data()).ok());
  double worst = 0;
  for (int i = 0; i < b.n; ++i) {
    quadcopter::PdController single(b.params[i], pd.gains(), pd.z_d(), pd.eta_d());
    const StateVector<double> x = simulate_final(b.params[i], b.state(i), single, steps, opt.dt);
    worst = std::max(worst, rel_diff<double>(Eigen::Map<const StateVector<double>>(&xf[12 * i]), x));
  }
  return worst;
}
}  // namespace

TEST_CASE("in-loop PD (Luukkonen eq. 23) stabilises section 2.4's case and equals PdController", "[batch]") {
  const int n = 9, steps = 5000;  // 5 s at 1 ms
  Batch<double> b(n, 12, 0.05);
  for (int i = 0; i < n; ++i) {  // the paper's initial condition: z = 1 m, eta = 10 deg each, plus noise
    b.x0[12 * i + quadcopter::idx::z] += 1.0;
    for (int j = 6; j < 9; ++j) b.x0[12 * i + j] += 10.0 * M_PI / 180;
  }
  const quadcopter::PdController pd(Params<double>{});  // Table 2, hover at z = 0, level
  std::vector<double> xf;
  const double worst = batch_pd_vs_simulate(b, pd, steps, xf);
  INFO("max relative difference batch vs simulate(PdController): " << worst);
  CHECK(worst <= 1e-10);
  for (int i = 0; i < n; ++i) {
    const StateVector<double> xb = Eigen::Map<const StateVector<double>>(&xf[12 * i]);
    INFO("drone " << i);
    CHECK(std::abs(xb[quadcopter::idx::z]) < 0.1);  // from 1 m to z_d = 0 (overdamped: about 6 cm left at 5 s) ...
    CHECK(xb.segment<3>(quadcopter::idx::euler).cwiseAbs().maxCoeff() < 0.02);  // ... and level
  }
  // float lanes too
  Batch<float> bf(n, 12, 0.05);
  qb::RolloutProblem<float> pf = bf.problem();
  pf.drive = pd;  // one drive: the PD excludes other inputs by construction
  qb::RolloutOptions opt;
  opt.steps = steps;
  std::vector<float> xff(12 * n);
  CHECK(qb::rollout<float>(pf, opt, xff.data()).ok());
}

TEST_CASE("in-loop PD under rotor saturation equals PdController (the best-feasible allocation)", "[batch]") {
  // Issue 10's reproducer: omega_max = 640 rad/s (hover needs 620), a large tilt and yaw error.
  // The batch once clamped each rotor while PdController allocates by priority: 8.6 m apart at 3 s.
  const int n = 6, steps = 3000;
  Batch<double> b(n, 21, 0.02);
  for (int i = 0; i < n; ++i) {
    b.params[i].omega_max = 640.0;  // near (some drones: below) each drone's own hover speed
    b.x0[12 * i + quadcopter::idx::z] += 5.0;
    b.x0[12 * i + quadcopter::idx::phi] += 40.0 * M_PI / 180;
    b.x0[12 * i + quadcopter::idx::theta] += -35.0 * M_PI / 180;
    b.x0[12 * i + quadcopter::idx::psi] += 60.0 * M_PI / 180;
  }
  Params<double> p;
  p.omega_max = 640.0;
  const quadcopter::PdController pd(p, quadcopter::PdGains{}, 1.0);  // climb towards z_d = 1 m
  std::vector<double> xf;
  const double worst = batch_pd_vs_simulate(b, pd, steps, xf);
  INFO("max relative difference batch vs simulate(PdController), saturated: " << worst);
  CHECK(worst <= 1e-9);
  // The case saturates: the allocation gives up part of a command for a while on most drones.
  int saturating_drones = 0;
  for (int i = 0; i < n; ++i) {
    quadcopter::PdController single(b.params[i], pd.gains(), pd.z_d(), pd.eta_d());
    quadcopter::SimulateOptions so;
    so.t_final = steps * 1e-3;
    const auto traj = quadcopter::simulate(NewtonEuler<double>(b.params[i]), b.state(i), single, so);
    int saturated = 0;
    for (Eigen::Index k = 0; k < traj.x.rows(); ++k)
      saturated += !single.command(traj.t[k], traj.x.row(k).transpose()).allocation.feasible();
    saturating_drones += saturated > 100;
  }
  CHECK(saturating_drones >= n / 2);
}

TEST_CASE("in-loop linear feedback under rotor saturation equals LqrController", "[batch]") {
  Params<double> p;
  p.omega_max = 700.0;
  const NewtonEuler<double> model(p);
  Eigen::VectorXd q(12);
  q << 10, 10, 10, 1, 1, 1, 10, 10, 10, 1, 1, 1;
  const Eigen::MatrixXd Q = q.asDiagonal(), R = 1e-4 * Eigen::MatrixXd::Identity(4, 4);
  auto ctrl = quadcopter::design_hover_lqr(model, Q, R, quadcopter::InputKind::rotor_speeds,
                                           Eigen::Vector3d(0.5, -0.5, 1.0), 0.3);
  const int n = 5, steps = 3000;
  Batch<double> b(n, 5, 0.3);
  for (int i = 0; i < n; ++i) b.params[i] = p;
  const qb::LinearFeedback<double> fb = qb::LinearFeedback<double>::from(ctrl);
  qb::RolloutProblem<double> pb = b.problem();
  pb.drive = fb;  // no feedforward: hover, which is LqrController's reference input here
  qb::RolloutOptions opt;
  opt.steps = steps;
  std::vector<double> xf(12 * n);
  REQUIRE(qb::rollout<double>(pb, opt, xf.data()).ok());
  int saturated = 0;
  for (int i = 0; i < n; ++i) {
    const RotorSpeeds<double> w0 = ctrl(0.0, b.state(i));
    saturated += (w0.array() == 0.0).any() || (w0.array() == p.omega_max).any();
    const StateVector<double> x = simulate_final(p, b.state(i), ctrl, steps, opt.dt);
    INFO("drone " << i);
    CHECK(rel_diff<double>(Eigen::Map<const StateVector<double>>(&xf[12 * i]), x) <= 1e-9);
  }
  CHECK(saturated > 0);  // the comparison covers clipped commands
}

TEST_CASE("simulate from several threads at once equals serial runs (one shared const model)", "[batch][threads]") {
  // The model is const and stateless, so one instance serves every thread; each run owns its
  // controller (a controller with memory is the run's state). Under ThreadSanitizer (make sanitize)
  // this is the concurrent-simulate check of issue 17.
  const Params<double> p;
  const NewtonEuler<double> model(p);
  const quadcopter::Schedule<double> sched = quadcopter::luukkonen_open_loop_schedule(p);
  constexpr int kThreads = 4;
  auto run = [&](int i, quadcopter::Method method) {
    quadcopter::SimulateOptions opt;
    opt.t_final = 1.0;
    opt.dt = 1e-3;
    opt.method = method;
    StateVector<double> x0 = StateVector<double>::Zero();
    x0[quadcopter::idx::z] = 1.0 + 0.1 * i;
    x0[quadcopter::idx::phi] = 0.05 * i;
    quadcopter::PdController pd(p);
    const auto a = quadcopter::simulate(model, x0, pd, opt);            // a controller per run
    const auto b = quadcopter::simulate(model, x0, sched, opt);         // the shared const schedule
    return std::make_pair(a.x, b.x);
  };
  for (const auto method : {quadcopter::Method::rk4, quadcopter::Method::rk45}) {
    std::vector<decltype(run(0, method))> serial, parallel(kThreads);
    for (int i = 0; i < kThreads; ++i) serial.push_back(run(i, method));
    std::vector<std::thread> pool;
    for (int i = 0; i < kThreads; ++i) pool.emplace_back([&, i] { parallel[static_cast<std::size_t>(i)] = run(i, method); });
    for (auto& t : pool) t.join();
    for (int i = 0; i < kThreads; ++i) {
      CHECK(parallel[static_cast<std::size_t>(i)].first == serial[static_cast<std::size_t>(i)].first);
      CHECK(parallel[static_cast<std::size_t>(i)].second == serial[static_cast<std::size_t>(i)].second);
    }
  }
}

// ---- NewtonEulerQuaternion on the lanes: the same rollout machinery, 13 states, no singularity ----

TEST_CASE("quaternion batch equals simulate() drone by drone (double 1e-14, float 1e-5)", "[batch][quaternion]") {
  // Not bit-identical in double: the projection's |q|^2 (Eigen squaredNorm) sums the four squares
  // in another order for double, (qw^2 + qy^2) + (qx^2 + qz^2) in SSE2 packets, than for Lanes
  // (Eigen's scalar redux); the right-hand side and the RK4 stages are the same operations in the
  // same order. Measured: 9.5e-16 (rk4) and 8.7e-16 (euler) relative after 512 steps.
  for (const qb::Step method : {qb::Step::rk4, qb::Step::euler}) {
    const QuaternionVsSimulate d = quaternion_against_simulate<double>(method);
    const QuaternionVsSimulate f = quaternion_against_simulate<float>(method);
    std::printf("quaternion batch vs simulate(), %s: double max rel %.3g (%d of 37 bit-identical), float %.3g\n",
                method == qb::Step::rk4 ? "rk4" : "euler", d.worst, d.identical, f.worst);
    CHECK(d.worst <= 1e-14);
    CHECK(f.worst <= 1e-5);
  }
}

TEST_CASE("quaternion batch equals the NewtonEuler batch away from the singularity (RK4, 1e-11)", "[batch][quaternion]") {
  // The same motion in two attitude coordinates: RK4 truncation errors differ, O(h^4) each
  // (measured 2.2e-13 relative after 1 s at 1 ms).
  const int n = 37, steps = 1000;
  const Batch<double> b(n, 17);
  const std::vector<double> q0 = quaternion_x0(b);
  qb::RolloutOptions opt;
  opt.steps = steps;
  opt.dt = 1e-3;
  std::vector<double> xe(12 * n), xq(13 * n);
  REQUIRE(qb::rollout<double>(b.problem(), opt, xe.data()).ok());
  qb::RolloutProblem<double> pb = b.problem();
  pb.x0 = q0.data();
  REQUIRE(qb::rollout<NewtonEulerQuaternion>(pb, opt, xq.data()).ok());
  double worst = 0, max_theta = 0;
  for (int i = 0; i < n; ++i) {
    const StateVector<double> e = Eigen::Map<const StateVector<double>>(&xe[12 * i]);
    max_theta = std::max(max_theta, std::abs(e[quadcopter::idx::theta]));
    QState<double> conv = quadcopter::euler_to_quaternion_state(e);
    const QState<double> q = Eigen::Map<const QState<double>>(&xq[13 * i]);
    if (conv.segment<4>(6).dot(q.segment<4>(6)) < 0) conv.segment<4>(6) *= -1.0;  // q and -q: one attitude
    worst = std::max(worst, rel_diff13<double>(q, conv));
  }
  std::printf("quaternion vs NewtonEuler batch, 1 s RK4 at 1 ms: max rel %.3g (max |theta| %.2f rad)\n", worst, max_theta);
  CHECK(max_theta < 1.2);  // away from the singularity
  CHECK(worst <= 1e-11);
}

TEST_CASE("a flip through theta = 90 deg: the quaternion batch flies it, the Euler batch reports singular", "[batch][quaternion]") {
  // Level, at rest, every rotor at the drone's hover speed, pitch rate 2 pi rad/s: no torque, so
  // the rate stays exact and q(t) = (cos(pi t), 0, sin(pi t), 0), one back flip in 1 s.
  const int n = 8, steps = 1000;
  Batch<double> b(n, 31);
  std::vector<double> q0(13 * n, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 12; ++j) b.x0[12 * i + j] = 0.0;
    b.x0[12 * i + quadcopter::idx::q] = 2 * M_PI;
    for (int j = 0; j < 4; ++j) b.omega[4 * i + j] = quadcopter::hover_speed(b.params[i]);
    q0[13 * i + quadcopter::qidx::qw] = 1.0;
    q0[13 * i + quadcopter::qidx::q] = 2 * M_PI;
  }
  qb::RolloutOptions opt;
  opt.steps = steps;
  opt.dt = 1e-3;
  opt.record_every = 250;
  std::vector<double> xe(12 * n), xq(13 * n), rec(5 * 13 * n);
  const qb::RolloutReport euler = qb::rollout<double>(b.problem(), opt, xe.data(), std::vector<double>(5 * 12 * n).data());
  CHECK(euler.failed() == n);
  for (int i = 0; i < n; ++i) {
    CHECK(euler.status[i] == qb::DroneStatus::singular);
    CHECK(std::abs(euler.fail_step[i] - 250) <= 1);  // theta = pi/2 at t = 0.25 s
  }
  qb::RolloutProblem<double> pb = b.problem();
  pb.x0 = q0.data();
  const qb::RolloutReport quat = qb::rollout<NewtonEulerQuaternion>(pb, opt, xq.data(), rec.data());
  REQUIRE(quat.ok());
  double worst = 0;
  for (int r = 0; r < 5; ++r)
    for (int i = 0; i < n; ++i) {
      const double t = r * 0.25;
      const QState<double> x = Eigen::Map<const QState<double>>(&rec[(r * n + i) * 13]);
      worst = std::max({worst, std::abs(x[quadcopter::qidx::qw] - std::cos(M_PI * t)), std::abs(x[quadcopter::qidx::qx]),
                        std::abs(x[quadcopter::qidx::qy] - std::sin(M_PI * t)), std::abs(x[quadcopter::qidx::qz])});
      CHECK(x[quadcopter::qidx::q] == 2 * M_PI);
    }
  std::printf("quaternion flip: max |q - (cos pi t, 0, sin pi t, 0)| = %.3g at t = 0, 0.25, ..., 1 s\n", worst);
  CHECK(worst <= 1e-10);
}

TEST_CASE("quaternion batch keeps |q| = 1 to rounding over 10^4 steps", "[batch][quaternion]") {
  // A tumble on every axis with unequal rotors: the projection after every step holds |q| within
  // a few ULP of 1 (double: 1e-15; float: 1e-6).
  const int n = 37, steps = 10000;
  auto run = [&](auto zero) {
    using T = decltype(zero);
    Batch<T> b(n, 41);
    for (int i = 0; i < n; ++i) {
      for (int j = 9; j < 12; ++j) b.x0[12 * i + j] = T(10) * b.x0[12 * i + j];  // up to 3 rad/s
      for (int j = 0; j < 4; ++j) b.omega[4 * i + j] *= T(1 + 0.02 * ((i + j) % 3 - 1));
    }
    const std::vector<T> q0 = quaternion_x0(b);
    qb::RolloutProblem<T> pb = b.problem();
    pb.x0 = q0.data();
    qb::RolloutOptions opt;
    opt.steps = steps;
    opt.record_every = 100;
    std::vector<T> xf(13 * n), rec(static_cast<std::size_t>(qb::recorded_count(steps, 100)) * 13 * n);
    REQUIRE(qb::rollout<NewtonEulerQuaternion>(pb, opt, xf.data(), rec.data()).ok());
    double worst = 0, moved = 0;
    for (std::size_t r = 0; r < rec.size() / 13; ++r) {
      const Eigen::Map<const QState<T>> x(&rec[13 * r]);
      worst = std::max(worst, std::abs(static_cast<double>(x.template segment<4>(6).template cast<double>().norm()) - 1.0));
    }
    for (int i = 0; i < n; ++i)
      moved = std::max(moved, static_cast<double>((Eigen::Map<const QState<T>>(&xf[13 * i]).template segment<4>(6) -
                                                   Eigen::Map<const QState<T>>(&q0[13 * i]).template segment<4>(6))
                                                      .norm()));
    CHECK(moved > 0.5);  // the drones did tumble
    return worst;
  };
  const double d = run(0.0), f = run(0.0f);
  std::printf("quaternion batch, 10^4 steps: max | |q| - 1 | double %.3g, float %.3g\n", d, f);
  CHECK(d <= 1e-15);
  CHECK(f <= 1e-6);
}

TEST_CASE("quaternion batch: bad x0 and the Euler-state feedback laws are refused, naming the drone", "[batch][quaternion]") {
  const Batch<double> b(6, 4);
  std::vector<double> q0 = quaternion_x0(b), xf(13 * 6);
  qb::RolloutProblem<double> pb = b.problem();
  pb.x0 = q0.data();
  qb::RolloutOptions opt;
  opt.steps = 10;
  auto throws_with = [&](const qb::RolloutProblem<double>& p, const char* what) {
    INFO(what);
    CHECK_THROWS_WITH(qb::rollout<NewtonEulerQuaternion>(p, opt, xf.data()), Catch::Contains(what));
  };
  for (int j = 6; j < 10; ++j) q0[13 * 3 + j] *= 1.1;
  throws_with(pb, "x0[3] (drone 3): the attitude quaternion");
  for (int j = 6; j < 10; ++j) q0[13 * 3 + j] = 0.0;
  throws_with(pb, "(no attitude)");
  q0[13 * 3 + 6] = 1.0 + 5e-7;  // within kNormTolerance = 1e-6: accepted (projected at the first step)
  CHECK(qb::rollout<NewtonEulerQuaternion>(pb, opt, xf.data()).ok());
  q0[13 * 2 + 8] = std::numeric_limits<double>::quiet_NaN();
  throws_with(pb, "x0[2, 8] = nan must be finite");
  q0 = quaternion_x0(b);
  qb::LinearFeedback<double> fb;
  qb::RolloutProblem<double> pf = pb;
  pf.drive = fb;
  throws_with(pf, "take the 12-component Euler-angle state");
  const quadcopter::PdController pdc{Params<double>{}};
  pf.drive = pdc;
  throws_with(pf, "this model's state has 13 components");
}

TEST_CASE("quaternion batch: a failed drone in lane 0 leaves its neighbours' projection alone", "[batch][quaternion]") {
  // normalize_state's guard reads lane 0 (value_of); the batch makes a finite lane stand in for a
  // failed one, so drones 1..7 are bit-identical to a batch without drone 0 (other lanes: lane
  // positions never matter).
  const int n = 8, steps = 200;
  const Batch<double> b(n, 23);
  std::vector<double> q0 = quaternion_x0(b);
  for (int j = 10; j < 13; ++j) q0[j] = 1e300;  // drone 0: its rates overflow in the first step
  qb::RolloutProblem<double> pb = b.problem();
  pb.x0 = q0.data();
  qb::RolloutOptions opt;
  opt.steps = steps;
  opt.block_steps = 50;
  std::vector<double> xf(13 * n), rest(13 * (n - 1));
  const qb::RolloutReport rep = qb::rollout<NewtonEulerQuaternion>(pb, opt, xf.data());
  CHECK(rep.failed() == 1);
  CHECK(rep.status[0] == qb::DroneStatus::non_finite);
  CHECK(rep.fail_step[0] == 50);  // detected at the end of the first block
  qb::RolloutProblem<double> pr = pb;
  pr.n = n - 1;
  pr.x0 = q0.data() + 13;
  pr.drive = qb::ConstantSpeeds<double>{b.omega.data() + 4};
  pr.params = b.params.data() + 1;
  pr.n_params = n - 1;
  REQUIRE(qb::rollout<NewtonEulerQuaternion>(pr, opt, rest.data()).ok());
  CHECK(std::memcmp(xf.data() + 13, rest.data(), rest.size() * sizeof(double)) == 0);
}

TEST_CASE("in-loop body-rate loop (CTBR) equals rate_rotor_speeds on the double engine (both models)", "[batch][rate]") {
  // Per-drone params (mass, a product of inertia, a rotor limit), 4 threads, blocks of 7 steps: the
  // lanes run the templated law of control/rate.hpp with each drone's own Params.
  using quadcopter::NewtonEulerQuaternion;
  using quadcopter::Vector3;
  const int n = 37, steps = 300;
  const double dt = 1e-3;
  std::vector<Params<double>> ps(n);
  std::vector<double> x0(13 * n), x12(12 * n), cmd(4 * n), xf(13 * n), xf12(12 * n);
  for (int i = 0; i < n; ++i) {
    ps[i].m = 0.4 + 0.005 * i;
    ps[i].Ixy = 1e-4 * (i % 3);
    ps[i].omega_max = 1000.0;
    QState<double> x = NewtonEulerQuaternion<double>(ps[i]).hover_state();
    x[2] = 1.0, x[10] = 0.1 * (i % 5), x[12] = -0.2;
    for (int j = 0; j < 13; ++j) x0[13 * i + j] = x[j];
    const StateVector<double> e = quadcopter::quaternion_to_euler_state(x);
    for (int j = 0; j < 12; ++j) x12[12 * i + j] = e[j];
    cmd[4 * i] = ps[i].m * 9.81 * (1.0 + 0.01 * i);  // thrust [N], then p q r [rad/s]
    cmd[4 * i + 1] = 0.5, cmd[4 * i + 2] = -0.3 * (i % 2), cmd[4 * i + 3] = 1.0;
  }
  qb::RateLoop<double> rate;
  rate.command = cmd.data();
  qb::RolloutProblem<double> pb;
  pb.n = n, pb.x0 = x0.data(), pb.params = ps.data(), pb.n_params = n, pb.drive = rate;
  qb::RolloutOptions opt;
  opt.dt = dt, opt.steps = steps, opt.threads = 4, opt.block_steps = 7;
  REQUIRE(qb::rollout<NewtonEulerQuaternion, double>(pb, opt, xf.data()).ok());
  pb.x0 = x12.data();
  REQUIRE(qb::rollout<NewtonEuler, double>(pb, opt, xf12.data()).ok());
  double worst = 0.0, worst12 = 0.0;
  for (int i = 0; i < n; ++i) {
    const NewtonEulerQuaternion<double> mq(ps[i]);
    const NewtonEuler<double> me(ps[i]);
    QState<double> x = Eigen::Map<const QState<double>>(&x0[13 * i]);
    StateVector<double> y = Eigen::Map<const StateVector<double>>(&x12[12 * i]);
    const Vector3<double> w_cmd(cmd[4 * i + 1], cmd[4 * i + 2], cmd[4 * i + 3]);
    for (int s = 0; s < steps; ++s) {
      x = quadcopter::rk4_step(mq, x, quadcopter::rate_rotor_speeds(ps[i], quadcopter::RateGains{}, cmd[4 * i], w_cmd,
                                                                    Vector3<double>(x.tail<3>())), dt);
      mq.normalize_state(x);
      y = quadcopter::rk4_step(me, y, quadcopter::rate_rotor_speeds(ps[i], quadcopter::RateGains{}, cmd[4 * i], w_cmd,
                                                                    Vector3<double>(y.tail<3>())), dt);
    }
    worst = std::max(worst, rel_diff13<double>(Eigen::Map<const QState<double>>(&xf[13 * i]), x));
    worst12 = std::max(worst12, rel_diff<double>(Eigen::Map<const StateVector<double>>(&xf12[12 * i]), y));
  }
  // Standalone run of this comparison (quaternion model): 2.2e-16 (the projection's sum order, above).
  CHECK(worst <= 1e-14);
  CHECK(worst12 <= 1e-14);
}

namespace {

/// N environments' arrays for batch::env_step (batch/env.hpp), every one at rest, level, at `home`.
template <class T>
struct EnvFixture {
  static constexpr int kTerms = 2;
  int n;
  std::vector<T> x;
  std::vector<double> table, center, amp, freq, phase, actions, reward, pos_err;
  std::vector<std::int64_t> steps;
  std::vector<float> obs, high;
  std::vector<std::uint8_t> hold, terminated, truncated, crashed, out, diverged;
  qb::EnvSpec spec;
  explicit EnvFixture(int n_envs, bool per_drone = true)
      : n(n_envs), x(13 * n, T(0)), table((per_drone ? n : 1) * quadcopter::kParamCount), center(3 * n, 0.0),
        amp(3 * kTerms * n, 0.0), freq(3 * kTerms * n, 0.0), phase(3 * kTerms * n, 0.0), actions(4 * n, 0.0),
        reward(n), pos_err(n), steps(n, 0), hold(n, 0), terminated(n), truncated(n), crashed(n), out(n), diverged(n) {
    for (int i = 0; i < n; ++i) x[13 * i + 2] = T(1), x[13 * i + 6] = T(1), center[3 * i + 2] = 1.0;
    for (int i = 0; i < (per_drone ? n : 1); ++i) set_params(i, drone(i));
    spec.terms = kTerms;
    spec.threads = 2;
    set_obs_size();
  }
  static Params<double> drone(int i) {
    Params<double> p;
    p.m = 0.45 + 0.01 * i;  // a different drone in every lane
    p.omega_max = 1000.0;
    return p;
  }
  void set_params(int i, const Params<double>& p) {
    std::size_t j = 0;
    quadcopter::for_each_param([&](const quadcopter::ParamInfo&, const double& v) { table[kParamCount() * i + j++] = v; }, p);
  }
  static std::size_t kParamCount() { return quadcopter::kParamCount; }
  void set_obs_size() {
    obs.assign(static_cast<std::size_t>(spec.obs_size()) * n, 0.0f);
    high.assign(spec.obs_size(), 1000.0f);
    spec.obs_high = high.data();
  }
  void step(bool with_hold = false) {
    qb::EnvArrays<T> env;
    env.n = n, env.x = x.data(), env.params = table.data(), env.n_params = static_cast<std::int64_t>(table.size() / kParamCount());
    env.steps = steps.data(), env.center = center.data(), env.amp = amp.data(), env.freq = freq.data(), env.phase = phase.data();
    const qb::EnvOutputs o{obs.data(), reward.data(), pos_err.data(), terminated.data(), truncated.data(),
                           crashed.data(), out.data(), diverged.data()};
    qb::env_step<T>(spec, env, actions.data(), with_hold ? hold.data() : nullptr, o);
  }
};

/// env_step's physics against batch::rollout of the same drones and inputs: bit for bit.
template <class T>
void check_env_physics(bool ctbr) {
  const int n = 11;  // not a multiple of any lane width: a padded chunk
  EnvFixture<T> f(n);
  f.spec.ctbr = ctbr;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double& a : f.actions) a = u(rng);
  for (int i = 0; i < n; ++i) f.x[13 * i + 10] = T(0.3 * u(rng)), f.x[13 * i + 3] = T(u(rng));
  const std::vector<T> x0 = f.x;
  f.step();
  std::vector<Params<double>> ps(n);
  std::vector<T> omega(4 * n), cmd(4 * n), xr(13 * n);
  for (int i = 0; i < n; ++i) {
    ps[i] = EnvFixture<T>::drone(i);
    const double* a = &f.actions[4 * i];
    for (int j = 0; j < 4; ++j) omega[4 * i + j] = static_cast<T>(0.5 * (a[j] + 1.0) * ps[i].omega_max);
    cmd[4 * i] = static_cast<T>(0.5 * (a[0] + 1.0) * 4.0 * ps[i].k * ps[i].omega_max * ps[i].omega_max);
    for (int j = 0; j < 3; ++j) cmd[4 * i + 1 + j] = static_cast<T>(a[1 + j] * f.spec.max_rates[j]);
  }
  qb::RateLoop<T> rate;
  rate.command = cmd.data();
  qb::RolloutProblem<T> pb;
  pb.n = n, pb.x0 = x0.data(), pb.params = ps.data(), pb.n_params = n;
  if (ctbr)
    pb.drive = rate;
  else
    pb.drive = qb::ConstantSpeeds<T>{omega.data()};
  qb::RolloutOptions opt;
  opt.dt = f.spec.dt, opt.steps = f.spec.physics_per_action, opt.threads = 1;
  REQUIRE(qb::rollout<quadcopter::NewtonEulerQuaternion, T>(pb, opt, xr.data()).ok());
  for (int k = 0; k < 13 * n; ++k) {
    INFO("entry " << k);
    CHECK(f.x[k] == xr[k]);
  }
  for (int i = 0; i < n; ++i) CHECK(f.steps[i] == 1);
}

}  // namespace

TEST_CASE("env_step flies exactly batch::rollout's physics (rotor speeds and CTBR, float and double)", "[batch][env]") {
  check_env_physics<double>(false);
  check_env_physics<double>(true);
  check_env_physics<float>(false);
  check_env_physics<float>(true);
}

TEST_CASE("env_step's episode logic: observation, reward, crash, bounds, time limit, hold, divergence", "[batch][env]") {
  EnvFixture<double> f(6);
  const double hover_a = 2.0 * quadcopter::hover_speed(EnvFixture<double>::drone(0)) / 1000.0 - 1.0;
  for (int j = 0; j < 4; ++j) f.actions[j] = hover_a;  // env 0: hovers at its reference
  f.x[13 * 1 + 2] = -0.01;                             // env 1: below the floor: a crash
  f.x[13 * 2 + 0] = 3.5;                               // env 2: outside the box in x
  f.steps[3] = f.spec.max_steps - 1;                   // env 3: its last action
  f.hold[4] = 1;                                       // env 4: just reset, not stepped
  f.x[13 * 4 + 1] = 0.25, f.x[13 * 4 + 11] = 0.5;
  Params<double> wild = EnvFixture<double>::drone(5);
  wild.omega_max = 1e200;  // env 5: k omega^2 overflows: a non-finite state
  f.set_params(5, wild);
  for (int j = 0; j < 4; ++j) f.actions[4 * 5 + j] = 1.0;
  // env 0 tracks a moving reference: p_ref = center + 0.5 sin(2 t + 0.3) in x
  f.amp[0] = 0.5, f.freq[0] = 2.0, f.phase[0] = 0.3;
  const std::vector<double> x_before = f.x;
  f.step(true);

  const qb::EnvSpec& s = f.spec;
  // Env 0: reference at t = 1 / control_hz, observation = state and reference errors, the reward's terms.
  const double t = 1.0 / s.control_hz, px = 0.5 * std::sin(2.0 * t + 0.3), vx = 0.5 * 2.0 * std::cos(2.0 * t + 0.3);
  const double* x0 = &f.x[0];
  const float* o = &f.obs[0];
  for (int j = 0; j < 13; ++j) CHECK(o[j] == static_cast<float>(x0[j]));
  CHECK(o[13] == static_cast<float>(px - x0[0]));
  CHECK(o[16] == static_cast<float>(vx - x0[3]));
  const double e_p = std::sqrt(std::pow(px - x0[0], 2) + std::pow(x0[1], 2) + std::pow(1.0 - x0[2], 2));
  const double e_v = std::sqrt(std::pow(vx - x0[3], 2) + x0[4] * x0[4] + x0[5] * x0[5]);
  const double w = std::sqrt(x0[10] * x0[10] + x0[11] * x0[11] + x0[12] * x0[12]);
  CHECK(f.pos_err[0] == Approx(e_p).epsilon(1e-15));
  CHECK(f.reward[0] == Approx(std::exp(-e_p / s.position_scale) - s.velocity_weight * e_v - s.rate_weight * w).epsilon(1e-14));
  CHECK(std::abs(x0[2] - 1.0) < 1e-4);  // hover: the rotors at the hover speed
  CHECK((!f.terminated[0] && !f.truncated[0] && f.steps[0] == 1));
  // Env 1: a crash; env 2: out of bounds (and not a crash); both end with the penalty.
  CHECK((f.crashed[1] && !f.out[1] && f.terminated[1] && f.reward[1] == -s.crash_penalty));
  CHECK((!f.crashed[2] && f.out[2] && f.terminated[2] && f.reward[2] == -s.crash_penalty));
  // Env 3: the time limit truncates, it does not terminate.
  CHECK((f.truncated[3] && !f.terminated[3] && f.steps[3] == s.max_steps));
  // Env 4: held: the same state and counter, its reset observation, reward 0 and no flags.
  for (int j = 0; j < 13; ++j) CHECK(f.x[13 * 4 + j] == x_before[13 * 4 + j]);
  CHECK((f.steps[4] == 0 && f.reward[4] == 0.0 && !f.terminated[4] && !f.truncated[4]));
  CHECK(f.obs[19 * 4 + 1] == 0.25f);
  CHECK(f.pos_err[4] == Approx(0.25));
  // Env 5: diverged: the state keeps its pre-action value, the episode ends.
  for (int j = 0; j < 13; ++j) CHECK(f.x[13 * 5 + j] == x_before[13 * 5 + j]);
  CHECK((f.diverged[5] && f.terminated[5] && f.reward[5] == -s.crash_penalty));

  SECTION("the rotation matrix observation and the clipping to the bounds") {
    EnvFixture<double> g(1);
    g.spec.matrix = true;
    g.set_obs_size();
    const double c = std::cos(0.2), sn = std::sin(0.2);  // 0.4 rad of yaw
    g.x[6] = c, g.x[9] = sn;
    g.x[0] = 50.0;
    g.high[0] = 10.0f;
    g.hold[0] = 1;
    g.step(true);
    const Eigen::Matrix3d R = quadcopter::quaternion_rotation_WB(Eigen::Vector4d(c, 0, 0, sn));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) CHECK(g.obs[6 + 3 * a + b] == static_cast<float>(R(a, b)));
    CHECK(g.obs[0] == 10.0f);                           // clipped
    CHECK(g.obs[6 + 9 + 3] == static_cast<float>(-50.0));  // e_p x within its bound of 1000
  }
}

TEST_CASE("env_step writes the observation in env_observation_layout's order, clipped to its bounds", "[batch][env]") {
  for (const bool matrix : {false, true}) {
    EnvFixture<double> f(1);
    f.spec.matrix = matrix;
    int offset = 0;
    std::vector<float> bounds;
    for (const qb::ObsSegment& g : qb::env_observation_layout(matrix)) {
      for (int j = 0; j < g.size; ++j) bounds.push_back(static_cast<float>(g.bound));
      offset += g.size;
    }
    REQUIRE(offset == f.spec.obs_size());
    REQUIRE(offset == (matrix ? 24 : 19));
    f.set_obs_size();
    f.spec.obs_high = bounds.data();
    // Far outside the arena and spinning: position, body rates and the errors reach their bounds.
    f.x[0] = 1e4, f.x[1] = -1e4, f.x[2] = 1e4, f.x[10] = 1e5;
    f.hold[0] = 1;
    f.step(true);
    const int a = matrix ? 9 : 4;
    CHECK(f.obs[0] == 100.0f);
    CHECK(f.obs[1] == -100.0f);
    CHECK(f.obs[6 + a] == 1000.0f);  // p
    CHECK(f.obs[9 + a] == -200.0f);  // the position error in x: reference - position
    CHECK(f.obs[10 + a] == 200.0f);
  }
}

TEST_CASE("env_step: every lane gives the same result for any thread count, no allocation on one thread", "[batch][env][alloc]") {
  EnvFixture<float> a(21), b(21);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double& v : a.actions) v = u(rng);
  b.actions = a.actions;
  a.spec.threads = 1, b.spec.threads = 3;
  const long before = qct_allocation_count();
  for (int k = 0; k < 5; ++k) a.step();
  CHECK(qct_allocation_count() == before);
  for (int k = 0; k < 5; ++k) b.step();
  CHECK(a.x == b.x);
  CHECK(a.obs == b.obs);
  CHECK(a.reward == b.reward);
  qb::EnvArrays<float> bad;
  CHECK_THROWS_AS(qb::env_step<float>(a.spec, bad, a.actions.data(), nullptr, qb::EnvOutputs{}), std::invalid_argument);
  const std::vector<double> table(quadcopter::kParamCount, -1.0);
  CHECK_THROWS_WITH(qb::validate_env_params(table.data(), 1), Catch::Contains("parameters of environment 0"));
  // Izz = Ixx + Iyy: valid in double, not once rounded to float (these two, found by search); the
  // float kernel reports it as an error after its threads instead of ending the process.
  Params<double> plate = EnvFixture<float>::drone(0);
  plate.Ixx = 0.00521327155153436, plate.Iyy = 0.005458993121967997, plate.Izz = plate.Ixx + plate.Iyy;
  a.set_params(0, plate);
  CHECK_NOTHROW(qb::validate_env_params(a.table.data(), 1));
  CHECK_THROWS_WITH(qb::validate_env_params(a.table.data(), 1, true), Catch::Contains("in float32 physics"));
  CHECK_THROWS_WITH(a.step(), Catch::Contains("not valid in this precision"));
}

// Time-varying wind in the batch (RolloutProblem::wind): each lane flies WithWind's law.
namespace {
using quadcopter::WithWind;

/// One Dryden realisation per drone, seed seed0 + i (a 16 s period: small grids, longer than the runs).
std::vector<quadcopter::wind::Sum> dryden_winds(int n, std::uint64_t seed0) {
  std::vector<quadcopter::wind::Sum> winds;
  for (int i = 0; i < n; ++i) {
    quadcopter::wind::Dryden::Spec spec;
    spec.sigma = Eigen::Vector3d(2.0, 1.5, 0.8);
    spec.airspeed = 3.0;
    spec.seed = seed0 + static_cast<std::uint64_t>(i);
    spec.period = 16.0;
    spec.dt = 0.005;
    winds.emplace_back(std::vector<quadcopter::wind::Sum::Part>{quadcopter::wind::Dryden(spec)});
  }
  return winds;
}

/// The batch's final states (Model, T) with the winds given (n_wind winds), threads, t0.
template <template <class> class Model, class T>
std::vector<T> windy_rollout(qb::RolloutProblem<T> pb, const std::vector<quadcopter::wind::Sum>& winds, int steps,
                             double dt, int threads = 2, double t0 = 0.0) {
  pb.wind = winds.empty() ? nullptr : winds.data();
  pb.n_wind = winds.empty() ? 1 : static_cast<std::int64_t>(winds.size());
  qb::RolloutOptions opt;
  opt.steps = steps;
  opt.dt = dt;
  opt.threads = threads;
  opt.t0 = t0;
  std::vector<T> xf(static_cast<std::size_t>(Model<double>::kStates * pb.n));
  const qb::RolloutReport rep = qb::rollout<Model>(pb, opt, xf.data());
  REQUIRE(rep.ok());
  return xf;
}

/// Every drone of a per-drone-wind batch against the same drone alone, WithWind<Model<T>> stepped
/// with rk4_step(model, s dt, ...) (and normalize_state): the worst relative difference, and the
/// smallest change the wind made to a drone's final state.
template <template <class> class Model, class T>
std::pair<double, double> windy_against_single(const Batch<T>& b, const std::vector<T>& x0, int steps, double dt) {
  constexpr int kN = Model<double>::kStates;
  using State = typename Model<T>::State;
  qb::RolloutProblem<T> pb = b.problem();
  pb.x0 = x0.data();
  const std::vector<quadcopter::wind::Sum> winds = dryden_winds(b.n, 100);
  const std::vector<T> xf = windy_rollout<Model, T>(pb, winds, steps, dt);
  CHECK(windy_rollout<Model, T>(pb, winds, steps, dt, 1) == xf);  // any thread count: the same bits
  const std::vector<T> calm = windy_rollout<Model, T>(pb, {}, steps, dt);
  double worst = 0, least_effect = 1e300;
  for (int i = 0; i < b.n; ++i) {
    const WithWind<Model<T>> model(Model<T>(b.params[i].template cast<T>()), winds[static_cast<std::size_t>(i)]);
    State x = Eigen::Map<const State>(&x0[kN * i]);
    for (int s = 0; s < steps; ++s) {
      x = quadcopter::rk4_step(model, static_cast<double>(s) * dt, x, b.input(i), T(dt));
      if constexpr (quadcopter::has_normalize_state_v<Model<T>>) model.normalize_state(x);
    }
    const State xb = Eigen::Map<const State>(&xf[kN * i]);
    worst = std::max(worst, static_cast<double>((xb - x).template lpNorm<Eigen::Infinity>() /
                                                std::max(T(1), x.template lpNorm<Eigen::Infinity>())));
    least_effect = std::min(least_effect, static_cast<double>((xb - Eigen::Map<const State>(&calm[kN * i]))
                                                                  .template lpNorm<Eigen::Infinity>()));
  }
  return {worst, least_effect};
}
}  // namespace

TEST_CASE("per-drone winds: each drone of the batch flies its own wind as it flies alone", "[batch][wind]") {
  // Dryden per drone (seed 100 + i), per-drone Params with drag; 37 drones: the last chunk partly padding.
  const int n = 37, steps = 400;
  const double dt = 1.0 / 1024;
  SECTION("NewtonEuler, double") {
    const Batch<double> b(n, 3);
    const auto [worst, effect] = windy_against_single<NewtonEuler, double>(b, b.x0, steps, dt);
    INFO("worst " << worst << ", least effect of the wind " << effect);
    CHECK(worst <= 1e-12);
    CHECK(effect > 1e-3);  // the wind moved every drone
  }
  SECTION("NewtonEuler, float") {
    const Batch<float> b(n, 3);
    const auto [worst, effect] = windy_against_single<NewtonEuler, float>(b, b.x0, steps, dt);
    INFO("worst " << worst << ", least effect of the wind " << effect);
    CHECK(worst <= 1e-5);
    CHECK(effect > 1e-3);
  }
  SECTION("NewtonEulerQuaternion, double") {
    const Batch<double> b(n, 3);
    const auto [worst, effect] = windy_against_single<NewtonEulerQuaternion, double>(b, quaternion_x0(b), steps, dt);
    INFO("worst " << worst << ", least effect of the wind " << effect);
    CHECK(worst <= 1e-12);
    CHECK(effect > 1e-3);
  }
}

TEST_CASE("batch winds: a shared wind, seeds, the clock t0 and bad arguments", "[batch][wind]") {
  const int n = 11, steps = 256;
  const double dt = 1.0 / 1024;  // exact in binary: t0 + s dt is exact
  const Batch<double> b(n, 8);
  const qb::RolloutProblem<double> pb = b.problem();
  const std::vector<quadcopter::wind::Sum> winds = dryden_winds(n, 7);
  SECTION("one shared wind is the same wind given to every drone") {
    const std::vector<quadcopter::wind::Sum> shared(1, winds[3]), each(n, winds[3]);
    CHECK(windy_rollout<NewtonEuler, double>(pb, shared, steps, dt) == windy_rollout<NewtonEuler, double>(pb, each, steps, dt));
  }
  SECTION("the same seeds give the same run, other seeds another") {
    const std::vector<double> a = windy_rollout<NewtonEuler, double>(pb, winds, steps, dt);
    CHECK(windy_rollout<NewtonEuler, double>(pb, dryden_winds(n, 7), steps, dt) == a);
    const std::vector<double> c = windy_rollout<NewtonEuler, double>(pb, dryden_winds(n, 8), steps, dt);
    for (int i = 0; i < n; ++i)  // drone i now flies seed 8 + i, not 7 + i
      CHECK((Eigen::Map<const StateVector<double>>(&a[12 * i]) - Eigen::Map<const StateVector<double>>(&c[12 * i]))
                .lpNorm<Eigen::Infinity>() > 1e-4);
  }
  SECTION("a run split at step 128 with t0 = 128 dt is the whole run") {
    const std::vector<double> whole = windy_rollout<NewtonEuler, double>(pb, winds, steps, dt);
    const std::vector<double> first = windy_rollout<NewtonEuler, double>(pb, winds, steps / 2, dt);
    qb::RolloutProblem<double> rest = pb;
    rest.x0 = first.data();
    CHECK(windy_rollout<NewtonEuler, double>(rest, winds, steps / 2, dt, 2, (steps / 2) * dt) == whole);
    // The clock matters: the second half from t0 = 0 flies other gusts.
    CHECK(windy_rollout<NewtonEuler, double>(rest, winds, steps / 2, dt) != whole);
  }
  SECTION("bad arguments") {
    qb::RolloutProblem<double> bad = pb;
    bad.wind = winds.data();
    bad.n_wind = 2;
    qb::RolloutOptions opt;
    opt.steps = 1;
    std::vector<double> xf(12 * n);
    CHECK_THROWS_WITH(qb::rollout<double>(bad, opt, xf.data()), Catch::Contains("n_wind = 2 must be 1 or n = 11"));
    bad.n_wind = 1;
    opt.t0 = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(qb::rollout<double>(bad, opt, xf.data()), Catch::Contains("t0 must be finite"));
  }
}

TEST_CASE("batch winds: a Dryden fleet reads one grid on the lanes, with the bits of the winds flown one by one",
          "[batch][wind][fleet]") {
  namespace qw = quadcopter::wind;
  const int n = 37, steps = 400;
  const double dt = 1.0 / 1024;
  qw::Dryden::Spec spec;
  spec.sigma = Eigen::Vector3d(2.0, 1.5, 0.8);
  spec.airspeed = 3.0;
  spec.seed = 100;
  spec.period = 16.0;
  spec.dt = 0.005;
  spec.offset = 0.3;
  const std::vector<qw::Dryden> fleet = qw::Dryden(spec).fleet(n);
  std::vector<qw::Sum> shared, own;  // the fleet; the same offsets, each Dryden built with a grid of its own
  for (int i = 0; i < n; ++i) {
    shared.emplace_back(std::vector<qw::Sum::Part>{fleet[static_cast<std::size_t>(i)]});
    qw::Dryden::Spec si = spec;
    si.offset = fleet[static_cast<std::size_t>(i)].spec().offset;
    own.emplace_back(std::vector<qw::Sum::Part>{qw::Dryden(si)});
  }
  CHECK(fleet[5].spec().offset == spec.offset + spec.period * 5.0 / n);
  CHECK(fleet[5].grid() == fleet[0].grid());
  SECTION("the lanes take the shared path only when every lane reads one grid") {
    qb::detail::LaneWinds<double, 4> lw;
    for (int l = 0; l < 4; ++l) lw.lane[static_cast<std::size_t>(l)] = &shared[static_cast<std::size_t>(l)];
    lw.share();
    CHECK(lw.grid == fleet[0].grid());
    for (int l = 0; l < 4; ++l) {
      for (const double t : {0.0, 0.37, 15.99, 16.2, 40.1, -3.3}) {  // the second period and beyond, and t < 0
        const Eigen::Vector3d v = shared[static_cast<std::size_t>(l)].velocity(t);
        const auto lanes = lw.velocity(t);
        for (int j = 0; j < 3; ++j) CHECK(lanes[j][l] == v[j]);
      }
    }
    qb::detail::LaneWinds<double, 4> mixed = lw;
    mixed.grid = nullptr;
    mixed.lane[2] = &own[2];  // another grid
    mixed.share();
    CHECK(mixed.grid == nullptr);
    const qw::Sum with_constant({fleet[3], qw::Constant(Eigen::Vector3d(1.0, 0.0, 0.0))});
    mixed.lane[2] = &with_constant;
    mixed.share();
    CHECK(mixed.grid == nullptr);
  }
  SECTION("NewtonEuler, double and float; the quaternion model") {
    const Batch<double> b(n, 3);
    const qb::RolloutProblem<double> pb = b.problem();
    const std::vector<double> xf = windy_rollout<NewtonEuler, double>(pb, shared, steps, dt);
    CHECK(windy_rollout<NewtonEuler, double>(pb, own, steps, dt) == xf);  // the generic path: the same bits
    CHECK(windy_rollout<NewtonEuler, double>(pb, shared, steps, dt, 1) == xf);
    const Batch<float> bf(n, 3);
    CHECK(windy_rollout<NewtonEuler, float>(bf.problem(), shared, steps, dt) ==
          windy_rollout<NewtonEuler, float>(bf.problem(), own, steps, dt));
    qb::RolloutProblem<double> pq = pb;
    const std::vector<double> xq0 = quaternion_x0(b);
    pq.x0 = xq0.data();
    CHECK(windy_rollout<NewtonEulerQuaternion, double>(pq, shared, steps, dt) ==
          windy_rollout<NewtonEulerQuaternion, double>(pq, own, steps, dt));
    // Each drone as it flies alone in its wind; and the drones' winds differ.
    for (int i : {0, 17, 36}) {
      const WithWind<NewtonEuler<double>> model(NewtonEuler<double>(b.params[i]), shared[static_cast<std::size_t>(i)]);
      StateVector<double> x = Eigen::Map<const StateVector<double>>(&b.x0[12 * i]);
      for (int s = 0; s < steps; ++s) x = quadcopter::rk4_step(model, static_cast<double>(s) * dt, x, b.input(i), dt);
      CHECK((Eigen::Map<const StateVector<double>>(&xf[12 * i]) - x).lpNorm<Eigen::Infinity>() <= 1e-12);
    }
    CHECK((shared[0].velocity(1.0) - shared[1].velocity(1.0)).norm() > 1e-3);
  }
  SECTION("a chunk's RK4 step, three wind lookups (StepWinds), gives rk4_step's bits on the chunk model") {
    const LaneCase c(Batch<double>(4, 3));
    for (const std::vector<qw::Sum>* winds : {&shared, &own}) {  // the shared-grid path and the generic one
      qb::detail::LaneWinds<double, 4> lw;
      for (int l = 0; l < 4; ++l) lw.lane[static_cast<std::size_t>(l)] = &(*winds)[static_cast<std::size_t>(8 * l)];
      lw.any = true;
      lw.share();
      CHECK((lw.grid != nullptr) == (winds == &shared));
      const WithWind<NewtonEuler<LD>, qb::detail::LaneWinds<double, 4>> m(NewtonEuler<LD>(c.p), lw);
      std::vector<double> times = {0.0, 0.37, 15.9995, 16.2, -3.3};  // the second period, t < 0
      for (int l = 0; l < 4; ++l)  // a step across lane l's period end (and through the grid's last cell)
        times.push_back(spec.period - fleet[static_cast<std::size_t>(8 * l)].spec().offset - 0.5 / 1024);
      for (const double t : times) {
        for (const double h : {1.0 / 1024, 0.004}) {
          const StateVector<LD> a = qb::detail::lane_rk4_step(m, t, c.x, c.u, LD(h));
          const StateVector<LD> r = quadcopter::rk4_step(m, t, c.x, c.u, LD(h));
          for (int j = 0; j < 12; ++j)
            for (int l = 0; l < 4; ++l) CHECK(a[j][l] == r[j][l]);
        }
      }
    }
  }
}

TEST_CASE("rollout_model: the motored quaternion model flies normalised commands as one drone does", "[batch][motors]") {
  using quadcopter::NewtonEulerQuaternion;
  using quadcopter::WithMotors;
  using Motored = WithMotors<NewtonEulerQuaternion<double>>;
  constexpr int n = 7, steps = 300;  // 7: the last chunk is partly padding
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Params<double>> params;
  std::vector<double> x0, u;
  for (int i = 0; i < n; ++i) {
    Params<double> p;  // a command map w_cmd = 300 + b u with per-drone gain and lag
    p.motor_offset = 300.0;
    p.motor_gain = 2200.0 * (1 + 0.1 * unit(rng));
    p.tau_m = 0.04 * (1 + 0.3 * unit(rng));
    p.omega_max = 2600.0;
    params.push_back(p);
    const Motored m(p);
    REQUIRE(m.commands_normalised());
    const Motored::State x = m.hover_state();
    for (int j = 0; j < 17; ++j) x0.push_back(x[j]);
    const RotorSpeeds<double> h = m.hover_input();
    for (int j = 0; j < 4; ++j) u.push_back(h[j] * (1 + 0.05 * unit(rng)));
  }
  qb::RolloutProblem<double> pb;
  pb.n = n;
  pb.x0 = x0.data();
  pb.params = params.data();
  pb.n_params = n;
  pb.drive = qb::ConstantSpeeds<double>{u.data()};
  qb::RolloutOptions opt;
  opt.dt = 1e-3;
  opt.steps = steps;
  opt.threads = 2;
  std::vector<double> xf(17 * n);
  REQUIRE(qb::rollout_model<Motored, double>(pb, opt, xf.data()).ok());
  for (int i = 0; i < n; ++i) {
    const Motored m(params[i]);
    Motored::State x = Eigen::Map<const Motored::State>(&x0[17 * i]);
    const RotorSpeeds<double> ui = Eigen::Map<const RotorSpeeds<double>>(&u[4 * i]);
    for (int s = 0; s < steps; ++s) {
      x = quadcopter::rk4_step(m, x, ui, 1e-3);
      m.normalize_state(x);
    }
    const Motored::State xb = Eigen::Map<const Motored::State>(&xf[17 * i]);
    // the projection sums |q|^2 in another order on lanes (quaternion_against_simulate): rounding only
    CHECK((xb - x).cwiseAbs().maxCoeff() <= 1e-12 * x.cwiseAbs().maxCoeff());
    // and the motors settle at w_cmd = a + b u, not at u
    for (int j = 0; j < 4; ++j) {
      const double w_cmd = params[i].motor_offset + params[i].motor_gain * ui[j];
      CHECK(std::abs(xb[13 + j] - w_cmd) < 1e-3 * w_cmd);
    }
  }
  // Drones of one rollout take one kind of input.
  params[3].motor_gain = 0.0;
  auto run = [&] { return qb::rollout_model<Motored, double>(pb, opt, xf.data()); };
  CHECK_THROWS_WITH(run(), Catch::Contains("params: drone 3: every drone's motors must take one kind of command"));
}
