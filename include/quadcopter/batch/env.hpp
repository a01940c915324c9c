#pragma once
// One action of N reinforcement-learning environments in one call: quadcopter::batch::env_step,
// the stepping of quadcopter.envs (python/quadcopter/envs/_core.py; docs/envs.md).
//
// Per action and environment: the action mapped to rotor speeds (with motors: the motors' command)
// or to a CTBR command, then `physics_per_action` RK4 steps of NewtonEulerQuaternion (EnvSpec::motors:
// WithMotors of it, models/motors.hpp) on SIMD lanes (the batch engine's layout,
// batch/rollout.hpp: the single-drone model on Lanes<T, W>, the quaternion projected back after
// every step, the rate loop of control/rate.hpp at every step), then the episode logic per drone in
// double: the step counter, the reference (a sum of sinusoids per axis), the observation, the
// reward and the episode's end. What the caller keeps between calls (state, parameter table,
// counters, reference coefficients) lives in its own arrays: nothing here has state.
//
// Trusted input: the parameter rows were validated when the episode began (validate_env_params,
// in the physics precision) and the actions are finite and in [-1, 1] (the Python core checks and
// clips them), so a call checks nothing per drone and allocates nothing once its threads start. (A
// chunk's lane model still runs its constructor's check; a row that fails it is reported with
// std::invalid_argument after the threads, never thrown through them.)
//
// Rows in `hold` (environments that were just reset: Gymnasium's next-step autoreset) are not
// stepped: their state and counter stay, and they report their reset observation with reward 0
// and every flag false. A chunk of lanes that holds only such rows does no physics, so a call
// with every row held is the observation of freshly reset environments.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "../control/rate.hpp"
#include "../integrate/fixed_step.hpp"
#include "../models/motors.hpp"
#include "../models/newton_euler_quaternion.hpp"
#include "../params.hpp"
#include "../quaternion.hpp"
#include "chunks.hpp"
#include "lanes.hpp"
#include "parallel.hpp"
#include "problem.hpp"

namespace quadcopter::batch {

/// One part of the observation: its name, its number of entries and the bound every entry is
/// clipped to (+-bound). env_observation_layout lists them in the order env_outcome writes them.
struct ObsSegment {
  const char* name;
  int size;
  double bound;
};

/// The bounds of the observation's positions, velocities [m, m/s] and body rates [rad/s]; the
/// reference errors get twice the first two. Only a drone far outside every task's arena reaches them.
inline constexpr double kObsPositionBound = 100.0, kObsVelocityBound = 100.0, kObsRateBound = 1000.0;

/// The observation of an environment, in order (`matrix`: the attitude as R_WB's 9 entries by rows,
/// else the quaternion qw qx qy qz). The one definition: env_outcome writes it, Python reads it.
inline std::array<ObsSegment, 6> env_observation_layout(bool matrix) noexcept {
  return {{{"position", 3, kObsPositionBound},
           {"velocity", 3, kObsVelocityBound},
           {matrix ? "rotation_matrix" : "quaternion", matrix ? 9 : 4, 1.0},
           {"body_rates", 3, kObsRateBound},
           {"position_error", 3, 2.0 * kObsPositionBound},
           {"velocity_error", 3, 2.0 * kObsVelocityBound}}};
}

/// What stays fixed over an environment's life (python: EnvConfig, Task, Reward, which take their
/// defaults from a default-constructed EnvSpec).
struct EnvSpec {
  bool ctbr = false;            ///< actions: false, normalised rotor speeds; true, collective thrust and body rates
  /// Physics: false, NewtonEulerQuaternion (13 states); true, WithMotors of it (17: the rotor speeds
  /// w1..w4 follow). With motors the rotor action is the motors' command: a normalised command
  /// u = (a + 1) / 2 when the drones have a command map (Params::motor_gain > 0: every row or none),
  /// else the commanded speed (a + 1) / 2 omega_max; the rate loop's speeds become their command.
  bool motors = false;
  bool matrix = false;          ///< observed attitude: false, qw qx qy qz; true, the 9 entries of R_WB by rows
  double dt = 1e-3;             ///< physics step [s]
  std::int64_t physics_per_action = 10;
  double control_hz = 100.0;    ///< actions per second: the reference's time is steps / control_hz
  std::int64_t max_steps = 500; ///< truncation: the episode ends after this many actions
  double max_rates[3] = {10.0, 10.0, 5.0};  ///< CTBR: body rates at |a| = 1 [rad/s]
  RateGains rate_gains;         ///< CTBR: the rate loop's k_w [1/s]
  double arena_low[3] = {-3.0, -3.0, 0.0}, arena_high[3] = {3.0, 3.0, 4.0};  ///< [m], world frame
  double position_scale = 0.5, velocity_weight = 0.05, rate_weight = 0.01, crash_penalty = 10.0;
  const float* obs_high = nullptr;  ///< obs_size() upper bounds; the observation is clipped to +-them
  int terms = 2;                ///< sinusoids per axis of the reference
  int threads = 0;              ///< <= 0: every hardware thread

  /// The state's entries per environment: the physics model's kStates (13, or 17 with motors).
  int state_size() const noexcept {
    using Q = NewtonEulerQuaternion<double>;
    return motors ? WithMotors<Q>::kStates : Q::kStates;
  }
  int obs_size() const noexcept {
    int n = 0;
    for (const ObsSegment& g : env_observation_layout(matrix)) n += g.size;
    return n;
  }
};

/// The N environments' arrays, owned by the caller (row-major).
template <class T>
struct EnvArrays {
  std::int64_t n = 0;
  T* x = nullptr;                  ///< n x EnvSpec::state_size() states, updated in place
  const double* params = nullptr;  ///< n_params x kParamCount, the columns in for_each_param order
  std::int64_t n_params = 1;       ///< 1 (every env the same drone) or n
  std::int64_t* steps = nullptr;   ///< n: actions taken in the episode, updated in place
  const double* center = nullptr;  ///< n x 3: reference = center + sum_k amp sin(freq t + phase) [m]
  const double* amp = nullptr;     ///< n x 3 x terms [m]
  const double* freq = nullptr;    ///< n x 3 x terms [rad/s]
  const double* phase = nullptr;   ///< n x 3 x terms [rad]
};

/// Where env_step writes, per environment (n rows each).
struct EnvOutputs {
  float* obs = nullptr;            ///< n x obs_size: position, velocity, attitude, body rates, reference errors
  double* reward = nullptr;
  double* position_error = nullptr;  ///< |p_ref - p| [m]
  std::uint8_t* terminated = nullptr;
  std::uint8_t* truncated = nullptr;
  std::uint8_t* crashed = nullptr;        ///< below the arena's floor
  std::uint8_t* out_of_bounds = nullptr;  ///< outside the arena's box, not through its floor
  std::uint8_t* diverged = nullptr;       ///< the state became non-finite: it keeps its pre-action value
};

/// Reference position p [m] and velocity v [m/s] (world frame) at time t [s] of an environment
/// whose coefficients start at center (3), amp, freq, phase (3 x terms each).
inline void env_reference(const double* center, const double* amp, const double* freq, const double* phase,
                          int terms, double t, double* p, double* v) noexcept {
  for (int a = 0; a < 3; ++a) {
    p[a] = center[a];
    v[a] = 0.0;
    for (int k = 0; k < terms; ++k) {
      const int j = a * terms + k;
      if (amp[j] == 0.0) continue;  // the fixed tasks: no trigonometry
      const double arg = freq[j] * t + phase[j];
      p[a] += amp[j] * std::sin(arg);
      v[a] += amp[j] * freq[j] * std::cos(arg);
    }
  }
}

inline namespace QUADCOPTER_BATCH_ISA_NS {  // per-level symbols (batch/isa.hpp)
namespace detail {

/// The column of field `name` in a parameter table (for_each_param order); kParamCount if none.
constexpr std::size_t param_column(std::string_view name) noexcept {
  for (std::size_t j = 0; j < kParamCount; ++j)
    if (name == kParamInfos[j].name) return j;
  return kParamCount;
}

/// The episode logic of environment i after its physics (see the file comment), in double.
template <class T>
void env_outcome(const EnvSpec& spec, const EnvArrays<T>& env, std::int64_t i, bool held, bool diverged,
                 const EnvOutputs& out) noexcept {
  using std::sqrt;
  if (!held) ++env.steps[i];
  double s[13];  // the rigid body's 13 states (with motors the rotor speeds follow them)
  for (int j = 0; j < 13; ++j) s[j] = static_cast<double>(env.x[spec.state_size() * i + j]);
  const std::int64_t c = 3 * spec.terms * i;
  double p_ref[3], v_ref[3];
  env_reference(env.center + 3 * i, env.amp + c, env.freq + c, env.phase + c, spec.terms,
                static_cast<double>(env.steps[i]) / spec.control_hz, p_ref, v_ref);
  double e_p[3], e_v[3], ep2 = 0.0, ev2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    e_p[a] = p_ref[a] - s[a];
    e_v[a] = v_ref[a] - s[3 + a];
    ep2 += e_p[a] * e_p[a];
    ev2 += e_v[a] * e_v[a];
  }
  // Observation: x y z, vx vy vz, attitude, p q r, e_p, e_v; each entry clipped to its bound.
  const int r = spec.matrix ? 9 : 4;
  float* o = out.obs + static_cast<std::int64_t>(spec.obs_size()) * i;
  const float* hi = spec.obs_high;
  // Entry by entry, straight into the output.
  auto put = [o, hi](int j, double value) { o[j] = std::clamp(static_cast<float>(value), -hi[j], hi[j]); };
  for (int j = 0; j < 6; ++j) put(j, s[j]);
  if (spec.matrix) {
    const Matrix3<double> R = quaternion_rotation_WB(Eigen::Map<const Eigen::Vector4d>(s + 6));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) put(6 + 3 * a + b, R(a, b));
  } else {
    for (int j = 0; j < 4; ++j) put(6 + j, s[6 + j]);
  }
  for (int j = 0; j < 3; ++j) {
    put(6 + r + j, s[10 + j]);
    put(9 + r + j, e_p[j]);
    put(12 + r + j, e_v[j]);
  }
  const double pos_err = sqrt(ep2);
  out.position_error[i] = pos_err;
  if (held) {  // a fresh episode: its reset observation, nothing else happened
    out.reward[i] = 0.0;
    out.terminated[i] = out.truncated[i] = out.crashed[i] = out.out_of_bounds[i] = out.diverged[i] = 0;
    return;
  }
  const bool crashed = s[2] < spec.arena_low[2];
  bool outside = false;
  for (int a = 0; a < 3; ++a) outside = outside || s[a] < spec.arena_low[a] || s[a] > spec.arena_high[a];
  const bool out_of_bounds = outside && !crashed;
  const bool terminated = crashed || out_of_bounds || diverged;
  const double rate = sqrt(s[10] * s[10] + s[11] * s[11] + s[12] * s[12]);
  out.reward[i] = terminated ? -spec.crash_penalty
                             : std::exp(-pos_err / spec.position_scale) - spec.velocity_weight * sqrt(ev2) -
                                   spec.rate_weight * rate;
  out.terminated[i] = terminated;
  out.truncated[i] = env.steps[i] >= spec.max_steps && !terminated;
  out.crashed[i] = crashed;
  out.out_of_bounds[i] = out_of_bounds;
  out.diverged[i] = diverged;
}

}  // namespace detail

/// Throws std::invalid_argument naming the row and field unless every row of the parameter table
/// (rows x kParamCount) is a valid Params (Params::validate), in double and, with `float_physics`,
/// also rounded to float (the lanes' models check them again in their precision: Izz = Ixx + Iyy in
/// double can break the triangle inequality in float). Called once per episode, not per action.
inline void validate_env_params(const double* table, std::int64_t rows, bool float_physics = false) {
  for (std::int64_t i = 0; i < rows; ++i) {
    try {
      const Params<double> p = detail::params_row(table, i);
      p.validate();
      if (float_physics) p.cast<float>().validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("parameters of environment " + std::to_string(i) +
                                  (float_physics ? " (in float32 physics)" : "") + ": " + e.what());
    }
  }
}

namespace detail {
/// Chunk-steps (one RK4 step of one chunk of lanes, about 0.2 us) below which env_step runs on the
/// calling thread: measured on the 2-core development machine, 16 environments x 10 steps took 19 us
/// on one thread and 36-50 us on two, 256 x 10 118 us and 85-89 us.
inline constexpr std::int64_t kMinSharedWork = 256;

/// env_step on the lanes model M (NewtonEulerQuaternion<L> or WithMotors of it).
template <class M, class T, int W>
void env_step_on(const EnvSpec& spec, const EnvArrays<T>& env, const double* actions, const std::uint8_t* hold,
                 const EnvOutputs& out) {
  using L = Lanes<T, W>;
  constexpr int kN = M::kStates;
  constexpr bool kMotors = has_command_map_v<M>;  // WithMotors: its input is the motors' command
  auto fail = [](const std::string& s) { throw std::invalid_argument("quadcopter::batch::env_step: " + s); };
  if (env.n <= 0) fail("needs at least one environment");
  if (!env.x || !env.params || !env.steps || !env.center || !env.amp || !env.freq || !env.phase || !actions ||
      !spec.obs_high || !out.obs || !out.reward || !out.position_error || !out.terminated || !out.truncated ||
      !out.crashed || !out.out_of_bounds || !out.diverged)
    fail("an array is null");
  if (!(env.n_params == 1 || env.n_params == env.n)) fail("n_params must be 1 or n");
  if (!(std::isfinite(spec.dt) && spec.dt > 0.0) || spec.physics_per_action < 0 ||
      !(std::isfinite(spec.control_hz) && spec.control_hz > 0.0) || spec.terms < 0)
    fail("dt and control_hz must be finite and > 0, physics_per_action and terms >= 0");
  spec.rate_gains.validate();

  const std::int64_t n = env.n, n_chunks = chunk_count<W>(n);
  const L h(static_cast<T>(spec.dt));
  constexpr std::size_t kColK = param_column("k"), kColOmegaMax = param_column("omega_max"),
                        kColGain = param_column("motor_gain");
  static_assert(kColK < kParamCount && kColOmegaMax < kParamCount && kColGain < kParamCount,
                "Params has fields k, omega_max and motor_gain");
  const bool shared = env.n_params == 1;
  // With motors: whether the command is normalised, one kind for every row (mixed_command_kinds).
  const bool normalised = kMotors && env.params[kColGain] > 0.0;
  if constexpr (kMotors) {
    const std::string mixed = mixed_command_kinds(
        env.n_params, [&](std::int64_t i) { return env.params[static_cast<std::int64_t>(kParamCount) * i + kColGain]; });
    if (!mixed.empty()) fail("params: " + mixed);
  }
  auto params_of = [&](std::int64_t i) { return params_row(env.params, shared ? 0 : i); };
  // A shared drone (n_params = 1, no randomisation): its lanes and model once per call, not per chunk.
  std::optional<M> shared_model;
  if (shared) shared_model.emplace(lane_params<T, W>(ChunkSpan{0, 1}, params_of));
  constexpr int kRates = body_rates_index_v<M>;

  // The physics steps of one action for one chunk: the hot loop.
  auto fly = [&](const M& model, typename M::State& x, const RotorSpeeds<L>& u, const L& thrust,
                 const Vector3<L>& w_cmd) noexcept QUADCOPTER_BATCH_HOT {
    for (std::int64_t s = 0; s < spec.physics_per_action; ++s) {
      RotorSpeeds<L> cmd = u;
      if (spec.ctbr) {  // the rate loop at every physics step, from the current body rates
        const Vector3<L> w_B = x.template segment<3>(kRates);
        cmd = input_for_speeds(model, rate_rotor_speeds(model.params(), spec.rate_gains, thrust, w_cmd, w_B));
      }
      x = rk4_step(model, x, cmd, h);
      model.normalize_state(x);  // back onto |q| = 1, as simulate()'s fixed-step loop does
    }
  };
  std::atomic<std::int64_t> bad_row{-1};  // a chunk whose lanes' model refused its rows
  auto run_chunk = [&](std::int64_t c) noexcept {
    const ChunkSpan span = chunk_span<W>(c, n);
    const std::int64_t first = span.first;
    const int count = span.count;
    auto held = [&](std::int64_t i) { return hold != nullptr && hold[i] != 0; };
    bool active = false;
    for (int l = 0; l < count; ++l) active = active || !held(first + l);
    bool diverged[W] = {};
    if (active && spec.physics_per_action > 0) {
      typename M::State x;
      RotorSpeeds<L> u;
      L thrust;
      Vector3<L> w_cmd;
      for (int l = 0; l < W; ++l) {  // lane l: its drone (the padding lanes repeat the last drone)
        const std::int64_t i = span.drone(l);
        for (int j = 0; j < kN; ++j) x[j][l] = env.x[kN * i + j];
        const double* a = actions + 4 * i;
        const double* row = env.params + static_cast<std::int64_t>(kParamCount) * (shared ? 0 : i);
        const double k = row[kColK], w_max = row[kColOmegaMax];
        // CTBR: thrust (a0 + 1) / 2 of the most the rotors give, 4 k omega_max^2 [N], and body rates;
        // rotor speeds: omega_j = (a_j + 1) / 2 omega_max (a command map's motors: u_j = (a_j + 1) / 2).
        // The other command's lanes stay 0.
        thrust[l] = static_cast<T>(spec.ctbr ? 0.5 * (a[0] + 1.0) * 4.0 * k * w_max * w_max : 0.0);
        for (int j = 0; j < 3; ++j) w_cmd[j][l] = static_cast<T>(spec.ctbr ? a[1 + j] * spec.max_rates[j] : 0.0);
        const double scale = normalised ? 1.0 : w_max;
        for (int j = 0; j < 4; ++j) u[j][l] = static_cast<T>(spec.ctbr ? 0.0 : 0.5 * (a[j] + 1.0) * scale);
      }
      // One drone for the whole batch: its lanes were filled once per call; else each lane its row.
      std::optional<M> own;
      if (!shared) {
        try {  // rows validated at the episode's start cannot fail here; a caller that skipped it can
          own.emplace(lane_params<T, W>(span, params_of));
        } catch (const std::invalid_argument&) {
          bad_row.store(first, std::memory_order_relaxed);
          return;
        }
      }
      fly(shared ? *shared_model : *own, x, u, thrust, w_cmd);
      for (int l = 0; l < count; ++l) {
        const std::int64_t i = first + l;
        if (held(i)) continue;
        if (!lane_finite(x, l)) {
          diverged[l] = true;  // the state keeps its pre-action value
          continue;
        }
        for (int j = 0; j < kN; ++j) env.x[kN * i + j] = x[j][l];
      }
    }
    for (int l = 0; l < count; ++l) env_outcome(spec, env, first + l, held(first + l), diverged[l], out);
  };

  // The threads: a call is a few hundred microseconds, so they are the process's pool (parallel.hpp),
  // not started per call; and one thread for a call whose work is below kMinSharedWork chunk-steps
  // (about 50 us), which a second thread's wake-up and hand-over would not repay.
  const bool small = n_chunks * std::max<std::int64_t>(1, spec.physics_per_action) < kMinSharedWork;
  const ThreadPlan plan(n_chunks, small ? 1 : spec.threads);
  run_shares_pooled(plan.threads, [&](int share) noexcept {
    for (std::int64_t c = plan.begin(share); c < plan.end(share); ++c) run_chunk(c);
  });
  const std::int64_t bad = bad_row.load();
  if (bad >= 0)
    fail("the parameters of environments " + std::to_string(bad) + ".." + std::to_string(std::min(n, bad + W) - 1) +
         " are not valid in this precision (validate_env_params at the episode's start); those were not stepped");
}
}  // namespace detail

/// One action of every environment (see the file comment): actions n x 4 in [-1, 1], hold n flags
/// (null: none held); env.x holds spec.state_size() values per environment. Throws
/// std::invalid_argument only for missing arrays, a bad spec or (with motors) rows that mix kinds of command.
template <class T, int W = kDefaultWidth<T>>
void env_step(const EnvSpec& spec, const EnvArrays<T>& env, const double* actions, const std::uint8_t* hold,
              const EnvOutputs& out) {
  using Q = NewtonEulerQuaternion<Lanes<T, W>>;
  if (spec.motors)
    detail::env_step_on<WithMotors<Q>, T, W>(spec, env, actions, hold, out);
  else
    detail::env_step_on<Q, T, W>(spec, env, actions, hold, out);
}

}  // namespace QUADCOPTER_BATCH_ISA_NS
}  // namespace quadcopter::batch
