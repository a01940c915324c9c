#pragma once
// A second-order jet: a value with its first and second time derivatives, propagated exactly by
// the chain rule. Trajectory inversion (Luukkonen 2011, section 5: "the angular velocities and
// accelerations can be calculated from [the angles] with simple derivation") runs the templated
// eq. (26) on jets, so phi_dot, phi_ddot, theta_dot, theta_ddot are exact, not finite differences.
#include <cmath>

namespace quadcopter {

template <class T = double>
struct Jet2 {
  T v{}, d{}, dd{};  ///< value, d/dt, d^2/dt^2

  Jet2() = default;
  constexpr Jet2(T value, T first = T(0), T second = T(0)) noexcept : v(value), d(first), dd(second) {}  // NOLINT

  friend Jet2 operator+(const Jet2& a, const Jet2& b) noexcept { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
  friend Jet2 operator-(const Jet2& a, const Jet2& b) noexcept { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
  friend Jet2 operator-(const Jet2& a) noexcept { return {-a.v, -a.d, -a.dd}; }
  friend Jet2 operator*(const Jet2& a, const Jet2& b) noexcept {
    return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + T(2) * a.d * b.d + a.v * b.dd};
  }
  friend Jet2 operator/(const Jet2& a, const Jet2& b) noexcept {
    const T q = a.v / b.v;
    const T qd = (a.d - q * b.d) / b.v;
    return {q, qd, (a.dd - T(2) * qd * b.d - q * b.dd) / b.v};
  }
  friend Jet2 operator*(T s, const Jet2& a) noexcept { return {s * a.v, s * a.d, s * a.dd}; }
  friend Jet2 operator*(const Jet2& a, T s) noexcept { return s * a; }
  friend Jet2 operator+(const Jet2& a, T s) noexcept { return {a.v + s, a.d, a.dd}; }
  friend Jet2 operator-(const Jet2& a, T s) noexcept { return {a.v - s, a.d, a.dd}; }

  /// f(a) with f(v), f'(v), f''(v) given.
  static Jet2 chain(const Jet2& a, T f, T f1, T f2) noexcept { return {f, f1 * a.d, f2 * a.d * a.d + f1 * a.dd}; }
  friend Jet2 sin(const Jet2& a) noexcept {
    using std::sin, std::cos;
    const T s = sin(a.v);
    return chain(a, s, cos(a.v), -s);
  }
  friend Jet2 cos(const Jet2& a) noexcept {
    using std::sin, std::cos;
    const T c = cos(a.v);
    return chain(a, c, -sin(a.v), -c);
  }
  friend Jet2 sqrt(const Jet2& a) noexcept {
    using std::sqrt;
    const T r = sqrt(a.v);
    return chain(a, r, T(0.5) / r, T(-0.25) / (r * a.v));
  }
  friend Jet2 asin(const Jet2& a) noexcept {
    using std::asin, std::sqrt;
    const T w = T(1) - a.v * a.v;
    const T f1 = T(1) / sqrt(w);
    return chain(a, asin(a.v), f1, a.v * f1 / w);
  }
  friend Jet2 atan(const Jet2& a) noexcept {
    using std::atan;
    const T w = T(1) / (T(1) + a.v * a.v);
    return chain(a, atan(a.v), w, T(-2) * a.v * w * w);
  }
};

}  // namespace quadcopter
