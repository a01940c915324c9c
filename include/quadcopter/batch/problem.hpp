#pragma once
// The batched engine's problem, options and report (quadcopter::batch::rollout, rollout.hpp): what
// a caller fills in, what comes back, and the check of every argument before anything runs.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "../control/lqr.hpp"
#include "../control/pd.hpp"
#include "../control/rate.hpp"
#include "../disturbance/wind.hpp"
#include "../models/concept.hpp"
#include "../params.hpp"
#include "../rotation.hpp"
#include "../state.hpp"
#include "chunks.hpp"
#include "isa.hpp"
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

// Drive modes: what sets every drone's rotors at every step, one alternative of Drive each (the
// arguments that exclude each other cannot be given together). Each alternative's lanes and step
// are its overloads in rollout.hpp (detail::LaneDrive).

/// Rotor speeds [rad/s] held over the whole rollout: n x 4, row-major.
template <class T>
struct ConstantSpeeds {
  const T* omega = nullptr;
};

/// One set of rotor speeds [rad/s] per step: steps x n x 4, row-major.
template <class T>
struct PerStepSpeeds {
  const T* omega = nullptr;
};

/// In-loop linear state feedback: the law of LqrController (control/lqr.hpp, linear_feedback) on
/// every drone, recomputed at the start of every step (zero-order hold, like simulate() with
/// control_dt = dt): omega = omega_ff - K (x - x_ref) (or its squared-speed form), the yaw error
/// wrapped, clipped to [0, omega_max] of each drone. omega_ff is `feedforward` when given (n x 4,
/// or steps x n x 4 with feedforward_per_step), else each drone's hover speed sqrt(m g / 4 k).
/// 12-state (Euler-angle) models only.
template <class T>
struct LinearFeedback {
  Eigen::Matrix<double, 4, 12> K = Eigen::Matrix<double, 4, 12>::Zero();
  InputKind kind = InputKind::rotor_speeds;
  StateVector<double> x_ref = StateVector<double>::Zero();  ///< shared reference state
  const T* x_ref_per_drone = nullptr;  ///< n x 12, row-major: one reference per drone (overrides x_ref)
  const T* feedforward = nullptr;      ///< rotor speeds [rad/s]; null: each drone's hover speed
  bool feedforward_per_step = false;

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

/// In-loop body-rate control (collective thrust and body rates, CTBR): the law of control/rate.hpp
/// (rate_rotor_speeds: feedback linearisation of Euler's equation, then the best-feasible
/// allocation) on every drone with its own Params, recomputed at the start of every step from the
/// drone's body rates; the command is held over the whole rollout. Any model of the batch: both
/// end their state with the body rates p q r.
template <class T>
struct RateLoop {
  RateGains gains;
  const T* command = nullptr;  ///< n x 4, row-major: collective thrust [N] (clipped to [0, 4 k omega_max^2]), p q r [rad/s]
};

/// The drive of a rollout. PdController: in-loop PD, the law of that controller (control/pd.hpp,
/// pd_rotor_speeds: eq. 23 and the best-feasible allocation) with its gains and set point and each
/// drone's own Params (when RolloutProblem::params is null, the controller's); 12-state models only.
template <class T>
using Drive = std::variant<ConstantSpeeds<T>, PerStepSpeeds<T>, LinearFeedback<T>, PdController, RateLoop<T>>;

/// Drive modes whose law reads the 12-component Euler state (x y z vx vy vz phi theta psi p q r).
template <class D>
inline constexpr bool takes_euler_state_v = false;
template <class T>
inline constexpr bool takes_euler_state_v<LinearFeedback<T>> = true;
template <>
inline constexpr bool takes_euler_state_v<PdController> = true;

template <class T>
bool takes_euler_state(const Drive<T>& d) noexcept {
  return std::visit([](const auto& a) { return takes_euler_state_v<std::decay_t<decltype(a)>>; }, d);
}

template <class T>
struct RolloutProblem {
  std::int64_t n = 0;            ///< number of drones
  const T* x0 = nullptr;         ///< n x Model::kStates (12: NewtonEuler, 13: NewtonEulerQuaternion), row-major
  Drive<T> drive;                ///< what sets the rotors (default: ConstantSpeeds, its omega still to give)
  const Params<double>* params = nullptr;  ///< n_params = 1 (shared) or n (per drone); null = defaults
  std::int64_t n_params = 1;
  /// Time-varying wind (disturbance/wind.hpp: a Sum of Constant, Gust, Dryden), world frame, on top
  /// of each drone's constant Params wind: n_wind = 1 (shared by every drone) or n (drone i flies
  /// wind[i], e.g. a Dryden realisation of its own seed); null: none. Evaluated at each stage's
  /// time t = opt.t0 + s dt (+ h/2, + h), exactly as WithWind (models/with_wind.hpp) flies one drone.
  const wind::Sum* wind = nullptr;
  std::int64_t n_wind = 1;

  /// Parameters of drone i.
  Params<double> params_of(std::int64_t i) const {
    if (params) return params[n_params == 1 ? 0 : i];
    const PdController* pd = std::get_if<PdController>(&drive);
    return pd ? pd->params() : Params<double>{};
  }
};

struct RolloutOptions {
  double dt = 1e-3;             ///< step [s], > 0
  std::int64_t steps = 0;       ///< number of steps, >= 0
  Step method = Step::rk4;
  std::int64_t record_every = 0;  ///< > 0: record states 0, k, 2k, ... (steps / k + 1 of them)
  double t0 = 0.0;              ///< time of x0 [s], finite: the clock of RolloutProblem::wind (step s starts at t0 + s dt)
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

// The helpers below are compiled into each level's kernels: per-level symbols (batch/isa.hpp).
inline namespace QUADCOPTER_BATCH_ISA_NS {
namespace detail {

/// One callable of several lambdas: a std::visit with one overload per drive mode.
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

/// The in-loop feedback laws (linear_feedback, pd_rotor_speeds) read the 12-component Euler state
/// x y z vx vy vz phi theta psi p q r: a model whose State is StateVector takes them.
template <class M>
inline constexpr bool takes_euler_laws_v = std::is_same_v<typename M::State, StateVector<typename M::Scalar>>;

/// Where state `name` sits in M's kStateNames (-1: nowhere).
template <class M>
constexpr int state_index_v(std::string_view name) noexcept {
  for (std::size_t i = 0; i < M::kStateNames.size(); ++i)
    if (name == M::kStateNames[i]) return static_cast<int>(i);
  return -1;
}

/// Where the body rates p q r start in M's state, read from its state names (NewtonEuler 9,
/// NewtonEulerQuaternion 10, either with motors too: the rotor speeds follow the rates).
template <class M>
inline constexpr int body_rates_index_v = state_index_v<M>("p");
template <class M>
inline constexpr bool has_body_rates_v = body_rates_index_v<M> >= 0 && state_index_v<M>("q") == body_rates_index_v<M> + 1 &&
                                         state_index_v<M>("r") == body_rates_index_v<M> + 2;

/// The model input that commands rotor speeds w: w itself, or a motored model's command for them
/// (WithMotors::command_for_speeds: the normalised command of its command map), as simulate() gives
/// a speed-output controller's command to a motored model.
template <class M, class U>
QUADCOPTER_ALWAYS_INLINE U input_for_speeds(const M& model, const U& w) noexcept {
  if constexpr (has_command_map_v<M>)
    return model.command_for_speeds(w);
  else
    return w;
}

/// The per-lane singularity check reads theta at idx::theta: the ZYX Euler models (has_singularity_v).
template <class M>
inline constexpr bool checks_euler_singularity_v = has_singularity_v<M>;

template <class S, class T>  // S: the single-drone model type, e.g. NewtonEuler<double> (its own state checks)
void validate_problem(const RolloutProblem<T>& pb, const RolloutOptions& opt) {
  constexpr int kN = S::kStates;
  auto fail = [](const std::string& s) { throw std::invalid_argument("quadcopter::batch::rollout: " + s); };
  if (pb.n <= 0) fail("the batch needs at least one drone (n = " + std::to_string(pb.n) + ")");
  if (!pb.x0) fail("x0 is null");
  if (!(std::isfinite(opt.dt) && opt.dt > 0.0)) {
    std::ostringstream os;
    os << "dt = " << opt.dt << " must be finite and > 0";
    fail(os.str());
  }
  if (opt.steps < 0) fail("steps = " + std::to_string(opt.steps) + " must be >= 0");
  if (!std::isfinite(opt.t0)) fail("t0 must be finite");
  if (pb.wind && !(pb.n_wind == 1 || pb.n_wind == pb.n))
    fail("n_wind = " + std::to_string(pb.n_wind) + " must be 1 or n = " + std::to_string(pb.n));
  if (opt.record_every < 0) fail("record_every = " + std::to_string(opt.record_every) + " must be >= 0");
  if (opt.block_steps < 0) fail("block_steps must be >= 0");
  if (!takes_euler_laws_v<S> && takes_euler_state(pb.drive))
    fail("the in-loop feedback and PD laws take the 12-component Euler-angle state (x y z vx vy vz phi theta psi "
         "p q r); this model's state has " + std::to_string(kN) + " components: give rotor speeds (omega, "
         "constant or per step) instead");
  auto need_omega = [&](const T* omega) {
    if (!omega) fail("omega is null and there is no controller");
  };
  std::visit(Overloaded{[&](const ConstantSpeeds<T>& d) { need_omega(d.omega); },
                        [&](const PerStepSpeeds<T>& d) { need_omega(d.omega); },
                        [](const LinearFeedback<T>&) {}, [](const PdController&) {},
                        [&](const RateLoop<T>& d) {
                          try {
                            d.gains.validate();
                          } catch (const std::invalid_argument& e) {
                            fail(e.what());
                          }
                          if (!d.command) fail("the rate loop's command is null");
                          for (std::int64_t i = 0; i < 4 * pb.n; ++i)
                            if (!std::isfinite(static_cast<double>(d.command[i]))) {
                              std::ostringstream os;
                              os << "rate command of drone " << i / 4 << ": " << (i % 4 == 0 ? "thrust" : "body rate")
                                 << " = " << d.command[i] << " must be finite";
                              fail(os.str());
                            }
                        }},
             pb.drive);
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
  if constexpr (has_command_map_v<S>) {
    const std::string mixed = mixed_command_kinds(np, [&](std::int64_t i) { return pb.params[i].motor_gain; });
    if (!mixed.empty()) fail("params: " + mixed);
  }
  auto check_state = [&](const S* model, std::int64_t i) {  // model: only with has_validate_state_v
    const T* x = pb.x0 + kN * i;
    for (int j = 0; j < kN; ++j)
      if (!std::isfinite(x[j])) {
        std::ostringstream os;
        os << "x0[" << i << ", " << j << "] = " << x[j] << " must be finite";
        fail(os.str());
      }
    if constexpr (checks_euler_singularity_v<S>) {
      if (!(std::abs(std::cos(static_cast<double>(x[idx::theta]))) > kEulerSingularityCos))
        fail("x0[" + std::to_string(i) + "] is at the ZYX Euler singularity (theta = +-90 deg)");
    }
    if constexpr (has_validate_state_v<S>) {  // e.g. a unit quaternion within the model's tolerance
      typename S::State xs;
      for (int j = 0; j < kN; ++j) xs[j] = static_cast<double>(x[j]);
      try {
        model->validate_state(xs);
      } catch (const std::invalid_argument& e) {
        fail("x0[" + std::to_string(i) + "] (drone " + std::to_string(i) + "): " + e.what());
      }
    }
    static_cast<void>(model);
  };
  if constexpr (has_validate_state_v<S>) {  // the model's own check, with each drone's parameters
    if (pb.params && pb.n_params == pb.n && pb.n > 1) {
      for (std::int64_t i = 0; i < pb.n; ++i) {
        const S model(pb.params_of(i));
        check_state(&model, i);
      }
    } else {
      const S shared(pb.params_of(0));
      for (std::int64_t i = 0; i < pb.n; ++i) check_state(&shared, i);
    }
  } else {
    for (std::int64_t i = 0; i < pb.n; ++i) check_state(nullptr, i);
  }
  // A motored model's input is a command its motors saturate: finite is all it must be.
  constexpr bool kCommand = saturates_input_v<S>;
  auto check_speeds = [&](const T* omega, bool per_step) {
    const std::int64_t rows = per_step ? opt.steps * pb.n : pb.n;
    for (std::int64_t r = 0; r < rows; ++r) {
      const std::int64_t drone = r % pb.n;
      const double wmax = kCommand ? 0.0 : pb.params_of(drone).omega_max;
      for (int j = 0; j < 4; ++j) {
        const double w = static_cast<double>(omega[4 * r + j]);
        // finite too: with the default omega_max = inf, w = inf would pass the range check
        if (!(std::isfinite(w) && (kCommand || (w >= 0.0 && w <= wmax)))) {
          std::ostringstream os;
          os << "omega: " << (kCommand ? "command " : "rotor ") << (j + 1) << " of drone " << drone;
          if (per_step) os << " at step " << r / pb.n;
          os << " is " << w;
          if (kCommand)
            os << ", it must be finite";
          else
            os << " rad/s, it must be finite and in [0, " << wmax << "] (Params.omega_max)";
          fail(os.str());
        }
      }
    }
  };
  std::visit(Overloaded{[&](const ConstantSpeeds<T>& d) { check_speeds(d.omega, false); },
                        [&](const PerStepSpeeds<T>& d) { check_speeds(d.omega, true); },
                        [&](const LinearFeedback<T>& d) {
                          if (d.feedforward) check_speeds(d.feedforward, d.feedforward_per_step);
                          if (!d.K.allFinite()) fail("the feedback gain K must be finite");
                          if (!d.x_ref.allFinite()) fail("x_ref must be finite");
                          if (d.x_ref_per_drone)
                            for (std::int64_t i = 0; i < 12 * pb.n; ++i)
                              if (!std::isfinite(d.x_ref_per_drone[i])) fail("x_ref must be finite");
                        },
                        [](const PdController&) {}, [](const RateLoop<T>&) {}},
             pb.drive);
}

}  // namespace detail
}  // namespace QUADCOPTER_BATCH_ISA_NS

}  // namespace quadcopter::batch
