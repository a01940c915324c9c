#pragma once
// A SIMD lane-vector scalar: Lanes<T, W> holds W independent values of T (float or double) and
// behaves like an arithmetic scalar, so the SAME templated model code (NewtonEuler<Lanes>,
// Params<Lanes>, EulerTrig<Lanes>, rk4_step) evaluates W drones at once. The W values are one GCC /
// Clang vector (__attribute__((vector_size)), the only compilers supported), so every operator is a
// register operation of the ISA the translation unit is compiled for (batch/isa.hpp: baseline SSE2 by
// default; AVX2 + FMA or AVX-512 with -mavx2 -mfma, -march=..., or in the Python extension's
// per-level kernels), always inlined, without -ffast-math. Lanes never interact, so a drone's result does not depend on which lane or chunk it
// sits in (bit-identical for any thread count at a given level).
//
// Per-level symbols: everything here (and the kernels of batch/rollout.hpp) lives in an inline
// namespace named after the level (isa_baseline, isa_avx2, isa_avx512), so the instantiations made
// by translation units compiled for different levels are distinct symbols and the linker can never
// substitute one level's code for another's (the ODR hazard of mixing -mavx2 and baseline units).
//
// sin/cos/sqrt/abs are found by ADL (rotation.hpp writes `using std::sin; sin(x)`), and sin/cos
// are the branch-free vectorised sincos of this file: Eigen 3.4 vectorises float sin/cos but not
// double, and std::sin in a lane loop is a scalar libm call per lane.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include <Eigen/Core>

#include "../scalar.hpp"
#include "isa.hpp"

#if defined(__GNUC__) || defined(__clang__)
#define QUADCOPTER_LANE_INLINE inline __attribute__((always_inline))
#else
#error "quadcopter/batch/lanes.hpp needs GCC or Clang (GNU vector extensions); the single-drone headers do not"
#endif

namespace quadcopter::batch {
inline namespace QUADCOPTER_BATCH_ISA_NS {

// ---------------------------------------------------------------------------------------------
// Vectorised sincos on arrays of W values.
//
// Range reduction (Cody-Waite): n = rint(x 2/pi) by the 1.5 2^p "magic number" addition, whose
// low mantissa bits are then n's two's complement (the quadrant n mod 4 needs no float->int
// conversion); r = x - n pi/2 with pi/2 split into parts whose products with n are exact.
//   double: fdlibm's three 33-bit parts (+ tail), the reduced argument kept as hi + lo; exact
//           products for |n| < 2^20, i.e. |x| < 1.6e6 rad (beyond that accuracy degrades):
//           <= 1 ULP for |x| <= 1e5, about 1.6 ULP towards 1e6.
//   float:  Eigen's 4-part split for targets without FMA, accurate for |x| < 2.5e4 rad.
// Kernels on [-pi/4, pi/4]: fdlibm's __kernel_sin/__kernel_cos minimax polynomials (double, with
// the lo correction) and Eigen's psin/pcos float polynomials. The quadrant picks sin or cos and the
// sign with bit operations: no branches, no lookup, every line a lane-wise operation.
// tests/cpp/test_batch.cpp measures the error in ULP against long double (double) and double (float).
template <class T>
struct SincosTraits;

template <>
struct SincosTraits<double> {
  using Bits = std::uint64_t;
  static constexpr int kSignShift = 63;
  static constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  static constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52
  /// |x| below which the reduction is as accurate as documented.
  static constexpr double kMaxAccurate = 1.6e6;
};

template <>
struct SincosTraits<float> {
  using Bits = std::uint32_t;
  static constexpr int kSignShift = 31;
  static constexpr float kTwoOverPi = 0.636619772367581382433f;
  static constexpr float kMagic = 12582912.0f;  // 1.5 * 2^23
  static constexpr float kMaxAccurate = 2.5e4f;
};

namespace detail {

template <class To, class From>
QUADCOPTER_LANE_INLINE To bit_cast(const From& f) noexcept {
  static_assert(sizeof(To) == sizeof(From));
  To t;
  std::memcpy(&t, &f, sizeof(To));
  return t;
}

/// sin and cos of the reduced argument r (+ lo) in [-pi/4, pi/4]; double: fdlibm's kernels.
QUADCOPTER_LANE_INLINE void sincos_kernel(double x, double y, double& s, double& c) noexcept {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = x * x;
  // __kernel_sin(x, y, iy = 1)
  const double v = z * x;
  const double rs = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  s = x - ((z * (0.5 * y - v * rs) - y) - v * S1);
  // __kernel_cos(x, y) for |x| < 0.78: w = 1 - z/2 with its rounding error recovered.
  const double rc = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  c = w + (((1.0 - w) - hz) + (z * rc - x * y));
}

/// float: Eigen 3.4's psin_float/pcos_float polynomials (y unused: the float reduction has no lo).
QUADCOPTER_LANE_INLINE void sincos_kernel(float x, float /*y*/, float& s, float& c) noexcept {
  const float z = x * x;
  float yc = 2.4372266125283204019069671630859375e-05f;
  yc = yc * z + -0.00138865201734006404876708984375f;
  yc = yc * z + 0.041666619479656219482421875f;
  yc = yc * z + -0.5f;
  c = yc * z + 1.0f;
  float ys = -0.0001959234114083702898469196984621021329076029360294342041015625f;
  ys = ys * z + 0.0083326873655616851693794799871284340042620897293090820312500f;
  ys = ys * z + -0.1666666203982298255503735617821803316473960876464843750000000f;
  ys = ys * z;
  s = ys * x + x;
}

/// x - n pi/2 as hi + lo (double: fdlibm's medium-argument reduction without its branches).
QUADCOPTER_LANE_INLINE void reduce(double x, double n, double& hi, double& lo) noexcept {
  constexpr double P1 = 1.57079632673412561417e+00;   // first 33 bits of pi/2
  constexpr double P2 = 6.07710050630396597660e-11;   // next 33 bits
  constexpr double P3 = 2.02226624871116645580e-21;   // next 33 bits
  constexpr double P3t = 8.47842766036889956997e-32;  // pi/2 - (P1 + P2 + P3)
  const double t = x - n * P1;                        // exact for |n| < 2^20
  const double w = n * P2;                            // exact
  hi = t - w;
  // (t - hi) - w is the exact rounding error of hi; the rest of pi/2 is far below ulp(hi), so
  // hi + lo needs no renormalisation (which would also turn sin(-0) into +0).
  lo = ((t - hi) - w) - (n * P3 + n * P3t);
}

QUADCOPTER_LANE_INLINE void reduce(float x, float n, float& hi, float& lo) noexcept {
  // Eigen 3.4 (psincos_float, no-FMA branch): each part has few enough bits for n * part to be exact.
  float r = x - n * 1.5703125f;
  r = r - n * 0.000483989715576171875f;
  r = r + n * 1.62865035235881805419921875e-07f;
  r = r + n * 5.5644315544167710640977020375430583953857421875e-11f;
  hi = r;
  lo = 0.0f;
}

}  // namespace detail

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < W; branch-free, vectorisable, NaN/inf -> NaN.
template <class T, int W>
QUADCOPTER_LANE_INLINE void sincos_lanes(const T* __restrict x, T* __restrict s, T* __restrict c) noexcept {
  using Tr = SincosTraits<T>;
  using Bits = typename Tr::Bits;
  for (int i = 0; i < W; ++i) {
    const T k = x[i] * Tr::kTwoOverPi + Tr::kMagic;  // round to nearest: n sits in k's low bits
    const T n = k - Tr::kMagic;
    const Bits q = detail::bit_cast<Bits>(k);        // quadrant = n mod 4 (two's complement)
    T hi, lo, sr, cr;
    detail::reduce(x[i], n, hi, lo);
    detail::sincos_kernel(hi, lo, sr, cr);
    const Bits swap = Bits(0) - (q & Bits(1));  // all ones in odd quadrants: sin <-> cos
    const Bits sb = detail::bit_cast<Bits>(sr), cb = detail::bit_cast<Bits>(cr);
    const Bits sin_bits = ((cb & swap) | (sb & ~swap)) ^ ((q & Bits(2)) << (Tr::kSignShift - 1));
    const Bits cos_bits = ((sb & swap) | (cb & ~swap)) ^ (((q + Bits(1)) & Bits(2)) << (Tr::kSignShift - 1));
    s[i] = detail::bit_cast<T>(sin_bits);
    c[i] = detail::bit_cast<T>(cos_bits);
  }
}

/// Scalar convenience (tests, one-off use): the same code path with W = 1.
template <class T>
inline void sincos_scalar(T x, T& s, T& c) noexcept {
  sincos_lanes<T, 1>(&x, &s, &c);
}

// ---------------------------------------------------------------------------------------------
/// W values of T, one per drone, with the arithmetic of a scalar. Default-constructed lanes are
/// uninitialised, like a double; construction from an arithmetic value broadcasts it.
namespace detail {
/// Alignment of Lanes<T, W>: the largest power of two dividing its size, at most one register of the
/// compiled level (16 bytes at baseline) and at least alignof(T).
constexpr std::size_t lane_alignment(std::size_t size) noexcept {
  std::size_t a = 1;
  while (size % (2 * a) == 0 && 2 * a <= static_cast<std::size_t>(register_bytes(kCompiledIsa))) a *= 2;
  return a;
}
}  // namespace detail

namespace detail {
/// The lane storage: a GCC/Clang vector of W values of T, so that a copy or an operation is a
/// register operation of the compiled level (W times T wider than a register: split into registers
/// by the compiler). A plain array would be copied through the stack in pieces narrower than the
/// loads that follow (store-forwarding stalls: measured 2x slower at AVX2).
template <class T, int W>
struct LaneStorage {
  static constexpr std::size_t kAlign = lane_alignment(sizeof(T) * W) > alignof(T) ? lane_alignment(sizeof(T) * W) : alignof(T);
  typedef T type __attribute__((vector_size(sizeof(T) * W), aligned(kAlign)));
};
}  // namespace detail

template <class T, int W>
struct Lanes {
  static_assert(std::is_floating_point_v<T>, "Lanes<T, W>: T must be float or double");
  static_assert(W >= 1 && (W & (W - 1)) == 0, "Lanes<T, W>: W must be a power of two");
  using value_type = T;
  using Vec = typename detail::LaneStorage<T, W>::type;
  static constexpr int width = W;
  Vec v;

  Lanes() = default;
  QUADCOPTER_LANE_INLINE constexpr Lanes(const Vec& x) noexcept : v(x) {}
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  QUADCOPTER_LANE_INLINE constexpr Lanes(S s) noexcept : v(Vec{} + static_cast<T>(s)) {}  // NOLINT: implicit, like double

  QUADCOPTER_LANE_INLINE T& operator[](int i) noexcept { return reinterpret_cast<T*>(&v)[i]; }
  QUADCOPTER_LANE_INLINE const T& operator[](int i) const noexcept { return reinterpret_cast<const T*>(&v)[i]; }
  QUADCOPTER_LANE_INLINE T* data() noexcept { return reinterpret_cast<T*>(&v); }
  QUADCOPTER_LANE_INLINE const T* data() const noexcept { return reinterpret_cast<const T*>(&v); }

#define QUADCOPTER_LANE_OP(op)                                                                  \
  QUADCOPTER_LANE_INLINE Lanes& operator op##=(const Lanes& o) noexcept {                       \
    v op## = o.v;                                                                               \
    return *this;                                                                               \
  }                                                                                             \
  friend QUADCOPTER_LANE_INLINE Lanes operator op(const Lanes& a, const Lanes& b) noexcept {    \
    return Lanes(a.v op b.v);                                                                   \
  }
  QUADCOPTER_LANE_OP(+)
  QUADCOPTER_LANE_OP(-)
  QUADCOPTER_LANE_OP(*)
  QUADCOPTER_LANE_OP(/)
#undef QUADCOPTER_LANE_OP

  friend QUADCOPTER_LANE_INLINE Lanes operator-(const Lanes& a) noexcept { return Lanes(-a.v); }
  friend QUADCOPTER_LANE_INLINE Lanes operator+(const Lanes& a) noexcept { return a; }

  friend QUADCOPTER_LANE_INLINE Lanes sin(const Lanes& a) noexcept {
    Lanes s, c;
    sincos_lanes<T, W>(a.data(), s.data(), c.data());
    return s;
  }
  friend QUADCOPTER_LANE_INLINE Lanes cos(const Lanes& a) noexcept {
    Lanes s, c;
    sincos_lanes<T, W>(a.data(), s.data(), c.data());
    return c;
  }
  friend QUADCOPTER_LANE_INLINE void sin_cos(const Lanes& a, Lanes& s, Lanes& c) noexcept {
    sincos_lanes<T, W>(a.data(), s.data(), c.data());
  }
  friend QUADCOPTER_LANE_INLINE Lanes sqrt(const Lanes& a) noexcept {
    Lanes r;
    for (int i = 0; i < W; ++i) r[i] = std::sqrt(a[i]);
    return r;
  }
  friend QUADCOPTER_LANE_INLINE Lanes abs(const Lanes& a) noexcept {
    Lanes r;
    for (int i = 0; i < W; ++i) r[i] = std::abs(a[i]);
    return r;
  }
  friend QUADCOPTER_LANE_INLINE Lanes min(const Lanes& a, const Lanes& b) noexcept { return Lanes(b.v < a.v ? b.v : a.v); }
  friend QUADCOPTER_LANE_INLINE Lanes max(const Lanes& a, const Lanes& b) noexcept { return Lanes(a.v < b.v ? b.v : a.v); }
  friend QUADCOPTER_LANE_INLINE Lanes if_less(const Lanes& a, const Lanes& b, const Lanes& x, const Lanes& y) noexcept {
    return Lanes(a.v < b.v ? x.v : y.v);
  }
  friend QUADCOPTER_LANE_INLINE Lanes nearest_integer(const Lanes& a) noexcept {
    return Lanes((a.v + SincosTraits<T>::kMagic) - SincosTraits<T>::kMagic);
  }
};

/// Boundary code (Params::validate, singularity_measure) reads a plain value with value_of(). For
/// lanes it reads lane 0 only: the batch engine validates every drone's Params<double> and checks
/// every lane's state itself before packing (batch/rollout.hpp) and never relies on this, which
/// exists so that the shared templated code compiles for lanes.
template <class T, int W>
constexpr double value_of(const Lanes<T, W>& s) noexcept {
  return static_cast<double>(s[0]);
}

/// Every lane exactly zero (models skip a term only when no drone of the chunk has it).
template <class T, int W>
constexpr bool is_zero(const Lanes<T, W>& s) noexcept {
  for (int i = 0; i < W; ++i)
    if (s[i] != T(0)) return false;
  return true;
}

/// Default lane width: one register of the compiled level per lane vector (baseline SSE2: 2
/// doubles, 4 floats; AVX2: 4, 8; AVX-512: 8, 16). Measured (benchmarks/README.md): two registers per
/// lane vector are 5-10 % slower at baseline and 1.2-1.6x slower at AVX2 (more live values than
/// registers: the step spills).
template <class T>
inline constexpr int kDefaultWidth = static_cast<int>(register_bytes(kCompiledIsa) / sizeof(T));

}  // namespace QUADCOPTER_BATCH_ISA_NS
}  // namespace quadcopter::batch

namespace quadcopter {
using batch::value_of;  // also for qualified calls quadcopter::value_of(lanes)
using batch::is_zero;
}  // namespace quadcopter

namespace Eigen {
template <class T, int W>
struct NumTraits<quadcopter::batch::Lanes<T, W>> : GenericNumTraits<quadcopter::batch::Lanes<T, W>> {
  using L = quadcopter::batch::Lanes<T, W>;
  using Real = L;
  using NonInteger = L;
  using Nested = L;
  using Literal = T;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    // The costs of one lane, as for T itself, whatever W: Eigen's unrolling decisions (and with them
    // the association of sums such as a lazyProduct's a + (b + c) versus (a + b) + c) then do not
    // depend on the width, so every width and level rounds alike, and like T.
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
  static inline L epsilon() { return L(NumTraits<T>::epsilon()); }
  static inline L dummy_precision() { return L(NumTraits<T>::dummy_precision()); }
  static inline L highest() { return L(NumTraits<T>::highest()); }
  static inline L lowest() { return L(NumTraits<T>::lowest()); }
  static inline int digits10() { return NumTraits<T>::digits10(); }
};
}  // namespace Eigen
