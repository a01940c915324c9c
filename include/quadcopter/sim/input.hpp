#pragma once
// Input sources of simulate(): anything callable as u(t, x). This file holds what the
// variable-step driver asks of an input beyond that: its breakpoints (input_breakpoints, the
// times where a piecewise-constant input may jump, e.g. a Schedule's), which decide where the
// solver stops and restarts (see sim/simulate.hpp), and ConstantInput, a constant with none (so
// with control_dt = 0 it is sampled once).
#include <type_traits>
#include <utility>
#include <vector>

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

}  // namespace quadcopter
