#pragma once
// Scalar helpers shared by every templated model: the plain value of a scalar
// (double, float or an Eigen::AutoDiffScalar) for checks made outside the hot path.
#include <type_traits>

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

}  // namespace quadcopter
