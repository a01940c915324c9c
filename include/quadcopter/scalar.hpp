#pragma once
// Scalar helpers shared by every templated model and control law: the plain value of a scalar
// (double, float or an Eigen::AutoDiffScalar) for checks made outside the hot path, and the few
// branch-free primitives (select, clamp, round, wrap) that let ONE control law run on double,
// float, AutoDiff and the batch engine's SIMD lanes (batch/lanes.hpp overloads them lane-wise).
#include <cmath>
#include <type_traits>

// Forces inlining of the thin forwarders around a model's derivative (detail::rhs, WithWind) and of
// the small laws on its hot path, which GCC's size heuristics otherwise keep as calls in the hot
// loops once a large derivative has used up the caller's inlining budget.
#ifndef QUADCOPTER_ALWAYS_INLINE
#if defined(__GNUC__) || defined(__clang__)
#define QUADCOPTER_ALWAYS_INLINE inline __attribute__((always_inline))
#elif defined(_MSC_VER)
#define QUADCOPTER_ALWAYS_INLINE __forceinline
#else
#define QUADCOPTER_ALWAYS_INLINE inline
#endif
#endif

namespace quadcopter {

/// Value of an arithmetic scalar, as double.
template <class Scalar, std::enable_if_t<std::is_arithmetic_v<Scalar>, int> = 0>
constexpr double value_of(const Scalar& s) noexcept {
  return static_cast<double>(s);
}

/// Value of an automatic-differentiation scalar (anything with `.value()`), as double.
/// Recursive so that nested AutoDiff (second derivatives) also works.
template <class Scalar, std::enable_if_t<!std::is_arithmetic_v<Scalar>, int> = 0>
constexpr double value_of(const Scalar& s) noexcept(noexcept(s.value())) {
  return value_of(s.value());
}

/// True when s is exactly zero (every lane of a batch lane vector: batch/lanes.hpp overloads it).
/// Models use it once, at construction, to skip terms whose coefficients are all zero.
template <class Scalar>
constexpr bool is_zero(const Scalar& s) noexcept(noexcept(value_of(s))) {
  return value_of(s) == 0.0;
}

/// s = sin(x), c = cos(x): every sine/cosine pair of the models goes through this (EulerTrig), so that
/// a scalar with a joint evaluation computes the pair once: the batch lanes overload it with their
/// vectorised sincos (batch/lanes.hpp), one range reduction and one kernel pair per angle. For double
/// and float GCC already fuses sin and cos of one argument into one sincos call.
template <class S>
inline void sin_cos(const S& x, S& s, S& c) {
  using std::cos;
  using std::sin;
  s = sin(x);
  c = cos(x);
}

/// `a < b ? x : y`, the one branch the control laws need. For AutoDiff the comparison is on the
/// values and the chosen operand keeps its derivatives; for lanes it is a lane-wise select.
template <class S>
inline S if_less(const S& a, const S& b, const S& x, const S& y) {
  return a < b ? x : y;
}

/// x limited to [lo, hi] (as std::clamp: a NaN x stays NaN, so failures remain visible).
template <class S>
inline S clamp_to(const S& x, const S& lo, const S& hi) {
  return if_less(x, lo, lo, if_less(hi, x, hi, x));
}

/// The nearest integer (ties to even), as the scalar type. Lanes use a branch-free magic-number
/// rounding that gives the same result for |x| < 2^51 (double).
template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
inline S nearest_integer(const S& x) noexcept {
  return std::nearbyint(x);
}
/// AutoDiff: a constant (the derivative of rounding is zero almost everywhere).
template <class S, std::enable_if_t<!std::is_arithmetic_v<S>, int> = 0>
inline S nearest_integer(const S& x) {
  return S(std::nearbyint(value_of(x)));
}

/// An angle [rad] wrapped to [-pi, pi]: a - 2 pi round(a / 2 pi). Every angle error of every
/// control law (yaw of the PD and the LQR, single drone and batch) goes through this one function.
template <class S>
inline S wrap_angle(const S& a) {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  return a - S(kTwoPi) * nearest_integer(S(a * S(1.0 / kTwoPi)));
}

}  // namespace quadcopter
