#pragma once
// Batched fixed-step simulation of N Newton-Euler quadrotors: quadcopter::batch::rollout.
//
// Layout. The N drones are packed W at a time into chunks (W = kDefaultWidth<T>: two registers of the
// compiled level, batch/isa.hpp: 4 doubles or 8 floats at baseline, 8 / 16 with AVX2); a chunk's state is one StateVector<Lanes<T, W>>, i.e. 12 components x W lanes, so the
// batch is an array of structures of arrays. Each chunk is stepped by the SAME code as one drone:
// rk4_step / euler_step (integrate/fixed_step.hpp) on NewtonEuler<Lanes<T, W>> (models/newton_euler.hpp),
// with per-drone parameters in the lanes of Params<Lanes>. Nothing is a second copy of the equations.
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
// reported per drone in RolloutReport: `singular` (pitch reached or crossed theta = +-90 deg; checked
// after every step) or `non_finite` (checked at the end of every block and at every recorded
// state); the other drones are unaffected.
#include <algorithm>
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
#include <vector>

#include "../control/lqr.hpp"
#include "../control/pd.hpp"
#include "../integrate/fixed_step.hpp"
#include "../rotation.hpp"
#include "../models/newton_euler.hpp"
#include "../params.hpp"
#include "../rotors.hpp"
#include "../state.hpp"
#include "lanes.hpp"
#include "parallel.hpp"

namespace quadcopter::batch {

enum class Step { euler, rk4 };

enum class DroneStatus : std::uint8_t { ok = 0, non_finite = 1, singular = 2 };

inline const char* to_string(DroneStatus s) noexcept {
  switch (s) {
    case DroneStatus::ok: return "ok";
    case DroneStatus::non_finite: return "non-finite state";
    case DroneStatus::singular: return "pitch reached the ZYX Euler singularity (theta = +-90 deg)";
  }
  return "?";
}

/// In-loop linear state feedback: the law of LqrController (control/lqr.hpp, linear_feedback) on
/// every drone, recomputed at the start of every step (zero-order hold, like simulate() with
/// control_dt = dt): omega = omega_ff - K (x - x_ref) (or its squared-speed form), the yaw error
/// wrapped, clipped to [0, omega_max] of each drone. omega_ff is the rollout's `omega` when given,
/// else each drone's hover speed sqrt(m g / 4 k).
template <class T>
struct LinearFeedback {
  Eigen::Matrix<double, 4, 12> K = Eigen::Matrix<double, 4, 12>::Zero();
  InputKind kind = InputKind::rotor_speeds;
  StateVector<double> x_ref = StateVector<double>::Zero();  ///< shared reference state
  const T* x_ref_per_drone = nullptr;  ///< n x 12, row-major: one reference per drone (overrides x_ref)

  /// The gain, input kind and reference of an LqrController.
  template <class Model>
  static LinearFeedback from(const LqrController<Model>& c) {
    LinearFeedback f;
    f.K = c.gain();
    f.kind = c.input_kind();
    f.x_ref = c.reference_state();
    return f;
  }
};

template <class T>
struct RolloutProblem {
  std::int64_t n = 0;            ///< number of drones
  const T* x0 = nullptr;         ///< n x 12, row-major
  /// Rotor speeds [rad/s]: n x 4 (constant), or steps x n x 4 when omega_per_step. May be null
  /// only with `feedback` (the feedforward is then each drone's hover speed).
  const T* omega = nullptr;
  bool omega_per_step = false;
  const Params<double>* params = nullptr;  ///< n_params = 1 (shared) or n (per drone); null = defaults
  std::int64_t n_params = 1;
  const LinearFeedback<T>* feedback = nullptr;
  /// In-loop PD: the law of this PdController (control/pd.hpp, pd_rotor_speeds: eq. 23 and the
  /// best-feasible allocation) with its gains and set point and each drone's own Params (when
  /// `params` is null, the controller's). Excludes `omega` and `feedback`.
  const PdController* pd = nullptr;

  /// Parameters of drone i.
  Params<double> params_of(std::int64_t i) const {
    if (params) return params[n_params == 1 ? 0 : i];
    return pd ? pd->params() : Params<double>{};
  }
};

struct RolloutOptions {
  double dt = 1e-3;             ///< step [s], > 0
  std::int64_t steps = 0;       ///< number of steps, >= 0
  Step method = Step::rk4;
  std::int64_t record_every = 0;  ///< > 0: record states 0, k, 2k, ... (steps / k + 1 of them)
  /// <= 0: std::thread::hardware_concurrency(). Capped at the number of chunks (W drones each)
  /// and at max_threads() (batch/parallel.hpp: 4 per hardware thread); RolloutReport::threads
  /// says how many ran (fewer if the system refused some: their shares ran on the caller).
  int threads = 0;
  std::int64_t block_steps = 0;  ///< steps per block; 0 = about 2^18 drone-steps per thread and block
  std::function<bool(std::int64_t done, std::int64_t total)> progress;
};

struct RolloutReport {
  bool cancelled = false;
  int threads = 1;                       ///< threads actually used
  std::vector<DroneStatus> status;       ///< per drone
  std::vector<std::int64_t> fail_step;   ///< per drone: the step by which the failure was detected, -1 if none
  std::int64_t failed() const noexcept {
    return std::count_if(status.begin(), status.end(), [](DroneStatus s) { return s != DroneStatus::ok; });
  }
  bool ok() const noexcept { return !cancelled && failed() == 0; }
  /// One line naming the first failed drone (empty when all are fine).
  std::string message() const {
    for (std::size_t i = 0; i < status.size(); ++i)
      if (status[i] != DroneStatus::ok) {
        std::ostringstream os;
        os << failed() << " of " << status.size() << " drones failed; first: drone " << i << ", "
           << to_string(status[i]) << " by step " << fail_step[i];
        return os.str();
      }
    return cancelled ? "cancelled" : "";
  }
};

/// Number of recorded states for `steps` and `record_every` (0 when not recording).
inline std::int64_t recorded_count(std::int64_t steps, std::int64_t record_every) noexcept {
  return record_every > 0 ? steps / record_every + 1 : 0;
}

// The kernels: in the inline namespace of the level this unit is compiled for (batch/lanes.hpp), so
// that units built for different levels never share a symbol; the types above are the interface.
inline namespace QUADCOPTER_BATCH_ISA_NS {
namespace detail {

inline int resolve_threads(int threads) noexcept {
  if (threads > 0) return threads;
  const unsigned hc = std::thread::hardware_concurrency();
  return hc == 0 ? 1 : static_cast<int>(hc);
}

template <class T>
void validate_problem(const RolloutProblem<T>& pb, const RolloutOptions& opt) {
  auto fail = [](const std::string& s) { throw std::invalid_argument("quadcopter::batch::rollout: " + s); };
  if (pb.n <= 0) fail("the batch needs at least one drone (n = " + std::to_string(pb.n) + ")");
  if (!pb.x0) fail("x0 is null");
  if (!(std::isfinite(opt.dt) && opt.dt > 0.0)) {
    std::ostringstream os;
    os << "dt = " << opt.dt << " must be finite and > 0";
    fail(os.str());
  }
  if (opt.steps < 0) fail("steps = " + std::to_string(opt.steps) + " must be >= 0");
  if (opt.record_every < 0) fail("record_every = " + std::to_string(opt.record_every) + " must be >= 0");
  if (opt.block_steps < 0) fail("block_steps must be >= 0");
  if (pb.pd && (pb.omega || pb.feedback)) fail("the PD controller sets every rotor: omega and feedback must be null");
  if (!pb.omega && !pb.feedback && !pb.pd) fail("omega is null and there is no controller");
  if (pb.params && !(pb.n_params == 1 || pb.n_params == pb.n))
    fail("n_params = " + std::to_string(pb.n_params) + " must be 1 or n = " + std::to_string(pb.n));
  const std::int64_t np = pb.params ? pb.n_params : 0;
  for (std::int64_t i = 0; i < np; ++i) {
    try {
      pb.params[i].validate();
    } catch (const std::invalid_argument& e) {
      fail("params[" + std::to_string(i) + "]: " + e.what());
    }
  }
  for (std::int64_t i = 0; i < pb.n; ++i) {
    const T* x = pb.x0 + 12 * i;
    for (int j = 0; j < 12; ++j)
      if (!std::isfinite(x[j])) {
        std::ostringstream os;
        os << "x0[" << i << ", " << j << "] = " << x[j] << " must be finite";
        fail(os.str());
      }
    if (!(std::abs(std::cos(static_cast<double>(x[idx::theta]))) > kEulerSingularityCos))
      fail("x0[" + std::to_string(i) + "] is at the ZYX Euler singularity (theta = +-90 deg)");
  }
  if (pb.omega) {
    const std::int64_t rows = pb.omega_per_step ? opt.steps * pb.n : pb.n;
    for (std::int64_t r = 0; r < rows; ++r) {
      const std::int64_t drone = r % pb.n;
      const double wmax = pb.params_of(drone).omega_max;
      for (int j = 0; j < 4; ++j) {
        const double w = static_cast<double>(pb.omega[4 * r + j]);
        // finite too: with the default omega_max = inf, w = inf would pass the range check
        if (!(std::isfinite(w) && w >= 0.0 && w <= wmax)) {
          std::ostringstream os;
          os << "omega: rotor " << (j + 1) << " of drone " << drone;
          if (pb.omega_per_step) os << " at step " << r / pb.n;
          os << " is " << w << " rad/s, it must be finite and in [0, " << wmax << "] (Params.omega_max)";
          fail(os.str());
        }
      }
    }
  }
  if (pb.feedback) {
    if (!pb.feedback->K.allFinite()) fail("the feedback gain K must be finite");
    if (!pb.feedback->x_ref.allFinite()) fail("x_ref must be finite");
    if (pb.feedback->x_ref_per_drone)
      for (std::int64_t i = 0; i < 12 * pb.n; ++i)
        if (!std::isfinite(pb.feedback->x_ref_per_drone[i])) fail("x_ref must be finite");
  }
}

/// Everything one chunk of W drones needs, set up once before the threads start.
template <class T, int W>
struct Chunk {
  using L = Lanes<T, W>;
  StateVector<L> x;
  RotorSpeeds<L> u;        ///< constant input, or the feedforward of the feedback law
  StateVector<L> x_ref;    ///< feedback only
  L theta_center;          ///< k pi with theta0 in (k pi - pi/2, k pi + pi/2): the singularity-free interval
  NewtonEuler<L> model;
  std::int64_t first;      ///< index of the first drone in this chunk
  int count;               ///< real drones in it (the rest of the lanes repeat the last one)
  explicit Chunk(const Params<L>& p) : model(p) {}
};

}  // namespace detail

/// rollout() with the lane width fixed at W.
template <class T, int W>
RolloutReport rollout_lanes(const RolloutProblem<T>& pb, const RolloutOptions& opt, T* x_final,
                            T* recorded = nullptr) {
  using L = Lanes<T, W>;
  using ChunkT = detail::Chunk<T, W>;
  detail::validate_problem(pb, opt);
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
    ChunkT ch(pl);
    ch.first = first;
    ch.count = count;
    for (int l = 0; l < W; ++l) {
      const std::int64_t i = drone(l);
      for (int j = 0; j < 12; ++j) ch.x[j][l] = pb.x0[12 * i + j];
      ch.theta_center[l] = T(kPi * std::nearbyint(static_cast<double>(pb.x0[12 * i + idx::theta]) / kPi));
      for (int j = 0; j < 4; ++j) {
        if (pb.omega && !pb.omega_per_step)
          ch.u[j][l] = pb.omega[4 * i + j];
        else  // per-step inputs are gathered in the loop; without omega the feedforward is hover
          ch.u[j][l] = T(hover_speed(pb.params_of(i)));
      }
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
      for (int j = 0; j < 12; ++j) out[12 * (ch.first + l) + j] = ch.x[j][l];
  };
  // Marks non-finite drones (each lane's first failure only; every drone has its own status slot,
  // so threads never write the same element).
  auto check_finite = [&](const ChunkT& ch, std::int64_t step) {
    for (int l = 0; l < ch.count; ++l) {
      bool finite = true;
      for (int j = 0; j < 12; ++j) finite = finite && std::isfinite(ch.x[j][l]);
      const auto i = static_cast<std::size_t>(ch.first + l);
      if (!finite && report.status[i] == DroneStatus::ok) {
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

  // One chunk, steps [s0, s1). The loop body is the single-drone code on lanes.
  auto run_chunk = [&](ChunkT& ch, std::int64_t s0, std::int64_t s1) noexcept {
    StateVector<L> x = ch.x;
    RotorSpeeds<L> u = ch.u;
    for (std::int64_t s = s0; s < s1; ++s) {
      if (per_step) {
        const T* w = pb.omega + 4 * (s * n + ch.first);
        for (int l = 0; l < W; ++l) {
          const int src = std::min(l, ch.count - 1);
          for (int j = 0; j < 4; ++j) u[j][l] = w[4 * src + j];
        }
      }
      // The control laws are the single-drone ones (control/lqr.hpp, control/pd.hpp) on lanes.
      RotorSpeeds<L> cmd;
      if (feedback)
        cmd = linear_feedback(K_l, ch.x_ref, per_step ? u : ch.u, fb_kind, ch.model.params().omega_max, x);
      if (pd) cmd = pd_rotor_speeds(ch.model.params(), pd_gains, pd_setpoint, x);
      const RotorSpeeds<L>& w_in = feedback || pd ? cmd : u;
      x = opt.method == Step::rk4 ? rk4_step(ch.model, x, w_in, h) : euler_step(ch.model, x, w_in, h);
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
      if (k_rec > 0 && (s + 1) % k_rec == 0) {
        ch.x = x;
        write_state(ch, recorded + ((s + 1) / k_rec) * n * 12);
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

/// Runs `opt.steps` fixed steps of `opt.method` for pb.n drones. Writes the final states to
/// x_final (n x 12) and, when opt.record_every > 0, the states 0, k, 2k, ... to `recorded`
/// (recorded_count(steps, k) x n x 12). Throws std::invalid_argument on bad input.
///
/// Lane width: kDefaultWidth<T>, except for batches of fewer than half of it, which run one drone per
/// lane vector (W = 1, the single-drone code): a chunk costs about W drones, so a batch of 1 would
/// otherwise pay W (up to 32) drone-steps per drone-step. Both widths run the same operations, so a
/// drone's result does not depend on the batch it is in, unless the unit lets the compiler fuse
/// a * b + c into FMAs (GCC's default with -mfma; the extension's kernels use -ffp-contract=off).
template <class T>
RolloutReport rollout(const RolloutProblem<T>& pb, const RolloutOptions& opt, T* x_final, T* recorded = nullptr) {
  constexpr int W = kDefaultWidth<T>;
  if (pb.n < W / 2) return rollout_lanes<T, 1>(pb, opt, x_final, recorded);
  return rollout_lanes<T, W>(pb, opt, x_final, recorded);
}

}  // namespace QUADCOPTER_BATCH_ISA_NS
}  // namespace quadcopter::batch
