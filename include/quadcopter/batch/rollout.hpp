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
// Drive modes. RolloutProblem::drive is one of the alternatives of Drive (problem.hpp); each has a
// LaneDrive here: what it packs into a chunk's lanes before the threads start, and its rotor
// command at the start of every step (one std::visit a step picks it).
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
// Threads. Chunks are split into `threads` contiguous ranges (a static partition: ThreadPlan in
// batch/chunks.hpp, run_shares in batch/parallel.hpp); each thread runs its chunks block by block (a block = a run of steps), the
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
#include <variant>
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
#include "chunks.hpp"
#include "lanes.hpp"
#include "parallel.hpp"
#include "lane_winds.hpp"
#include "problem.hpp"

namespace quadcopter::batch {

// The kernels: in the inline namespace of the level this unit is compiled for (batch/isa.hpp), so
// that units built for different levels never share a symbol; the types of problem.hpp are the
// interface.
inline namespace QUADCOPTER_BATCH_ISA_NS {

namespace detail {

/// Everything one chunk of W drones needs, set up once before the threads start.
template <class M>
struct Chunk {
  using L = typename M::Scalar;
  typename M::State x;
  // The drives' lanes (LaneDrive::pack; zero where the drive has none).
  RotorSpeeds<L> u = RotorSpeeds<L>::Constant(L(0));      ///< constant input, or the feedforward of the feedback law
  StateVector<L> x_ref = StateVector<L>::Constant(L(0));  ///< feedback only (an Euler-angle state, as the law takes)
  L rate_thrust = L(0);                                   ///< rate loop only: commanded collective thrust [N]
  Vector3<L> rate_w = Vector3<L>::Constant(L(0));         ///< rate loop only: commanded body rates [rad/s]
  L theta_center;          ///< k pi with theta0 in (k pi - pi/2, k pi + pi/2): the singularity-free interval
  M model;
  ChunkSpan span;          ///< its drones (the padding lanes repeat the last one)
  Chunk(const typename M::BaseModel& base, typename M::WindModel winds, ChunkSpan s)
      : model(base, std::move(winds)), span(s) {}
};

/// Rotor speeds of step s from a steps x n x 4 table, lane l of the chunk reading its drone's row.
template <class L, class T>
RotorSpeeds<L> speeds_at_step(const T* omega, std::int64_t n, std::int64_t s, const ChunkSpan& span) noexcept {
  RotorSpeeds<L> u;
  const T* w = omega + 4 * (s * n + span.first);
  for (int l = 0; l < L::width; ++l)
    for (int j = 0; j < 4; ++j) u[j][l] = w[4 * (span.drone(l) - span.first) + j];
  return u;
}

/// Drive D (problem.hpp) on the lanes of M: built once per rollout, pack(ch, l, i) puts drone i's
/// inputs into lane l of chunk ch, command(ch, s, x) is the rotor speeds at the start of step s.
/// The laws are the single-drone ones (control/lqr.hpp, pd.hpp, rate.hpp) on lanes.
template <class M, class D>
struct LaneDrive;

template <class M, class T>
struct LaneDrive<M, ConstantSpeeds<T>> {
  using L = typename M::Scalar;
  const T* omega;
  LaneDrive(const ConstantSpeeds<T>& d, const RolloutProblem<T>&) noexcept : omega(d.omega) {}
  void pack(Chunk<M>& ch, int l, std::int64_t i) const noexcept {
    for (int j = 0; j < 4; ++j) ch.u[j][l] = omega[4 * i + j];
  }
  RotorSpeeds<L> command(const Chunk<M>& ch, std::int64_t, const typename M::State&) const noexcept { return ch.u; }
};

template <class M, class T>
struct LaneDrive<M, PerStepSpeeds<T>> {
  using L = typename M::Scalar;
  const T* omega;
  std::int64_t n;
  LaneDrive(const PerStepSpeeds<T>& d, const RolloutProblem<T>& pb) noexcept : omega(d.omega), n(pb.n) {}
  void pack(Chunk<M>&, int, std::int64_t) const noexcept {}
  RotorSpeeds<L> command(const Chunk<M>& ch, std::int64_t s, const typename M::State&) const noexcept {
    return speeds_at_step<L>(omega, n, s, ch.span);
  }
};

template <class M, class T>
struct LaneDrive<M, LinearFeedback<T>> {
  using L = typename M::Scalar;
  Eigen::Matrix<L, 4, 12> K;  ///< broadcast: shared by every drone
  LinearFeedback<T> law;
  const RolloutProblem<T>* pb;
  LaneDrive(const LinearFeedback<T>& d, const RolloutProblem<T>& p) noexcept : law(d), pb(&p) {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 12; ++j) K(i, j) = L(d.K(i, j));
  }
  void pack(Chunk<M>& ch, int l, std::int64_t i) const {
    for (int j = 0; j < 4; ++j)  // per-step feedforwards are gathered in the loop; none: hover
      ch.u[j][l] = law.feedforward && !law.feedforward_per_step ? law.feedforward[4 * i + j]
                                                                 : T(hover_speed(pb->params_of(i)));
    for (int j = 0; j < 12; ++j) ch.x_ref[j][l] = law.x_ref_per_drone ? law.x_ref_per_drone[12 * i + j] : T(law.x_ref[j]);
  }
  RotorSpeeds<L> command(const Chunk<M>& ch, std::int64_t s, const typename M::State& x) const noexcept {
    if constexpr (takes_euler_laws_v<M>) {  // validate_problem refused the law for other models
      const RotorSpeeds<L> ff = law.feedforward_per_step ? speeds_at_step<L>(law.feedforward, pb->n, s, ch.span) : ch.u;
      return linear_feedback(K, ch.x_ref, ff, law.kind, ch.model.params().omega_max, x);
    } else {
      return ch.u;
    }
  }
};

template <class M>
struct LaneDrive<M, PdController> {
  using L = typename M::Scalar;
  PdGains gains;
  PdSetpoint setpoint;
  template <class T>
  LaneDrive(const PdController& pd, const RolloutProblem<T>&) noexcept : gains(pd.gains()), setpoint(pd.setpoint()) {}
  void pack(Chunk<M>&, int, std::int64_t) const noexcept {}
  RotorSpeeds<L> command(const Chunk<M>& ch, std::int64_t, const typename M::State& x) const noexcept {
    if constexpr (takes_euler_laws_v<M>)  // validate_problem refused the law for other models
      return pd_rotor_speeds(ch.model.params(), gains, setpoint, x);
    else
      return ch.u;
  }
};

template <class M, class T>
struct LaneDrive<M, RateLoop<T>> {
  using L = typename M::Scalar;
  RateLoop<T> loop;
  LaneDrive(const RateLoop<T>& d, const RolloutProblem<T>&) noexcept : loop(d) {}
  void pack(Chunk<M>& ch, int l, std::int64_t i) const noexcept {
    ch.rate_thrust[l] = loop.command[4 * i];
    for (int j = 0; j < 3; ++j) ch.rate_w[j][l] = loop.command[4 * i + 1 + j];
  }
  RotorSpeeds<L> command(const Chunk<M>& ch, std::int64_t, const typename M::State& x) const noexcept {
    const Vector3<L> w_B = x.template segment<3>(body_rates_index_v<M>);  // any model: the rates only
    return input_for_speeds(ch.model, rate_rotor_speeds(ch.model.params(), loop.gains, ch.rate_thrust, ch.rate_w, w_B));
  }
};

/// One step of a chunk: rk4_step / euler_step (integrate/fixed_step.hpp) as the rollout's hot
/// functions (QUADCOPTER_BATCH_HOT, batch/isa.hpp); RK4 with three wind lookups (StepWinds, lane_winds.hpp).
template <class M, class X, class U, class H>
QUADCOPTER_BATCH_HOT X lane_rk4_step(const M& model, double t, const X& x, const U& u, const H& h) noexcept {
  return rk4_step(StepWinds<M>(model, t, static_cast<double>(value_of(h))), t, x, u, h);
}
template <class M, class X, class U, class H>
QUADCOPTER_BATCH_HOT X lane_euler_step(const M& model, double t, const X& x, const U& u, const H& h) noexcept {
  return euler_step(model, t, x, u, h);
}

/// The drive's rotor command at the start of a step (one visit picks the drive).
template <class Drives, class ChunkT, class X>
QUADCOPTER_BATCH_HOT auto lane_command(const Drives& drive, const ChunkT& ch, std::int64_t s, const X& x) noexcept {
  return std::visit([&](const auto& d) noexcept { return d.command(ch, s, x); }, drive);
}

/// One LaneDrive per alternative of Drive<T>: a new drive mode needs its specialisation above.
template <class M, class V>
struct LaneDrives;
template <class M, class... D>
struct LaneDrives<M, std::variant<D...>> {
  using type = std::variant<LaneDrive<M, D>...>;
};

}  // namespace detail

/// Runs `opt.steps` fixed steps of `opt.method` for pb.n drones of the single-drone model type S
/// (NewtonEuler<double>, NewtonEulerQuaternion<double> or WithMotors of the latter: its lanes model
/// is S's own cast to Lanes), each step followed by the model's normalize_state where it has one.
/// Writes the final states to x_final (n x kStates) and, when opt.record_every > 0, the states
/// 0, k, 2k, ... to `recorded` (recorded_count(steps, k) x n x kStates), kStates = S::kStates.
/// A motored model's input (ConstantSpeeds, PerStepSpeeds) is its command: commanded speeds, or
/// normalised commands when the drones' motor_gain > 0; the rate loop's speeds are converted.
/// Throws std::invalid_argument on bad input. Usage: rollout_model<WithMotors<NewtonEulerQuaternion<double>>>(pb, opt, xf).
///
/// Lane width W: by default kDefaultWidth<T>, one register of the compiled level. A chunk costs the
/// instructions of one drone whatever number of its lanes are real, so a batch of 1 costs about one
/// single-drone step (benchmarks/README.md: small batches).
template <class S, class T, int W = kDefaultWidth<T>>
RolloutReport rollout_model(const RolloutProblem<T>& pb, const RolloutOptions& opt, T* x_final, T* recorded = nullptr) {
  using L = Lanes<T, W>;
  using ModelL = std::decay_t<decltype(std::declval<const S&>().template cast<L>())>;
  using M = WithWind<ModelL, detail::LaneWinds<T, W>>;  // each lane in its drone's wind (none: zeros)
  using ChunkT = detail::Chunk<M>;
  constexpr int kN = M::kStates;
  constexpr bool kSingular = detail::checks_euler_singularity_v<M>;
  static_assert(is_model_v<M> && M::kInputs == kInputSize, "batch::rollout: Model<Lanes> must be a rotor-speed model");
  static_assert(!kSingular || kN == kStateSize, "batch::rollout: the singularity check is the 12-state ZYX one");
  static_assert(detail::has_body_rates_v<M>, "batch::rollout: the rate loop reads the state's p q r");
  detail::validate_problem<S>(pb, opt);
  if (!x_final) throw std::invalid_argument("quadcopter::batch::rollout: x_final is null");
  if (opt.record_every > 0 && !recorded)
    throw std::invalid_argument("quadcopter::batch::rollout: record_every > 0 needs a `recorded` buffer");

  const std::int64_t n = pb.n, steps = opt.steps, k_rec = opt.record_every;
  const std::int64_t n_chunks = detail::chunk_count<W>(n);
  constexpr double kPi = 3.14159265358979323846;
  using Drives = typename detail::LaneDrives<M, Drive<T>>::type;
  const Drives drive = std::visit([&](const auto& d) -> Drives { return detail::LaneDrive<M, std::decay_t<decltype(d)>>(d, pb); },
                                  pb.drive);

  // ---- pack: one Chunk per W drones (chunks.hpp: the padding lanes repeat the chunk's last drone) ----
  std::vector<ChunkT> chunks;  // C++17 aligned new: alignof(ChunkT) is that of the lanes (up to 64 bytes)
  chunks.reserve(static_cast<std::size_t>(n_chunks));
  for (std::int64_t c = 0; c < n_chunks; ++c) {
    const detail::ChunkSpan span = detail::chunk_span<W>(c, n);
    detail::LaneWinds<T, W> winds;
    for (int l = 0; l < W && pb.wind; ++l) {
      winds.lane[l] = &pb.wind[pb.n_wind == 1 ? 0 : span.drone(l)];
      winds.any = true;
    }
    winds.share();
    ChunkT ch(ModelL(detail::lane_params<T, W>(span, [&](std::int64_t i) { return pb.params_of(i); })), winds, span);
    for (int l = 0; l < W; ++l) {
      const std::int64_t i = span.drone(l);
      for (int j = 0; j < kN; ++j) ch.x[j][l] = pb.x0[kN * i + j];
      ch.theta_center[l] = T(0);
      if constexpr (kSingular)
        ch.theta_center[l] = T(kPi * std::nearbyint(static_cast<double>(pb.x0[kN * i + idx::theta]) / kPi));
      std::visit([&](const auto& d) { d.pack(ch, l, i); }, drive);
    }
    chunks.push_back(ch);
  }

  RolloutReport report;
  report.status.assign(static_cast<std::size_t>(n), DroneStatus::ok);
  report.fail_step.assign(static_cast<std::size_t>(n), -1);
  const detail::ThreadPlan plan(n_chunks, opt.threads);
  report.threads = plan.threads;

  auto write_state = [&](const ChunkT& ch, T* out) {
    for (int l = 0; l < ch.span.count; ++l)
      for (int j = 0; j < kN; ++j) out[kN * (ch.span.first + l) + j] = ch.x[j][l];
  };
  // Marks non-finite drones (each lane's first failure only; every drone has its own status slot,
  // so threads never write the same element).
  auto check_finite = [&](const ChunkT& ch, std::int64_t step) {
    for (int l = 0; l < ch.span.count; ++l) {
      const auto i = static_cast<std::size_t>(ch.span.first + l);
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

  // One chunk, steps [s0, s1). The loop body is the single-drone code on lanes.
  auto run_chunk = [&](ChunkT& ch, std::int64_t s0, std::int64_t s1) noexcept {
    typename M::State x = ch.x;
    for (std::int64_t s = s0; s < s1; ++s) {
      const RotorSpeeds<L> cmd = detail::lane_command(drive, ch, s, x);
      const double t = opt.t0 + static_cast<double>(s) * opt.dt;  // the wind's clock, as simulate()'s k dt
      x = opt.method == Step::rk4 ? detail::lane_rk4_step(ch.model, t, x, cmd, h)
                                  : detail::lane_euler_step(ch.model, t, x, cmd, h);
      // Back onto the state manifold after every step, as simulate()'s fixed-step loop does.
      if constexpr (has_normalize_state_v<M>) ch.model.normalize_state(x);  // lane-wise (branch-free)
      if constexpr (kSingular) {
        // Singularity: theta must stay inside its starting interval (k pi - pi/2, k pi + pi/2).
        const L dist = abs(x[idx::theta] - ch.theta_center);
        bool bad = false;
        for (int l = 0; l < W; ++l) bad |= !(dist[l] < half_pi_margin[l]);
        if (bad) {  // rare: find the lanes
          for (int l = 0; l < ch.span.count; ++l) {
            const auto i = static_cast<std::size_t>(ch.span.first + l);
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
  };

  // ---- threads: static partition of the chunks, blocks of steps ----
  const std::int64_t per_thread_drones = (n_chunks + plan.threads - 1) / plan.threads * W;
  const std::int64_t block = opt.block_steps > 0
                                 ? opt.block_steps
                                 : std::max<std::int64_t>(1, (std::int64_t(1) << 18) / per_thread_drones);
  const std::int64_t total = steps * n;
  std::atomic<bool> cancel{false};
  std::atomic<std::int64_t> done{0};

  auto work = [&](int tid, bool caller) {
    const std::int64_t c0 = plan.begin(tid), c1 = plan.end(tid);
    std::int64_t my_drones = 0;
    for (std::int64_t c = c0; c < c1; ++c) my_drones += chunks[c].span.count;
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
      plan.threads, work,
      [&] {
        if (opt.progress && !cancel.load() && !opt.progress(done.load(std::memory_order_relaxed), total)) cancel = true;
      },
      [&] { cancel = true; });
  report.cancelled = cancel.load();
  if (opt.progress && !report.cancelled) opt.progress(done.load(), total);
  for (const ChunkT& ch : chunks) write_state(ch, x_final);
  return report;
}

/// rollout_model of Model<double>: rollout<NewtonEulerQuaternion>(pb, opt, xf).
template <template <class> class Model, class T, int W = kDefaultWidth<T>>
RolloutReport rollout(const RolloutProblem<T>& pb, const RolloutOptions& opt, T* x_final, T* recorded = nullptr) {
  return rollout_model<Model<double>, T, W>(pb, opt, x_final, recorded);
}

/// NewtonEuler (12 states): rollout<T>(pb, opt, x_final, recorded), as before the model parameter.
template <class T, int W = kDefaultWidth<T>>
RolloutReport rollout(const RolloutProblem<T>& pb, const RolloutOptions& opt, T* x_final, T* recorded = nullptr) {
  return rollout<NewtonEuler, T, W>(pb, opt, x_final, recorded);
}

}  // namespace QUADCOPTER_BATCH_ISA_NS
}  // namespace quadcopter::batch
