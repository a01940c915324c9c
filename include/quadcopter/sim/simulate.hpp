#pragma once
// Simulation loop: integrate a model from x0 over [0, t_final] with rotor speeds from any input
// source u(t, x) (a constant, a Schedule, a controller, a Python callable through the bindings).
//
// Methods. euler and rk4 take fixed steps of dt. rk45 (Dormand-Prince 5(4), integrate/rk45.hpp) and
// cvode-bdf / cvode-adams (SUNDIALS CVODE, integrate/cvode.hpp; only when QUADCOPTER_HAS_CVODE is
// defined, i.e. with the CMake target quadcopter::cvode) choose their own steps to meet rtol/atol;
// for them dt is the output interval: the samples are on the same grid 0, dt, 2 dt, ..., t_final as
// a fixed-step run, interpolated from the solver's dense output (dt = 0: one sample per accepted
// step; t_eval: exactly those times).
//
// Input: a zero-order hold. The input is sampled at update times and held until the next one:
//   - fixed-step methods: at the start of every step (every control_dt if that is a multiple of dt);
//   - variable-step methods: at t = 0, at every multiple of control_dt and at the input's own
//     breakpoints (a Schedule's times, see input_breakpoints). control_dt = 0 means "dt" for an
//     input without breakpoints (a feedback law: sampled where a fixed-step run of the same dt
//     samples it) and "no periodic update" for an input with breakpoints (a Schedule, a
//     ConstantInput). control_dt = inf holds the first sample. The solver stops exactly at each
//     update time and, if the sampled value changed, restarts there (CVodeReInit, or a fresh RK45
//     stage), so it never integrates across a jump. An unchanged sample costs no restart.
//
// Events: g(t, x) = 0 (Event), located on the RK45 dense output or by CVODE's root finding
// (CVodeRootInit); a terminal event ends the run there with Status::event.
//
// Errors at this boundary: bad options throw std::invalid_argument before anything runs; problems
// met during the run (an infeasible rotor command, a non-finite state, the Euler singularity at
// theta = +-90 deg, too much work, a solver failure) stop the loop and are reported through
// Trajectory::status and ::message, with every sample up to that point kept (and the state reached
// as the last sample).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "../integrate/fixed_step.hpp"
#include "../integrate/rk45.hpp"
#include "../rotation.hpp"
#include "../scalar.hpp"
#include "../state.hpp"
#include "schedule.hpp"

#if defined(QUADCOPTER_HAS_CVODE) && QUADCOPTER_HAS_CVODE
#include "../integrate/cvode.hpp"
#define QUADCOPTER_CVODE_ENABLED 1
#else
#define QUADCOPTER_CVODE_ENABLED 0
#endif

namespace quadcopter {

/// True when this translation unit was built with SUNDIALS CVODE (target quadcopter::cvode).
inline constexpr bool kHasCvode = QUADCOPTER_CVODE_ENABLED != 0;

enum class Method { euler, rk4, rk45, cvode_bdf, cvode_adams };

inline const char* to_string(Method m) noexcept {
  switch (m) {
    case Method::euler: return "euler";
    case Method::rk4: return "rk4";
    case Method::rk45: return "rk45";
    case Method::cvode_bdf: return "cvode-bdf";
    case Method::cvode_adams: return "cvode-adams";
  }
  return "?";
}
/// "euler", "rk4", "rk45", "cvode-bdf", "cvode-adams"; "cvode" is "cvode-bdf".
inline Method method_from_string(const std::string& name) {
  if (name == "euler") return Method::euler;
  if (name == "rk4") return Method::rk4;
  if (name == "rk45") return Method::rk45;
  if (name == "cvode-bdf" || name == "cvode") return Method::cvode_bdf;
  if (name == "cvode-adams") return Method::cvode_adams;
  throw std::invalid_argument("unknown integration method '" + name +
                              "'; valid methods: euler, rk4, rk45, cvode-bdf, cvode-adams (cvode = cvode-bdf)");
}
inline constexpr bool is_variable_step(Method m) noexcept { return m != Method::euler && m != Method::rk4; }
inline constexpr bool is_cvode(Method m) noexcept { return m == Method::cvode_bdf || m == Method::cvode_adams; }

/// Newton matrix of the CVODE methods: exact (AutoDiff of the model) or CVODE's difference quotients.
enum class Jacobian { exact, finite_difference };
inline const char* to_string(Jacobian j) noexcept { return j == Jacobian::exact ? "exact" : "fd"; }
inline Jacobian jacobian_from_string(const std::string& name) {
  if (name == "exact") return Jacobian::exact;
  if (name == "fd") return Jacobian::finite_difference;
  throw std::invalid_argument("unknown jacobian '" + name + "'; valid: exact, fd");
}

/// An event g(t, x) = 0, e.g. ground contact z = 0. Located by the variable-step methods.
struct Event {
  using StateRef = Eigen::Ref<const Eigen::VectorXd>;
  std::string name;
  std::function<double(double t, const StateRef& x)> g;
  int direction = 0;     ///< +1: only where g increases through 0; -1: only where it decreases; 0: both
  bool terminal = true;  ///< stop the run at the event

  /// x[state_index] = value, e.g. crossing("ground", idx::z, 0.0, -1).
  static Event crossing(std::string name, int state_index, double value, int direction = 0, bool terminal = true) {
    if (state_index < 0 || state_index >= kStateSize)
      throw std::invalid_argument("Event::crossing: state index " + std::to_string(state_index) +
                                  " is outside [0, " + std::to_string(kStateSize) + ")");
    Event e;
    e.name = std::move(name);
    e.g = [state_index, value](double, const StateRef& x) { return x[state_index] - value; };
    e.direction = direction;
    e.terminal = terminal;
    return e;
  }
};

/// How the input u(t, x) is evaluated: sampled at update times and held (zero-order hold), or
/// continuously inside the right-hand side, at every stage of the integrator (as the papers do;
/// fixed-step methods only, and the input must be a pure function of (t, x)).
enum class ControlMode { sampled, continuous };
inline const char* to_string(ControlMode c) noexcept { return c == ControlMode::sampled ? "sampled" : "continuous"; }
inline ControlMode control_mode_from_string(const std::string& name) {
  if (name == "sampled" || name == "zoh") return ControlMode::sampled;
  if (name == "continuous") return ControlMode::continuous;
  throw std::invalid_argument("unknown control mode '" + name + "'; valid: sampled (= zoh), continuous");
}

struct SimulateOptions {
  double t_final = 1.0;    ///< end time [s], >= 0; the run starts at t = 0
  double dt = 1e-3;        ///< fixed-step methods: the step [s], > 0, the last one shortened to land on
                           ///< t_final; variable-step methods: the output interval [s], >= 0 (0: every step)
  Method method = Method::rk4;
  int record_every = 1;    ///< keep every k-th sample (the first and last samples are always kept)

  // Variable-step methods (rk45, cvode-*) only.
  double rtol = 1e-6;              ///< relative tolerance, >= 1e-14
  double atol = 1e-9;              ///< absolute tolerance, > 0 (all states)...
  std::vector<double> atol_state;  ///< ... or one per state (n_states values, > 0) when not empty
  long max_steps = 1000000;        ///< accepted steps over the whole run, >= 1
  double max_step = std::numeric_limits<double>::infinity();  ///< largest step [s], > 0
  double first_step = 0.0;         ///< first step [s]; 0: automatic
  std::vector<double> t_eval;      ///< output times (increasing, in [0, t_final]); replaces the dt grid
  double control_dt = 0.0;         ///< zero-order-hold period [s] (see the file comment); >= 0 or inf
  ControlMode control = ControlMode::sampled;  ///< continuous: euler / rk4 only, control_dt = 0
  Jacobian jacobian = Jacobian::exact;  ///< CVODE only
  std::vector<Event> events;
};

enum class Status {
  success,            ///< reached t_final
  infeasible_input,   ///< a rotor command outside [0, omega_max]
  non_finite_state,
  euler_singularity,
  event,              ///< stopped at a terminal event (a normal end: ok() is true)
  too_much_work,      ///< max_steps taken before t_final
  step_too_small,     ///< the step size underflowed (RK45)
  solver_error,       ///< CVODE failed (error-test or convergence failures, ...); message names the flag
};

inline const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::success: return "success";
    case Status::infeasible_input: return "infeasible_input";
    case Status::non_finite_state: return "non_finite_state";
    case Status::euler_singularity: return "euler_singularity";
    case Status::event: return "event";
    case Status::too_much_work: return "too_much_work";
    case Status::step_too_small: return "step_too_small";
    case Status::solver_error: return "solver_error";
  }
  return "?";
}

/// Integrator counters of a run. Fixed-step methods fill steps, rhs_evals and input_updates.
struct SolverStats {
  long steps = 0;               ///< accepted steps
  long rhs_evals = 0;           ///< right-hand-side evaluations, all included
  long rhs_evals_jacobian = 0;  ///< ... of which for difference-quotient Jacobians (CVODE, jacobian = fd)
  long jac_evals = 0;           ///< Jacobian evaluations (CVODE)
  long err_test_fails = 0;      ///< rejected steps: local error test failures
  long nonlin_iters = 0;        ///< Newton iterations (CVODE)
  long nonlin_conv_fails = 0;   ///< Newton convergence failures (CVODE)
  long lin_setups = 0;          ///< Newton matrix set-ups (CVODE)
  long root_evals = 0;          ///< evaluations of the event functions
  long input_updates = 0;       ///< input samples (zero-order-hold updates), t = 0 included
  long reinits = 0;             ///< solver restarts at input updates whose sample changed
};

/// An event located during a run.
struct EventHit {
  int index = 0;       ///< position in SimulateOptions::events
  std::string name;
  double t = 0.0;      ///< [s]
  int direction = 0;   ///< +1: g increased through 0, -1: decreased
  StateVector<double> x = StateVector<double>::Zero();
};

/// Samples of a run: t (n), x (n x 12, row-major like NumPy), u (n x 4) = input applied from t on
/// (the last row repeats the final input).
template <class Scalar>
struct Trajectory {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> t;
  Eigen::Matrix<Scalar, Eigen::Dynamic, kStateSize, Eigen::RowMajor> x;
  Eigen::Matrix<Scalar, Eigen::Dynamic, kInputSize, Eigen::RowMajor> u;
  Status status = Status::success;
  std::string message;
  long steps = 0;  ///< integration steps taken (accepted)
  SolverStats stats;
  std::vector<EventHit> events;
  /// Reached t_final, or stopped at a terminal event.
  bool ok() const noexcept { return status == Status::success || status == Status::event; }
};

/// A constant input: needs no zero-order-hold updates with the variable-step methods.
template <class InputT>
struct ConstantInput {
  InputT value;
  template <class T, class X>
  InputT operator()(const T&, const X&) const noexcept { return value; }
  const std::vector<double>& breakpoints() const noexcept {
    static const std::vector<double> none;
    return none;
  }
};
template <class InputT>
ConstantInput<InputT> constant_input(const InputT& u) { return ConstantInput<InputT>{u}; }

/// Breakpoints of a piecewise-constant-in-time input: the times where it may jump. A Schedule's
/// are its times; any input type can declare its own with a member breakpoints(). Inputs without
/// breakpoints are treated as feedback laws (sampled every control_dt).
template <class S>
const std::vector<S>& input_breakpoints(const Schedule<S>& s) noexcept { return s.times(); }
template <class Fn>
auto input_breakpoints(const Fn& fn) noexcept(noexcept(fn.breakpoints())) -> decltype(fn.breakpoints()) {
  return fn.breakpoints();
}
namespace detail {
template <class Fn, class = void>
struct has_breakpoints : std::false_type {};
template <class Fn>
struct has_breakpoints<Fn, std::void_t<decltype(input_breakpoints(std::declval<const Fn&>()))>> : std::true_type {};
}  // namespace detail
template <class Fn>
inline constexpr bool has_input_breakpoints_v = detail::has_breakpoints<std::decay_t<Fn>>::value;

/// Throws std::invalid_argument with a clear message when options are unusable.
inline void validate_options(const SimulateOptions& opt) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("simulate: " + what); };
  const bool variable = is_variable_step(opt.method);
  if (variable ? !(std::isfinite(opt.dt) && opt.dt >= 0.0) : !(std::isfinite(opt.dt) && opt.dt > 0.0)) {
    std::ostringstream os;
    os << (variable ? "output interval dt = " : "step dt = ") << opt.dt
       << (variable ? " must be finite and >= 0 (0: a sample per step)" : " must be finite and > 0");
    fail(os.str());
  }
  if (!(std::isfinite(opt.t_final) && opt.t_final >= 0.0)) {
    std::ostringstream os;
    os << "t_final = " << opt.t_final << " must be finite and >= 0";
    fail(os.str());
  }
  if (opt.record_every < 1) fail("record_every must be >= 1");
  if (opt.dt > 0.0 && opt.t_final / opt.dt > 1e10) fail("t_final / dt exceeds 1e10 steps");
  if (!(opt.control_dt >= 0.0)) fail("control_dt must be >= 0 (0: see the docs; inf: hold the first sample)");
  if (opt.control == ControlMode::continuous) {
    if (variable)
      fail(std::string("continuous control evaluation needs a fixed-step method (euler, rk4), not ") +
           to_string(opt.method) + "; with variable-step methods the input is sampled every control_dt");
    if (opt.control_dt != 0.0) fail("continuous control evaluation has no control_dt (set control_dt = 0)");
  }
  if (!variable) {
    if (!opt.events.empty() || !opt.t_eval.empty())
      fail(std::string("events and t_eval need a variable-step method (rk45, cvode-bdf, cvode-adams), not ") +
           to_string(opt.method));
    if (opt.control_dt > 0.0 && std::isfinite(opt.control_dt)) {
      const double m = std::round(opt.control_dt / opt.dt);
      if (m < 1.0 || std::abs(m * opt.dt - opt.control_dt) > 1e-9 * opt.control_dt)
        fail("with a fixed-step method control_dt must be a whole multiple of dt");
    }
    return;
  }
  if (is_cvode(opt.method) && !kHasCvode)
    fail(std::string("method ") + to_string(opt.method) +
         " needs SUNDIALS CVODE, but this build has none (CMake found no SUNDIALS; install it, e.g. "
         "libsundials-dev, and link quadcopter::cvode, which defines QUADCOPTER_HAS_CVODE)");
  if (!(std::isfinite(opt.rtol) && opt.rtol >= 1e-14 && opt.rtol < 1.0)) {
    std::ostringstream os;
    os << "rtol = " << opt.rtol << " must be finite and in [1e-14, 1)";
    fail(os.str());
  }
  auto check_atol = [&](double a, const std::string& what) {
    if (!(std::isfinite(a) && a > 0.0)) {
      std::ostringstream os;
      os << what << " = " << a << " must be finite and > 0";
      fail(os.str());
    }
  };
  if (opt.atol_state.empty()) check_atol(opt.atol, "atol");
  for (std::size_t i = 0; i < opt.atol_state.size(); ++i) check_atol(opt.atol_state[i], "atol[" + std::to_string(i) + "]");
  if (opt.max_steps < 1) fail("max_steps must be >= 1");
  if (!(opt.max_step > 0.0)) fail("max_step must be > 0 (inf: no limit)");
  if (!(std::isfinite(opt.first_step) && opt.first_step >= 0.0)) fail("first_step must be finite and >= 0 (0: automatic)");
  for (std::size_t i = 0; i < opt.t_eval.size(); ++i) {
    const double t = opt.t_eval[i];
    if (!(std::isfinite(t) && t >= 0.0 && t <= opt.t_final)) {
      std::ostringstream os;
      os << "t_eval[" << i << "] = " << t << " is outside [0, t_final = " << opt.t_final << "]";
      fail(os.str());
    }
    if (i > 0 && !(t > opt.t_eval[i - 1])) fail("t_eval must be strictly increasing");
  }
  for (std::size_t i = 0; i < opt.events.size(); ++i) {
    const Event& e = opt.events[i];
    if (!e.g) fail("event " + std::to_string(i) + " ('" + e.name + "') has no function");
    if (e.direction < -1 || e.direction > 1) fail("event '" + e.name + "': direction must be -1, 0 or +1");
  }
}

/// Throws std::invalid_argument when x0 is not finite or sits on the model's attitude singularity.
template <class Model>
void validate_initial_state(const Model&, const typename Model::State& x0) {
  for (int i = 0; i < x0.size(); ++i)
    if (!std::isfinite(value_of(x0[i])))
      throw std::invalid_argument(std::string("simulate: initial state component ") + kStateNames[i] +
                                  " is not finite");
  if (!(std::abs(Model::singularity_measure(x0)) > kEulerSingularityCos))
    throw std::invalid_argument(std::string("simulate: initial state is singular: ") + Model::kSingularityName);
}

/// Why a new state stops the run (Status::success when it does not). A step can jump over the
/// singularity, so a sign change of the model's singularity measure also counts.
template <class Model>
Status check_state(const typename Model::State& x, double measure_before) noexcept {
  if (!x.allFinite()) return Status::non_finite_state;
  const double m = Model::singularity_measure(x);
  if (!(std::abs(m) > kEulerSingularityCos) || m * measure_before < 0.0) return Status::euler_singularity;
  return Status::success;
}

namespace detail {

/// Empty if every rotor speed is in [0, wmax] (NaN is not), else the message.
template <class Input>
std::string infeasible_message(const Input& u, double wmax, double t) {
  for (int i = 0; i < u.size(); ++i) {
    const double w = value_of(u[i]);
    if (!(w >= 0.0 && w <= wmax)) {
      std::ostringstream os;
      os << "simulate: infeasible rotor command at t = " << t << " s: rotor " << (i + 1) << " speed " << w
         << " rad/s is outside [0, " << wmax << "]";
      return os.str();
    }
  }
  return {};
}

template <class Model>
std::string state_message(Status s, double t) {
  std::ostringstream os;
  os << "simulate: stopped at t = " << t << " s: "
     << (s == Status::non_finite_state ? "the state is no longer finite" : Model::kSingularityName);
  return os.str();
}

/// Fixed-step sample count: the last step is shortened so the run ends exactly at t_final.
inline long fixed_step_count(double t_final, double dt) {
  const double ratio = t_final / dt;
  const long n = static_cast<long>(std::ceil(ratio - 1e-9 * (ratio > 1.0 ? ratio : 1.0)));
  return n < 0 ? 0 : n;
}

/// Appends samples to a Trajectory, growing geometrically when the count is not known up front.
template <class Scalar>
class Recorder {
 public:
  explicit Recorder(Trajectory<Scalar>& tr, long capacity) : tr_(tr) { reserve(std::max(capacity, 1L)); }
  template <class X, class U>
  void push(double t, const X& x, const U& u) {
    if (n_ == tr_.t.size()) reserve(2 * n_ + 16);
    tr_.t[n_] = Scalar(t);
    tr_.x.row(n_) = x.transpose();
    tr_.u.row(n_) = u.transpose();
    ++n_;
  }
  Eigen::Index size() const noexcept { return n_; }
  double last_t() const noexcept { return n_ > 0 ? static_cast<double>(value_of(tr_.t[n_ - 1])) : -1.0; }
  Trajectory<Scalar>& finish(Status s, std::string msg) {
    tr_.status = s;
    tr_.message = std::move(msg);
    tr_.t.conservativeResize(n_);
    tr_.x.conservativeResize(n_, kStateSize);
    tr_.u.conservativeResize(n_, kInputSize);
    return tr_;
  }

 private:
  void reserve(Eigen::Index n) {
    tr_.t.conservativeResize(n);
    tr_.x.conservativeResize(n, kStateSize);
    tr_.u.conservativeResize(n, kInputSize);
  }
  Trajectory<Scalar>& tr_;
  Eigen::Index n_ = 0;
};

template <class Model, class InputFn>
Trajectory<typename Model::Scalar> simulate_fixed(const Model& model, const typename Model::State& x0,
                                                  InputFn& input, const SimulateOptions& opt) {
  using Scalar = typename Model::Scalar;
  using State = typename Model::State;
  using Input = typename Model::Input;
  const long n_steps = fixed_step_count(opt.t_final, opt.dt);
  const long n_samples = n_steps == 0 ? 1 : (n_steps - 1) / opt.record_every + 2;
  // Input sampled every `every` steps (control_dt a multiple of dt; inf: once).
  long every = 1;  // continuous control: the sample at each step start is the first stage's input
  if (opt.control_dt > 0.0)
    every = std::isfinite(opt.control_dt) ? static_cast<long>(std::round(opt.control_dt / opt.dt))
                                          : std::numeric_limits<long>::max();

  Trajectory<Scalar> tr;
  Recorder<Scalar> rec(tr, n_samples);
  const double wmax = value_of(model.params().omega_max);
  const long evals_per_step = opt.method == Method::rk4 ? 4 : 1;
  State x = x0;
  auto finish = [&](Status s, std::string msg) {
    tr.stats.steps = tr.steps;
    tr.stats.rhs_evals = tr.steps * evals_per_step;
    return std::move(rec.finish(s, std::move(msg)));
  };

  Input u = input(Scalar(0), x);
  tr.stats.input_updates = 1;
  for (long k = 0; k < n_steps; ++k) {
    const double t = static_cast<double>(k) * opt.dt;
    if (k > 0 && k % every == 0) {
      u = input(Scalar(t), x);
      ++tr.stats.input_updates;
    }
    if (std::string msg = infeasible_message(u, wmax, t); !msg.empty()) {
      rec.push(t, x, u);
      return finish(Status::infeasible_input, std::move(msg));
    }
    if (k % opt.record_every == 0) rec.push(t, x, u);
    const double t_next = k + 1 == n_steps ? opt.t_final : static_cast<double>(k + 1) * opt.dt;
    const Scalar h = Scalar(t_next - t);
    const double measure_before = Model::singularity_measure(x);
    if (opt.control == ControlMode::continuous && opt.method == Method::rk4)
      x = rk4_step_closed_loop(model, input, Scalar(t), x, u, h);  // u is the first stage's input
    else
      x = opt.method == Method::rk4 ? rk4_step(model, x, u, h) : euler_step(model, x, u, h);
    tr.steps = k + 1;
    if (const Status s = check_state<Model>(x, measure_before); s != Status::success) {
      rec.push(t_next, x, u);
      return finish(s, state_message<Model>(s, t_next));
    }
  }
  rec.push(opt.t_final, x, u);
  return finish(Status::success, "");
}

/// What one advance() of a variable-step stepper produced.
struct Advance {
  enum Kind { step, root, failed } kind = step;
  Status status = Status::success;  ///< for failed
  std::string message;              ///< for failed
};

/// RK45 behind the driver's stepper interface: one accepted step per advance(), events found by
/// the driver on the dense output.
template <class Model>
class Rk45Stepper {
 public:
  static constexpr bool kNativeRoots = false;
  using State = typename Model::State;
  using Input = typename Model::Input;
  using Weights = typename Rk45<Model>::Weights;

  Rk45Stepper(const Model& model, const SimulateOptions& opt, const Weights& atol)
      : rk_(model, settings(opt), atol), t_final_(opt.t_final) {}

  Advance start(double t, const State& x, const Input& u) {
    return rk_.start(t, x, u, t_final_) == Rk45Status::ok ? Advance{} : non_finite();
  }
  Advance restart(double, const State&, const Input& u) {
    return rk_.restart(u) == Rk45Status::ok ? Advance{} : non_finite();
  }
  Advance advance(double /*t_target*/, double t_stop, long /*budget*/) {
    const Rk45Status s = rk_.step(t_stop);
    if (s == Rk45Status::ok) return {};
    if (s == Rk45Status::non_finite) return non_finite();
    std::ostringstream os;
    os << "simulate: rk45 step size underflow at t = " << rk_.t() << " s (h < 16 eps |t|): rtol/atol cannot be met";
    return {Advance::failed, Status::step_too_small, os.str()};
  }
  double t() const noexcept { return rk_.t(); }
  double t_prev() const noexcept { return rk_.t_prev(); }
  const State& x() const noexcept { return rk_.x(); }
  State dense(double t) const noexcept { return rk_.dense(t); }
  long steps() const noexcept { return rk_.steps(); }
  void roots_found(int*) const noexcept {}
  static std::string too_much_work_tag() { return {}; }
  void fill(SolverStats& s) const noexcept {
    s.steps = rk_.steps();
    s.rhs_evals = rk_.rhs_evals();
    s.err_test_fails = rk_.rejected();
    s.reinits = rk_.restarts();
  }

 private:
  static Rk45Settings settings(const SimulateOptions& opt) {
    Rk45Settings s;
    s.rtol = opt.rtol;
    s.max_step = opt.max_step;
    s.first_step = opt.first_step;
    return s;
  }
  Advance non_finite() const {
    std::ostringstream os;
    os << "simulate: stopped at t = " << rk_.t() << " s: the state derivative is no longer finite";
    return {Advance::failed, Status::non_finite_state, os.str()};
  }
  Rk45<Model> rk_;
  double t_final_;
};

#if QUADCOPTER_CVODE_ENABLED
/// CVODE behind the driver's stepper interface: CV_NORMAL to the next output time (CV_ONE_STEP
/// without an output grid), never past the next update time (CVodeSetStopTime); roots by CVODE.
template <class Model>
class CvodeStepper {
 public:
  static constexpr bool kNativeRoots = true;
  using State = typename Model::State;
  using Input = typename Model::Input;
  using Weights = typename CvodeIntegrator<Model>::Weights;
  using RootFn = typename CvodeIntegrator<Model>::RootFn;

  CvodeStepper(const Model& model, const SimulateOptions& opt, const Weights& atol, int n_roots, RootFn roots,
               void* root_ctx, const int* directions)
      : model_(model), atol_(atol), n_roots_(n_roots), roots_(roots), root_ctx_(root_ctx), dirs_(directions) {
    set_.method = opt.method == Method::cvode_adams ? CvodeMethod::adams : CvodeMethod::bdf;
    set_.rtol = opt.rtol;
    set_.max_step = opt.max_step;
    set_.first_step = opt.first_step;
    set_.exact_jacobian = opt.jacobian == Jacobian::exact;
  }
  Advance start(double t, const State& x, const Input& u) {
    cv_.emplace(model_, set_, atol_, t, x, u, n_roots_, roots_, root_ctx_, dirs_);
    return {};
  }
  Advance restart(double t, const State& x, const Input& u) {
    cv_->restart(t, x, u);
    stop_ = std::numeric_limits<double>::quiet_NaN();
    return {};
  }
  Advance advance(double t_target, double t_stop, long budget) {
    if (!(t_stop == stop_)) {
      cv_->set_stop_time(t_stop);
      stop_ = t_stop;
    }
    cv_->set_max_steps(budget);
    const bool one_step = !std::isfinite(t_target);
    t_prev_ = cv_->t();
    const int flag = cv_->advance(one_step ? t_stop : t_target, one_step);
    if (flag == CV_SUCCESS || flag == CV_TSTOP_RETURN) return {};
    if (flag == CV_ROOT_RETURN) return {Advance::root, Status::success, {}};
    std::ostringstream os;
    os << "simulate: CVODE returned " << cvode_flag_name(flag) << " at t = " << cv_->t() << " s";
    if (flag == CV_TOO_MUCH_WORK) os << " (max_steps reached)";
    if (!cv_->message().empty()) os << ": " << cv_->message();
    return {Advance::failed, flag == CV_TOO_MUCH_WORK ? Status::too_much_work : Status::solver_error, os.str()};
  }
  double t() const noexcept { return cv_->t(); }
  double t_prev() const noexcept { return t_prev_; }
  const State& x() const noexcept { return cv_->x(); }
  State dense(double t) const { return cv_->dense(t); }
  long steps() const noexcept { return cv_ ? cv_->steps() : 0; }
  void roots_found(int* found) const { cv_->roots_found(found); }
  /// The budget ran out exactly at the end of a CVode call: the same condition as CVODE's own.
  static std::string too_much_work_tag() { return " (" + cvode_flag_name(CV_TOO_MUCH_WORK) + ")"; }
  void fill(SolverStats& s) const noexcept {
    if (!cv_) return;
    const CvodeStats c = cv_->stats();
    s.steps = c.steps;
    s.rhs_evals = c.rhs_evals;
    s.rhs_evals_jacobian = c.rhs_evals_jacobian;
    s.jac_evals = c.jac_evals;
    s.err_test_fails = c.err_test_fails;
    s.nonlin_iters = c.nonlin_iters;
    s.nonlin_conv_fails = c.nonlin_conv_fails;
    s.lin_setups = c.lin_setups;
    s.reinits = c.reinits;
  }

 private:
  const Model& model_;
  CvodeSettings set_;
  Weights atol_;
  int n_roots_;
  RootFn roots_;
  void* root_ctx_;
  const int* dirs_;
  std::optional<CvodeIntegrator<Model>> cv_;
  double stop_ = std::numeric_limits<double>::quiet_NaN();
  double t_prev_ = 0.0;
};
#endif

/// The update times of the zero-order hold after t: multiples of `period` and the breakpoints.
class UpdateClock {
 public:
  UpdateClock(double period, std::vector<double> breakpoints, double t_final)
      : period_(period), bps_(std::move(breakpoints)), t_final_(t_final) {
    std::sort(bps_.begin(), bps_.end());
  }
  /// The first update time > t (merging times within 64 eps of t), or t_final.
  double next_after(double t) {
    const double eps = 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
    double next = t_final_;
    if (period_ > 0.0 && std::isfinite(period_)) {
      while (static_cast<double>(k_) * period_ <= t + eps) ++k_;
      next = std::min(next, static_cast<double>(k_) * period_);
    }
    while (ib_ < bps_.size() && bps_[ib_] <= t + eps) ++ib_;
    if (ib_ < bps_.size()) next = std::min(next, bps_[ib_]);
    return next;
  }

 private:
  double period_;
  std::vector<double> bps_;
  double t_final_;
  long k_ = 1;
  std::size_t ib_ = 0;
};

/// Evaluates the events (g as double) and counts the evaluations; also CVODE's root function.
template <class Model>
struct EventSet {
  const std::vector<Event>* events = nullptr;
  long evals = 0;
  int size() const noexcept { return static_cast<int>(events->size()); }
  template <class X>
  double eval(int i, double t, const X& x) {
    ++evals;
    const StateVector<double> xd = x.template cast<double>();
    return (*events)[static_cast<std::size_t>(i)].g(t, xd);
  }
  static int all(void* ctx, double t, const StateVector<double>& x, double* g) {
    auto* self = static_cast<EventSet*>(ctx);
    for (int i = 0; i < self->size(); ++i) g[i] = self->eval(i, t, x);
    return 0;
  }
};

/// The variable-step loop, shared by RK45 and CVODE.
template <class Model, class InputFn, class Stepper>
Trajectory<typename Model::Scalar> run_adaptive(const Model& model, const typename Model::State& x0, InputFn& input,
                                                const SimulateOptions& opt, Stepper& st, EventSet<Model>& ev) {
  using Scalar = typename Model::Scalar;
  using State = typename Model::State;
  using Input = typename Model::Input;
  const double t_final = opt.t_final;
  const double wmax = value_of(model.params().omega_max);

  // Output times (grid mode) or one sample per accepted step (natural mode).
  std::vector<double> out;
  const bool natural = opt.t_eval.empty() && opt.dt == 0.0;
  if (!opt.t_eval.empty()) {
    out = opt.t_eval;
  } else if (!natural) {
    const long n_steps = fixed_step_count(t_final, opt.dt);
    out.reserve(static_cast<std::size_t>(n_steps / opt.record_every + 2));
    for (long k = 0; k < n_steps; k += opt.record_every) out.push_back(static_cast<double>(k) * opt.dt);
    out.push_back(t_final);
  }
  std::size_t io = 0;

  // Zero-order-hold update times.
  double period = opt.control_dt;
  std::vector<double> bps;
  if constexpr (has_input_breakpoints_v<InputFn>) {
    for (const auto& b : input_breakpoints(input)) {
      const double tb = static_cast<double>(value_of(b));
      if (tb > 0.0 && tb < t_final) bps.push_back(tb);
    }
  } else {
    if (period == 0.0) period = opt.dt;
    if (period == 0.0)
      throw std::invalid_argument(
          "simulate: an input without breakpoints (a feedback law) needs a sampling period with a variable-step "
          "method: set control_dt > 0 or dt > 0 (control_dt = inf holds the first sample; wrap a constant in "
          "ConstantInput)");
  }
  UpdateClock clock(period, std::move(bps), t_final);

  Trajectory<Scalar> tr;
  Recorder<Scalar> rec(tr, natural ? 64 : static_cast<long>(out.size()) + 2);
  const int n_events = ev.size();
  std::vector<double> g_prev(static_cast<std::size_t>(n_events)), g_new(static_cast<std::size_t>(n_events));
  struct Pending {
    int index;
    double t;
    int direction;
  };
  std::vector<Pending> hits;
  hits.reserve(static_cast<std::size_t>(n_events));
  std::vector<int> found(static_cast<std::size_t>(n_events));

  double t = 0.0;
  State x = x0;
  long natural_count = 0;
  auto finish = [&](Status s, std::string msg) {
    st.fill(tr.stats);
    tr.stats.root_evals = ev.evals;
    tr.steps = tr.stats.steps;
    return std::move(rec.finish(s, std::move(msg)));
  };
  // Grid samples up to time `upto` (inclusive or not) within the step just taken.
  auto emit_outputs = [&](double upto, bool inclusive, const Input& u) {
    while (io < out.size() && (out[io] < upto || (inclusive && out[io] == upto))) {
      const double to = out[io++];
      if (to == st.t()) rec.push(to, st.x(), u);
      else rec.push(to, st.dense(to), u);
    }
  };

  // Grid samples at the current time (within 64 eps: a grid time that rounding put a hair after
  // an update time is that update time), taken from the current state.
  auto emit_due = [&](const Input& u) {
    const double eps = 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
    while (io < out.size() && out[io] <= t + eps) rec.push(out[io++], x, u);
  };

  Input u = input(Scalar(0), x);
  tr.stats.input_updates = 1;
  if (std::string msg = infeasible_message(u, wmax, 0.0); !msg.empty()) {
    rec.push(0.0, x, u);
    return finish(Status::infeasible_input, std::move(msg));
  }
  if (Advance a = st.start(0.0, x, u); a.kind == Advance::failed) {
    rec.push(0.0, x, u);
    return finish(a.status, std::move(a.message));
  }
  if (natural) rec.push(0.0, x, u);
  emit_due(u);
  for (int i = 0; i < n_events; ++i) g_prev[static_cast<std::size_t>(i)] = ev.eval(i, 0.0, x);

  double t_stop = t_final > 0.0 ? clock.next_after(0.0) : 0.0;
  while (t < t_final) {
    const long budget = opt.max_steps - st.steps();
    if (budget <= 0) {
      if (rec.last_t() != t) rec.push(t, x, u);
      std::ostringstream os;
      os << "simulate: too much work" << st.too_much_work_tag() << ": max_steps = " << opt.max_steps
         << " steps taken, stopped at t = " << t << " s of t_final = " << t_final << " s";
      return finish(Status::too_much_work, os.str());
    }
    const double t_target = natural ? std::numeric_limits<double>::infinity()
                                    : std::min(io < out.size() ? out[io] : t_final, t_stop);
    const double measure_before = Model::singularity_measure(x);
    Advance a = st.advance(t_target, t_stop, budget);
    if (a.kind == Advance::failed) {
      emit_outputs(st.t(), false, u);
      if (rec.last_t() != st.t()) rec.push(st.t(), st.x(), u);
      return finish(a.status, std::move(a.message));
    }
    const double t_new = st.t();
    const State& x_new = st.x();
    if (const Status s = check_state<Model>(x_new, measure_before); s != Status::success) {
      emit_outputs(t_new, false, u);
      rec.push(t_new, x_new, u);
      return finish(s, state_message<Model>(s, t_new));
    }

    // Events in (t, t_new].
    if (n_events > 0) {
      hits.clear();
      if constexpr (Stepper::kNativeRoots) {
        if (a.kind == Advance::root) {
          st.roots_found(found.data());
          for (int i = 0; i < n_events; ++i)
            if (found[static_cast<std::size_t>(i)] != 0) hits.push_back({i, t_new, found[static_cast<std::size_t>(i)]});
        }
      } else {
        const double t0 = st.t_prev();
        const double tol = 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t_new));
        for (int i = 0; i < n_events; ++i) {
          const std::size_t k = static_cast<std::size_t>(i);
          g_new[k] = ev.eval(i, t_new, x_new);
          const double ga = g_prev[k], gb = g_new[k];
          const int dir = (*ev.events)[k].direction;
          const bool rising = ga < 0.0 && gb >= 0.0, falling = ga > 0.0 && gb <= 0.0;
          if ((rising && dir >= 0) || (falling && dir <= 0)) {
            const double tr_ = find_root([&](double tt) { return ev.eval(i, tt, st.dense(tt)); }, t0, t_new, ga, gb, tol);
            hits.push_back({i, tr_, rising ? 1 : -1});
          }
          g_prev[k] = gb;
        }
        std::sort(hits.begin(), hits.end(), [](const Pending& p, const Pending& q) { return p.t < q.t; });
      }
      for (const Pending& h : hits) {
        const Event& e = (*ev.events)[static_cast<std::size_t>(h.index)];
        EventHit hit;
        hit.index = h.index;
        hit.name = e.name;
        hit.t = h.t;
        hit.direction = h.direction;
        const State xh = h.t == t_new ? x_new : st.dense(h.t);
        for (int j = 0; j < kStateSize; ++j) hit.x[j] = value_of(xh[j]);
        tr.events.push_back(std::move(hit));
        if (e.terminal) {
          emit_outputs(h.t, true, u);
          if (rec.last_t() != h.t) rec.push(h.t, xh, u);
          std::ostringstream os;
          os << "stopped at event '" << e.name << "' at t = " << h.t << " s";
          return finish(Status::event, os.str());
        }
      }
    }

    // Samples in (t, t_new]; one exactly at an update time waits for the new input.
    const bool at_update = t_new >= t_stop && t_stop < t_final;
    emit_outputs(t_new, !at_update, u);
    const bool keep_step =
        natural && a.kind != Advance::root && (++natural_count % opt.record_every == 0 || t_new >= t_final);
    if (keep_step && !at_update) rec.push(t_new, x_new, u);
    t = t_new;
    x = x_new;

    if (at_update) {  // zero-order-hold update
      const Input u_new = input(Scalar(t), x);
      ++tr.stats.input_updates;
      if (std::string msg = infeasible_message(u_new, wmax, t); !msg.empty()) {
        rec.push(t, x, u_new);
        return finish(Status::infeasible_input, std::move(msg));
      }
      if (u_new != u) {
        u = u_new;
        if (Advance r = st.restart(t, x, u); r.kind == Advance::failed) {
          rec.push(t, x, u);
          return finish(r.status, std::move(r.message));
        }
      }
      if (keep_step) rec.push(t, x, u);
      t_stop = clock.next_after(t);
      emit_due(u);
    }
  }
  if (natural && rec.last_t() != t) rec.push(t, x, u);
  emit_outputs(t_final, true, u);
  return finish(Status::success, "");
}

}  // namespace detail

template <class Model, class InputFn>
Trajectory<typename Model::Scalar> simulate(const Model& model, const typename Model::State& x0,
                                            InputFn&& input, const SimulateOptions& opt) {
  validate_options(opt);
  validate_initial_state(model, x0);
  if (!is_variable_step(opt.method)) return detail::simulate_fixed(model, x0, input, opt);

  constexpr int N = Model::kStates;
  if (!opt.atol_state.empty() && static_cast<int>(opt.atol_state.size()) != N)
    throw std::invalid_argument("simulate: atol_state has " + std::to_string(opt.atol_state.size()) +
                                " values; the model has " + std::to_string(N) + " states");
  Eigen::Matrix<double, N, 1> atol;
  for (int i = 0; i < N; ++i) atol[i] = opt.atol_state.empty() ? opt.atol : opt.atol_state[static_cast<std::size_t>(i)];
  detail::EventSet<Model> ev;
  ev.events = &opt.events;

  if (opt.method == Method::rk45) {
    detail::Rk45Stepper<Model> st(model, opt, atol);
    return detail::run_adaptive(model, x0, input, opt, st, ev);
  }
#if QUADCOPTER_CVODE_ENABLED
  if constexpr (std::is_same_v<typename Model::Scalar, double>) {
    std::vector<int> dirs;
    for (const Event& e : opt.events) dirs.push_back(e.direction);
    detail::CvodeStepper<Model> st(model, opt, atol, static_cast<int>(dirs.size()), &detail::EventSet<Model>::all, &ev,
                                   dirs.empty() ? nullptr : dirs.data());
    return detail::run_adaptive(model, x0, input, opt, st, ev);
  } else {
    throw std::invalid_argument("simulate: the CVODE methods need a double-precision model");
  }
#else
  throw std::invalid_argument("simulate: CVODE is not available in this build");
#endif
}

}  // namespace quadcopter
