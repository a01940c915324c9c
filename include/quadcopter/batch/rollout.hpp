#pragma once
// Batched fixed-step simulation of N quadrotors: quadcopter::batch::rollout.
//
// Models. rollout<T>(...) flies NewtonEuler (12 states, ZYX Euler angles); rollout<Model>(...)
// any model template of the same family, Model<Lanes<T, W>>: NewtonEuler or NewtonEulerQuaternion
// (13 states, unit quaternion). One stepping loop serves both; what differs is asked of the model
// through the concept traits (models/concept.hpp), never by name:
//   has_singularity_v   the per-lane ZYX singularity check after every step (NewtonEuler);
//   has_normalize_state_v  the model's normalize_state after every step, as simulate()'s fixed-step
//                       loop does (sim/fixed_loop.hpp): the quaternion back onto |q| = 1;
//   has_validate_state_v   every drone's x0 checked by the model's own validate_state;
//   the in-loop feedback laws (LinearFeedback, PdController) take the 12-component Euler state:
//   a model with another state refuses them (std::invalid_argument); the body-rate loop
//   (RateLoop, control/rate.hpp) reads only the body rates, which both models' states end with.
//
// Layout. The N drones are packed W at a time into chunks (W = kDefaultWidth<T>: one register of the
// compiled level, batch/isa.hpp: 2 doubles or 4 floats at baseline, 4 / 8 with AVX2, 8 / 16 with
// AVX-512); a chunk's state is one Model<Lanes<T, W>>::State, i.e. kStates components x W lanes, so
// the batch is an array of structures of arrays. Each chunk is stepped by the SAME code as one drone:
// rk4_step / euler_step (integrate/fixed_step.hpp) on WithWind<Model<Lanes<T, W>>, LaneWinds>
// (models/with_wind.hpp on models/newton_euler.hpp, models/newton_euler_quaternion.hpp), with
// per-drone parameters in the lanes of Params<Lanes> and each lane's own time-varying wind
// (RolloutProblem::wind; none: the Params' wind, as the bare model). Nothing is a second copy of
// the equations.
//
// Threads. Chunks are split into `threads` contiguous ranges (a static partition, run_shares in
// batch/parallel.hpp); each thread runs its chunks block by block (a block = a run of steps), the
// calling thread included. Lanes never interact, so every drone's result is bit-identical for any
// thread count and any lane position. Nothing is allocated once the threads start.
//
// Progress and cancellation. Between blocks, the calling thread (only it) calls
// `options.progress(done, total)` with the drone-steps done so far; returning false cancels the
// run (every thread stops after its current block; the returned states are then partial). When
// the calling thread has finished its share it keeps calling `progress` every few milliseconds
// until the others are done. An exception thrown by `progress` cancels the run and is rethrown.
//
// Errors. Bad arguments throw std::invalid_argument before anything runs (shapes are the caller's
// business: the pointers must address the documented number of values). Trouble during the run is
// reported per drone in RolloutReport: `singular` (NewtonEuler: pitch reached or crossed
// theta = +-90 deg; checked after every step) or `non_finite` (checked at the end of every block and
// at every recorded state); the other drones are unaffected.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "../control/lqr.hpp"
#include "../control/pd.hpp"
#include "../control/rate.hpp"
#include "../integrate/fixed_step.hpp"
#include "../rotation.hpp"
#include "../models/concept.hpp"
#include "../models/newton_euler.hpp"
#include "../models/newton_euler_quaternion.hpp"
#include "../models/with_wind.hpp"
#include "../params.hpp"
#include "../rotors.hpp"
#include "../state.hpp"
#include "lanes.hpp"
#include "parallel.hpp"

#include "problem.hpp"

namespace quadcopter::batch {

// The kernels: in the inline namespace of the level this unit is compiled for (batch/isa.hpp), so
// that units built for different levels never share a symbol; the types of problem.hpp are the
// interface.
inline namespace QUADCOPTER_BATCH_ISA_NS {

namespace detail {

/// True when every component of lane l is finite.
template <class State>
QUADCOPTER_LANE_INLINE bool lane_finite(const State& x, int l) noexcept {
  bool finite = true;
  for (int j = 0; j < State::RowsAtCompileTime; ++j) finite = finite && std::isfinite(x[j][l]);
  return finite;
}

/// The time-varying wind of each lane (RolloutProblem::wind): lane l reads its drone's wind::Sum,
/// none where the pointer is null. The chunk's model is WithWind<Model<Lanes>, LaneWinds>, the
/// single drone's WithWind (models/with_wind.hpp) on lanes: each lane sees its Params' constant wind
/// plus its own wind(t), as one drone does. Without any time-varying wind it is calm(): WithWind
/// then flies the base's own wind (its bits; 2 % more instructions per drone-step than before winds,
/// benchmarks/README.md).
template <class T, int W>
struct LaneWinds {
  std::array<const wind::Sum*, W> lane{};  ///< not owned: the caller's winds outlive the rollout
  bool any = false;                        ///< some lane has one

  bool calm() const noexcept { return !any; }
  Vector3<Lanes<T, W>> velocity(double t) const noexcept {
    Vector3<Lanes<T, W>> v = Vector3<Lanes<T, W>>::Constant(Lanes<T, W>(T(0)));
    for (int l = 0; l < W; ++l) {
      if (!lane[l]) continue;
      const Eigen::Vector3d w = lane[l]->velocity(t);
      for (int j = 0; j < 3; ++j) v[j][l] = T(w[j]);
    }
    return v;
  }
};

/// Everything one chunk of W drones needs, set up once before the threads start.
template <class M>
struct Chunk {
  using L = typename M::Scalar;
  typename M::State x;
  RotorSpeeds<L> u;        ///< constant input, or the feedforward of the feedback law
  StateVector<L> x_ref;    ///< feedback only (an Euler-angle state, as the law takes)
  L rate_thrust;           ///< rate loop only: commanded collective thrust [N]
  Vector3<L> rate_w;       ///< rate loop only: commanded body rates [rad/s]
  L theta_center;          ///< k pi with theta0 in (k pi - pi/2, k pi + pi/2): the singularity-free interval
  M model;
  std::int64_t first;      ///< index of the first drone in this chunk
  int count;               ///< real drones in it (the rest of the lanes repeat the last one)
  Chunk(const typename M::BaseModel& base, typename M::WindModel winds) : model(base, std::move(winds)) {}
};

}  // namespace detail

/// Runs `opt.steps` fixed steps of `opt.method` for pb.n drones of Model (NewtonEuler or
/// NewtonEulerQuaternion), each step followed by the model's normalize_state where it has one.
/// Writes the final states to x_final (n x kStates) and, when opt.record_every > 0, the states
/// 0, k, 2k, ... to `recorded` (recorded_count(steps, k) x n x kStates), kStates = Model<T>::kStates.
/// Throws std::invalid_argument on bad input. Usage: rollout<NewtonEulerQuaternion>(pb, opt, xf).
///
/// Lane width W: by default kDefaultWidth<T>, one register of the compiled level. A chunk costs the
/// instructions of one drone whatever number of its lanes are real, so a batch of 1 costs about one
/// single-drone step (benchmarks/README.md: small batches).
template <template <class> class Model, class T, int W = kDefaultWidth<T>>
RolloutReport rollout(const RolloutProblem<T>& pb, const RolloutOptions& opt, T* x_final, T* recorded = nullptr) {
  using L = Lanes<T, W>;
  using M = WithWind<Model<L>, detail::LaneWinds<T, W>>;  // each lane in its drone's wind (none: zeros)
  using ChunkT = detail::Chunk<M>;
  constexpr int kN = M::kStates;
  constexpr bool kSingular = detail::checks_euler_singularity_v<M>;
  constexpr bool kLaws = detail::takes_euler_laws_v<M>;
  static_assert(is_model_v<M> && M::kInputs == kInputSize, "batch::rollout: Model<Lanes> must be a rotor-speed model");
  static_assert(!kSingular || kN == kStateSize, "batch::rollout: the singularity check is the 12-state ZYX one");
  detail::validate_problem<Model>(pb, opt);
  if (!x_final) throw std::invalid_argument("quadcopter::batch::rollout: x_final is null");
  if (opt.record_every > 0 && !recorded)
    throw std::invalid_argument("quadcopter::batch::rollout: record_every > 0 needs a `recorded` buffer");

  const std::int64_t n = pb.n, steps = opt.steps, k_rec = opt.record_every;
  const std::int64_t n_chunks = (n + W - 1) / W;
  constexpr double kPi = 3.14159265358979323846;

  // ---- pack: one Chunk per W drones (padding lanes repeat the chunk's last drone) ----
  std::vector<ChunkT> chunks;  // C++17 aligned new: alignof(ChunkT) is that of the lanes (up to 64 bytes)
  chunks.reserve(static_cast<std::size_t>(n_chunks));
  for (std::int64_t c = 0; c < n_chunks; ++c) {
    const std::int64_t first = c * W;
    const int count = static_cast<int>(std::min<std::int64_t>(W, n - first));
    auto drone = [&](int lane) { return first + std::min(lane, count - 1); };
    Params<L> pl;
    for (int l = 0; l < W; ++l)  // lane l holds drone(l)'s parameters: the field list packs them
      for_each_param([l](const ParamInfo&, const double& v, L& dst) { dst[l] = T(v); }, pb.params_of(drone(l)), pl);
    detail::LaneWinds<T, W> winds;
    for (int l = 0; l < W && pb.wind; ++l) {
      winds.lane[l] = &pb.wind[pb.n_wind == 1 ? 0 : drone(l)];
      winds.any = true;
    }
    ChunkT ch(Model<L>(pl), winds);
    ch.first = first;
    ch.count = count;
    for (int l = 0; l < W; ++l) {
      const std::int64_t i = drone(l);
      for (int j = 0; j < kN; ++j) ch.x[j][l] = pb.x0[kN * i + j];
      ch.theta_center[l] = T(0);
      if constexpr (kSingular)
        ch.theta_center[l] = T(kPi * std::nearbyint(static_cast<double>(pb.x0[kN * i + idx::theta]) / kPi));
      for (int j = 0; j < 4; ++j) {
        if (pb.omega && !pb.omega_per_step)
          ch.u[j][l] = pb.omega[4 * i + j];
        else  // per-step inputs are gathered in the loop; without omega the feedforward is hover
          ch.u[j][l] = T(hover_speed(pb.params_of(i)));
      }
      ch.rate_thrust[l] = pb.rate ? pb.rate->command[4 * i] : T(0);
      for (int j = 0; j < 3; ++j) ch.rate_w[j][l] = pb.rate ? pb.rate->command[4 * i + 1 + j] : T(0);
      for (int j = 0; j < 12; ++j) {
        T r = T(0);
        if (pb.feedback)
          r = pb.feedback->x_ref_per_drone ? pb.feedback->x_ref_per_drone[12 * i + j] : T(pb.feedback->x_ref[j]);
        ch.x_ref[j][l] = r;
      }
    }
    chunks.push_back(ch);
  }
  // The gain in lanes, broadcast (shared by every drone).
  Eigen::Matrix<L, 4, 12> K_l;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 12; ++j) K_l(i, j) = L(pb.feedback ? pb.feedback->K(i, j) : 0.0);
  const InputKind fb_kind = pb.feedback ? pb.feedback->kind : InputKind::rotor_speeds;

  RolloutReport report;
  report.status.assign(static_cast<std::size_t>(n), DroneStatus::ok);
  report.fail_step.assign(static_cast<std::size_t>(n), -1);
  const int n_threads = static_cast<int>(std::max<std::int64_t>(
      1, std::min<std::int64_t>({detail::resolve_threads(opt.threads), n_chunks, max_threads()})));
  report.threads = n_threads;

  auto write_state = [&](const ChunkT& ch, T* out) {
    for (int l = 0; l < ch.count; ++l)
      for (int j = 0; j < kN; ++j) out[kN * (ch.first + l) + j] = ch.x[j][l];
  };
  // Marks non-finite drones (each lane's first failure only; every drone has its own status slot,
  // so threads never write the same element).
  auto check_finite = [&](const ChunkT& ch, std::int64_t step) {
    for (int l = 0; l < ch.count; ++l) {
      const auto i = static_cast<std::size_t>(ch.first + l);
      if (!detail::lane_finite(ch.x, l) && report.status[i] == DroneStatus::ok) {
        report.status[i] = DroneStatus::non_finite;
        report.fail_step[i] = step;
      }
    }
  };
  if (recorded)
    for (const ChunkT& ch : chunks) write_state(ch, recorded);

  const L h(static_cast<T>(opt.dt));
  const L half_pi_margin(static_cast<T>(kPi / 2 - kEulerSingularityCos));
  const bool per_step = pb.omega && pb.omega_per_step;
  const bool feedback = pb.feedback != nullptr;
  const bool pd = pb.pd != nullptr;
  const PdGains pd_gains = pd ? pb.pd->gains() : PdGains{};
  const PdSetpoint pd_setpoint = pd ? pb.pd->setpoint() : PdSetpoint{};
  const bool rate = pb.rate != nullptr;
  const RateGains rate_gains = rate ? pb.rate->gains : RateGains{};
  constexpr int kRates = detail::body_rates_index_v<M>;

  // One chunk, steps [s0, s1). The loop body is the single-drone code on lanes.
  auto run_chunk = [&](ChunkT& ch, std::int64_t s0, std::int64_t s1) noexcept {
    typename M::State x = ch.x;
    RotorSpeeds<L> u = ch.u;
    for (std::int64_t s = s0; s < s1; ++s) {
      if (per_step) {
        const T* w = pb.omega + 4 * (s * n + ch.first);
        for (int l = 0; l < W; ++l) {
          const int src = std::min(l, ch.count - 1);
          for (int j = 0; j < 4; ++j) u[j][l] = w[4 * src + j];
        }
      }
      // The control laws are the single-drone ones (control/lqr.hpp, pd.hpp, rate.hpp) on lanes.
      RotorSpeeds<L> cmd = u;
      if (rate) {  // any model: the law reads the body rates only
        const Vector3<L> w_B = x.template segment<3>(kRates);
        cmd = rate_rotor_speeds(ch.model.params(), rate_gains, ch.rate_thrust, ch.rate_w, w_B);
      }
      if constexpr (kLaws) {  // validate_problem refused the Euler-state laws for other models
        if (feedback)
          cmd = linear_feedback(K_l, ch.x_ref, per_step ? u : ch.u, fb_kind, ch.model.params().omega_max, x);
        if (pd) cmd = pd_rotor_speeds(ch.model.params(), pd_gains, pd_setpoint, x);
      }
      const double t = opt.t0 + static_cast<double>(s) * opt.dt;  // the wind's clock, as simulate()'s k dt
      x = opt.method == Step::rk4 ? rk4_step(ch.model, t, x, cmd, h) : euler_step(ch.model, t, x, cmd, h);
      // Back onto the state manifold after every step, as simulate()'s fixed-step loop does.
      if constexpr (has_normalize_state_v<M>) ch.model.normalize_state(x);  // lane-wise (branch-free)
      if constexpr (kSingular) {
        // Singularity: theta must stay inside its starting interval (k pi - pi/2, k pi + pi/2).
        const L dist = abs(x[idx::theta] - ch.theta_center);
        bool bad = false;
        for (int l = 0; l < W; ++l) bad |= !(dist[l] < half_pi_margin[l]);
        if (bad) {  // rare: find the lanes
          for (int l = 0; l < ch.count; ++l) {
            const auto i = static_cast<std::size_t>(ch.first + l);
            if (!(dist[l] < half_pi_margin[l]) && report.status[i] == DroneStatus::ok) {
              report.status[i] = std::isfinite(x[idx::theta][l]) ? DroneStatus::singular : DroneStatus::non_finite;
              report.fail_step[i] = s + 1;
            }
          }
        }
      }
      if (k_rec > 0 && (s + 1) % k_rec == 0) {
        ch.x = x;
        write_state(ch, recorded + ((s + 1) / k_rec) * n * kN);
        check_finite(ch, s + 1);
      }
    }
    ch.x = x;
    if (per_step) ch.u = u;
  };

  // ---- threads: static partition of the chunks, blocks of steps ----
  const std::int64_t per_thread_drones = (n_chunks + n_threads - 1) / n_threads * W;
  const std::int64_t block = opt.block_steps > 0
                                 ? opt.block_steps
                                 : std::max<std::int64_t>(1, (std::int64_t(1) << 18) / per_thread_drones);
  const std::int64_t total = steps * n;
  std::atomic<bool> cancel{false};
  std::atomic<std::int64_t> done{0};

  auto work = [&](int tid, bool caller) {
    const std::int64_t c0 = n_chunks * tid / n_threads, c1 = n_chunks * (tid + 1) / n_threads;
    std::int64_t my_drones = 0;
    for (std::int64_t c = c0; c < c1; ++c) my_drones += chunks[c].count;
    for (std::int64_t s0 = 0; s0 < steps; s0 += block) {
      if (cancel.load(std::memory_order_relaxed)) break;
      const std::int64_t s1 = std::min(steps, s0 + block);
      for (std::int64_t c = c0; c < c1; ++c) {
        run_chunk(chunks[c], s0, s1);
        check_finite(chunks[c], s1);
      }
      done.fetch_add((s1 - s0) * my_drones, std::memory_order_relaxed);
      if (caller && opt.progress && !opt.progress(done.load(std::memory_order_relaxed), total)) cancel = true;
    }
  };

  report.threads = run_shares(
      n_threads, work,
      [&] {
        if (opt.progress && !cancel.load() && !opt.progress(done.load(std::memory_order_relaxed), total)) cancel = true;
      },
      [&] { cancel = true; });
  report.cancelled = cancel.load();
  if (opt.progress && !report.cancelled) opt.progress(done.load(), total);
  for (const ChunkT& ch : chunks) write_state(ch, x_final);
  return report;
}

/// NewtonEuler (12 states): rollout<T>(pb, opt, x_final, recorded), as before the model parameter.
template <class T, int W = kDefaultWidth<T>>
RolloutReport rollout(const RolloutProblem<T>& pb, const RolloutOptions& opt, T* x_final, T* recorded = nullptr) {
  return rollout<NewtonEuler, T, W>(pb, opt, x_final, recorded);
}

}  // namespace QUADCOPTER_BATCH_ISA_NS
}  // namespace quadcopter::batch
