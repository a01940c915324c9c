#pragma once
// The forward-mode automatic-differentiation scalar of linearize() (and so of state_jacobian, CVODE's
// exact Jacobians and every LQR design): a value and its N partial derivatives, evaluated eagerly.
// It replaces Eigen's AutoDiffScalar there for one reason, compile time: AutoDiffScalar is an
// expression template, so every model expression on it instantiates a nest of
// CwiseBinaryOp / CwiseUnaryOp types per derivative size; Dual<N> is one plain type per N, its
// derivative loops fixed-size (no heap allocation) and its values the same: each rule below is
// Eigen's (unsupported/Eigen/src/AutoDiff/AutoDiffScalar.h), in Eigen's order of operations.
#include <array>
#include <cmath>
#include <type_traits>

#include <Eigen/Core>

namespace quadcopter {

/// A value and its derivatives with respect to N inputs (forward mode). A double converts to a
/// constant (derivatives zero), as Eigen's AutoDiffScalar's real literals do.
template <int N>
class Dual {
 public:
  using Derivatives = std::array<double, N>;

  Dual() noexcept : v_(0.0), d_{} {}
  template <class T, std::enable_if_t<std::is_arithmetic_v<T>, int> = 0>
  Dual(T v) noexcept : v_(static_cast<double>(v)), d_{} {}  // NOLINT: implicit, as double's literals
  /// The independent variable `index` of N, at value v.
  Dual(double v, int index) noexcept : v_(v), d_{} { d_[static_cast<std::size_t>(index)] = 1.0; }

  double value() const noexcept { return v_; }
  const Derivatives& derivatives() const noexcept { return d_; }

  Dual& operator+=(const Dual& b) noexcept { return *this = *this + b; }
  Dual& operator-=(const Dual& b) noexcept { return *this = *this - b; }
  Dual& operator*=(const Dual& b) noexcept { return *this = *this * b; }
  Dual& operator/=(const Dual& b) noexcept { return *this = *this / b; }

  friend Dual operator+(const Dual& a, const Dual& b) noexcept {
    Dual r(a.v_ + b.v_);
    for (int i = 0; i < N; ++i) r.d_[i] = a.d_[i] + b.d_[i];
    return r;
  }
  friend Dual operator-(const Dual& a, const Dual& b) noexcept {
    Dual r(a.v_ - b.v_);
    for (int i = 0; i < N; ++i) r.d_[i] = a.d_[i] - b.d_[i];
    return r;
  }
  friend Dual operator-(const Dual& a) noexcept { return a.scaled(-a.v_, -1.0); }
  friend Dual operator+(const Dual& a) noexcept { return a; }
  friend Dual operator*(const Dual& a, const Dual& b) noexcept {
    Dual r(a.v_ * b.v_);
    for (int i = 0; i < N; ++i) r.d_[i] = a.d_[i] * b.v_ + b.d_[i] * a.v_;
    return r;
  }
  // With a constant: the rules Eigen applies to a real (its derivatives are not formed).
  friend Dual operator*(const Dual& a, double b) noexcept { return a.scaled(a.v_ * b, b); }
  friend Dual operator*(double a, const Dual& b) noexcept { return b.scaled(a * b.v_, a); }
  friend Dual operator+(const Dual& a, double b) noexcept { return a.shifted(a.v_ + b); }
  friend Dual operator+(double a, const Dual& b) noexcept { return b.shifted(a + b.v_); }
  friend Dual operator-(const Dual& a, double b) noexcept { return a.shifted(a.v_ - b); }
  friend Dual operator-(double a, const Dual& b) noexcept { return b.scaled(a - b.v_, -1.0); }
  friend Dual operator/(const Dual& a, const Dual& b) noexcept {
    Dual r(a.v_ / b.v_);
    const double s = 1.0 / (b.v_ * b.v_);
    for (int i = 0; i < N; ++i) r.d_[i] = (a.d_[i] * b.v_ - b.d_[i] * a.v_) * s;
    return r;
  }
  friend Dual operator/(const Dual& a, double b) noexcept { return a.scaled(a.v_ / b, 1.0 / b); }
  friend Dual operator/(double a, const Dual& b) noexcept {
    return b.scaled(a / b.v_, -a / (b.v_ * b.v_));
  }

  // Comparisons are on the values (a branch keeps the chosen side's derivatives).
  friend bool operator<(const Dual& a, const Dual& b) noexcept { return a.v_ < b.v_; }
  friend bool operator>(const Dual& a, const Dual& b) noexcept { return a.v_ > b.v_; }
  friend bool operator<=(const Dual& a, const Dual& b) noexcept { return a.v_ <= b.v_; }
  friend bool operator>=(const Dual& a, const Dual& b) noexcept { return a.v_ >= b.v_; }
  friend bool operator==(const Dual& a, const Dual& b) noexcept { return a.v_ == b.v_; }
  friend bool operator!=(const Dual& a, const Dual& b) noexcept { return a.v_ != b.v_; }

  // The functions, found by argument-dependent lookup from the models' `using std::sin; sin(x)`.
  friend Dual sin(const Dual& a) noexcept { return a.scaled(std::sin(a.v_), std::cos(a.v_)); }
  friend Dual cos(const Dual& a) noexcept { return a.scaled(std::cos(a.v_), -std::sin(a.v_)); }
  friend Dual tan(const Dual& a) noexcept {
    const double c = std::cos(a.v_);
    return a.scaled(std::tan(a.v_), 1.0 / (c * c));
  }
  friend Dual sqrt(const Dual& a) noexcept {
    const double s = std::sqrt(a.v_);
    return a.scaled(s, 0.5 / s);
  }
  friend Dual abs(const Dual& a) noexcept { return a.scaled(std::abs(a.v_), a.v_ < 0.0 ? -1.0 : 1.0); }
  friend Dual fabs(const Dual& a) noexcept { return abs(a); }
  friend Dual exp(const Dual& a) noexcept {
    const double e = std::exp(a.v_);
    return a.scaled(e, e);
  }
  friend Dual log(const Dual& a) noexcept { return a.scaled(std::log(a.v_), 1.0 / a.v_); }
  friend Dual atan2(const Dual& y, const Dual& x) noexcept {
    // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
    Dual r(std::atan2(y.v_, x.v_));
    const double h2 = y.v_ * y.v_ + x.v_ * x.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = (y.d_[i] * x.v_ - y.v_ * x.d_[i]) / h2;
    return r;
  }
  friend Dual asin(const Dual& a) noexcept { return a.scaled(std::asin(a.v_), 1.0 / std::sqrt(1.0 - a.v_ * a.v_)); }
  friend Dual acos(const Dual& a) noexcept { return a.scaled(std::acos(a.v_), -1.0 / std::sqrt(1.0 - a.v_ * a.v_)); }
  /// Eigen 3.4's AutoDiffScalar has no atan; this is the rule control/inversion.hpp gives it (arctan).
  friend Dual atan(const Dual& a) noexcept {
    Dual r(std::atan(a.v_));
    const double s = 1.0 + a.v_ * a.v_;
    for (int i = 0; i < N; ++i) r.d_[i] = a.d_[i] / s;
    return r;
  }
  friend Dual pow(const Dual& a, double b) noexcept {
    return a.scaled(std::pow(a.v_, b), b * std::pow(a.v_, b - 1.0));
  }
  friend Dual pow(const Dual& a, const Dual& b) noexcept { return exp(b * log(a)); }
  /// scalar.hpp's pair (EulerTrig): one sine and one cosine of the value for both.
  friend void sin_cos(const Dual& x, Dual& s, Dual& c) noexcept {
    const double sv = std::sin(x.v_), cv = std::cos(x.v_);
    s = x.scaled(sv, cv);
    c = x.scaled(cv, -sv);
  }
  /// Rounding: a constant (its derivative is zero almost everywhere).
  friend Dual nearest_integer(const Dual& a) noexcept { return Dual(std::nearbyint(a.v_)); }

 private:
  /// value v, derivatives d * s
  Dual scaled(double v, double s) const noexcept {
    Dual r(v);
    for (int i = 0; i < N; ++i) r.d_[i] = d_[i] * s;
    return r;
  }
  /// value v, the same derivatives
  Dual shifted(double v) const noexcept {
    Dual r(*this);
    r.v_ = v;
    return r;
  }

  double v_;
  Derivatives d_;
};

template <class T>
inline constexpr bool is_dual_v = false;
template <int N>
inline constexpr bool is_dual_v<Dual<N>> = true;

}  // namespace quadcopter

namespace Eigen {
/// Dual in Eigen's matrices, as AutoDiffScalar is: a real, signed, non-vectorised type whose
/// literals are doubles.
template <int N>
struct NumTraits<quadcopter::Dual<N>> : NumTraits<double> {
  using D = quadcopter::Dual<N>;
  using Real = D;
  using NonInteger = D;
  using Nested = D;
  using Literal = double;
  // double's costs, as AutoDiffScalar's NumTraits keeps them: Eigen chooses its unrolling, and so the
  // order of a sum's terms, from them (the same order gives the same bits).
  enum { RequireInitialization = 1 };
  static inline D epsilon() { return D(NumTraits<double>::epsilon()); }
  static inline D dummy_precision() { return D(NumTraits<double>::dummy_precision()); }
  static inline D highest() { return D(NumTraits<double>::highest()); }
  static inline D lowest() { return D(NumTraits<double>::lowest()); }
  static inline D infinity() { return D(NumTraits<double>::infinity()); }
  static inline D quiet_NaN() { return D(NumTraits<double>::quiet_NaN()); }
};
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<quadcopter::Dual<N>, double, BinaryOp> {
  using ReturnType = quadcopter::Dual<N>;
};
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, quadcopter::Dual<N>, BinaryOp> {
  using ReturnType = quadcopter::Dual<N>;
};
}  // namespace Eigen
