#pragma once
// Input sources of simulate(): anything callable as u(t, x). This file holds what the
// variable-step driver asks of an input beyond that: its breakpoints (input_breakpoints, the
// times where a piecewise-constant input may jump, e.g. a Schedule's), which decide where the
// solver stops and restarts (see sim/simulate.hpp), and ConstantInput, a constant with none (so
// with control_dt = 0 it is sampled once); the stop times of a feedback law (input_stop_times: where
// a time-varying law such as a planned trajectory is not smooth in t, so that a continuous closed loop
// is not integrated across them); and GuardedInput, which turns an exception the input throws into
// the run's Status::input_error.
#include <exception>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "../scalar.hpp"
#include "schedule.hpp"

namespace quadcopter {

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

/// The library's immutable inputs (ConstantInput, Schedule): their call operator is const and a run
/// never changes them, so simulate() takes them as const whatever the caller passed (one
/// instantiation of the run for a const and a non-const Schedule, for an lvalue and a temporary).
template <class T>
struct is_immutable_input : std::false_type {};
template <class InputT>
struct is_immutable_input<ConstantInput<InputT>> : std::true_type {};
template <class S>
struct is_immutable_input<Schedule<S>> : std::true_type {};
template <class T>
inline constexpr bool is_immutable_input_v = is_immutable_input<std::remove_cv_t<std::remove_reference_t<T>>>::value;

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

/// Whether an input with breakpoints is piecewise constant in this run: yes, unless it has a member
/// piecewise_constant() that says otherwise at run time (a type-erased input that holds either a
/// schedule or a feedback law, as the Python bindings' does: one simulate() for both). Only asked of
/// inputs with breakpoints.
namespace detail {
template <class Fn, class = void>
struct has_piecewise_flag : std::false_type {};
template <class Fn>
struct has_piecewise_flag<Fn, std::void_t<decltype(bool(std::declval<const Fn&>().piecewise_constant()))>>
    : std::true_type {};
}  // namespace detail
template <class Fn>
bool input_is_piecewise_constant(const Fn& fn) {
  if constexpr (detail::has_piecewise_flag<Fn>::value) return fn.piecewise_constant();
  else return static_cast<void>(fn), true;
}

/// Stop times of a feedback law: the times where u(t, x) is not smooth in t (the piece boundaries of
/// a planned trajectory, the start and end of a flip), declared by a member stop_times() returning a
/// sequence of times [s] (Controller::stop_times; none by default). A variable-step method stops and
/// restarts there when the law runs inside the right-hand side (ControlMode::continuous), so that no
/// step straddles the kink; a sampled law is held between samples and needs no stops.
namespace detail {
template <class Fn, class = void>
struct has_stop_times : std::false_type {};
template <class Fn>
struct has_stop_times<Fn, std::void_t<decltype(std::declval<const Fn&>().stop_times())>> : std::true_type {};
}  // namespace detail
template <class Fn>
inline constexpr bool has_input_stop_times_v = detail::has_stop_times<std::decay_t<Fn>>::value;
template <class Fn>
std::vector<double> input_stop_times(const Fn& fn) {
  std::vector<double> out;
  if constexpr (has_input_stop_times_v<Fn>)
    for (const auto& t : fn.stop_times()) out.push_back(static_cast<double>(t));
  else static_cast<void>(fn);
  return out;
}

namespace detail {
/// Thrown by GuardedInput after it kept the input's own exception: the loops catch it, record the
/// samples so far and end the run with Status::input_error (Trajectory::error holds the exception).
struct InputThrew {};

/// The input of a run, with its first exception kept in `error` (and the time it was asked at in
/// `t_error`) and replaced by InputThrew. Several may share the two.
template <class InputFn>
struct GuardedInput {
  InputFn& fn;
  std::exception_ptr& error;
  double& t_error;
  template <class T, class X>
  auto operator()(const T& t, const X& x) -> decltype(fn(t, x)) {
    try {
      return fn(t, x);
    } catch (...) {
      if (!error) {
        error = std::current_exception();
        t_error = static_cast<double>(value_of(t));
      }
      throw InputThrew{};
    }
  }
};

/// "simulate: <who> threw at t = <t> s: <what()>" for Status::input_error.
inline std::string input_error_message(double t, const std::exception_ptr& e, const char* who = "the input") {
  std::ostringstream os;
  os << "simulate: " << who << " threw at t = " << t << " s: ";
  try {
    if (e) std::rethrow_exception(e);
    os << "(no exception kept)";
  } catch (const std::exception& ex) {
    os << ex.what();
  } catch (...) {
    os << "an exception not derived from std::exception";
  }
  return os.str();
}
}  // namespace detail

}  // namespace quadcopter
