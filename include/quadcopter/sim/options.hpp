#pragma once
// What a simulate() run is asked to do: the integration method (Method), the CVODE Newton matrix
// (Jacobian), how the input is evaluated (ControlMode), events (Event), every setting together
// (SimulateOptions), their string names (as the bindings and the CLI spell them), and
// validate_options, which rejects unusable settings before anything runs. The meaning of dt,
// control_dt and the zero-order hold is explained in sim/simulate.hpp.
#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "../state.hpp"

#if defined(QUADCOPTER_HAS_CVODE) && QUADCOPTER_HAS_CVODE
#define QUADCOPTER_CVODE_ENABLED 1
#else
#define QUADCOPTER_CVODE_ENABLED 0
#endif

namespace quadcopter {

/// True when this translation unit was built with SUNDIALS CVODE (target quadcopter::cvode).
inline constexpr bool kHasCvode = QUADCOPTER_CVODE_ENABLED != 0;

enum class Method { euler, rk4, rk45, cvode_bdf, cvode_adams };
/// Every method, in the order of the enum (the bindings' METHODS tables come from it).
inline constexpr Method kMethods[] = {Method::euler, Method::rk4, Method::rk45, Method::cvode_bdf, Method::cvode_adams};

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
  throw std::invalid_argument("jacobian must be 'exact' or 'fd', got '" + name + "'");
}

/// An event g(t, x) = 0, e.g. ground contact z = 0. Located by the variable-step methods.
struct Event {
  using StateRef = Eigen::Ref<const Eigen::VectorXd>;
  std::string name;
  std::function<double(double t, const StateRef& x)> g;
  int direction = 0;     ///< +1: only where g increases through 0; -1: only where it decreases; 0: both
  bool terminal = true;  ///< stop the run at the event

  int state_index = -1;  ///< crossing(): the component it watches (simulate checks it against the model); else -1

  /// x[state_index] = value, e.g. crossing("ground", idx::z, 0.0, -1); n_states: the model's
  /// kStates (13 for NewtonEulerQuaternion), which simulate() checks again.
  static Event crossing(std::string name, int state_index, double value, int direction = 0, bool terminal = true,
                        int n_states = kStateSize) {
    if (state_index < 0 || state_index >= n_states)
      throw std::invalid_argument("Event::crossing: state index " + std::to_string(state_index) +
                                  " is outside [0, " + std::to_string(n_states) + ")");
    Event e;
    e.state_index = state_index;
    e.name = std::move(name);
    e.g = [state_index, value](double, const StateRef& x) { return x[state_index] - value; };
    e.direction = direction;
    e.terminal = terminal;
    return e;
  }
};

/// How the input u(t, x) is evaluated: sampled at update times and held (zero-order hold), or
/// continuously inside the right-hand side, at every stage of every integrator (as the papers do;
/// the input must then be a pure function of (t, x)).
enum class ControlMode { sampled, continuous };
inline const char* to_string(ControlMode c) noexcept { return c == ControlMode::sampled ? "sampled" : "continuous"; }
inline ControlMode control_mode_from_string(const std::string& name) {
  if (name == "sampled" || name == "zoh") return ControlMode::sampled;
  if (name == "continuous") return ControlMode::continuous;
  throw std::invalid_argument("unknown control mode '" + name + "'; valid: sampled, continuous (zoh = sampled)");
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
  double control_dt = 0.0;         ///< zero-order-hold period [s] (see sim/simulate.hpp); >= 0 or inf
  ControlMode control = ControlMode::sampled;  ///< continuous: control_dt = 0 (sim/simulate.hpp)
  Jacobian jacobian = Jacobian::exact;  ///< CVODE only (closed loop: see sim/closed_loop.hpp)
  std::vector<Event> events;
  /// Optional cancellation hook, polled from the integration loop about every 20 ms of
  /// steady_clock (the clock itself read only every few steps): returning true ends the run with
  /// Status::cancelled and the samples so far; an exception it throws propagates (the bindings
  /// raise KeyboardInterrupt from it). CVODE is polled between its calls (each output or update time).
  std::function<bool()> should_stop;
};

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
  if (opt.control == ControlMode::continuous && opt.control_dt != 0.0)
    fail("continuous control evaluation has no control_dt (set control_dt = 0, or control = sampled to sample "
         "the input every control_dt)");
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

namespace detail {

/// SimulateOptions::should_stop as the loops poll it: one increment per call, the clock read
/// every `every` calls (a power of 2), the hook called when 20 ms have passed since its last call.
class StopPoll {
 public:
  StopPoll(const SimulateOptions& opt, unsigned every)
      : fn_(opt.should_stop ? &opt.should_stop : nullptr), mask_(every - 1) {}
  bool operator()() {
    if (fn_ == nullptr || (++calls_ & mask_) != 0) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now < next_) return false;
    next_ = now + std::chrono::milliseconds(20);
    return (*fn_)();
  }

 private:
  const std::function<bool()>* fn_;
  unsigned mask_;
  unsigned calls_ = 0;
  std::chrono::steady_clock::time_point next_{};
};

/// Fixed-step sample count: the last step is shortened so the run ends exactly at t_final. The
/// tolerance absorbs the rounding of t_final / dt, but any t_final > 0 takes at least one step (a
/// dt far above t_final is one step of t_final, not none).
inline long fixed_step_count(double t_final, double dt) {
  if (!(t_final > 0.0)) return 0;
  const double ratio = t_final / dt;
  const long n = static_cast<long>(std::ceil(ratio - 1e-9 * (ratio > 1.0 ? ratio : 1.0)));
  return n < 1 ? 1 : n;
}

}  // namespace detail

}  // namespace quadcopter
