#pragma once
// Wind as a deterministic function of time (and a seed): quadcopter::wind::Constant, Gust, Dryden and
// their Sum, each with velocity(t) -> wind velocity [m/s] in the world frame. Pure: the same object
// and t give the same value, nothing changes when it is evaluated, so a right-hand side that reads it
// stays a function of (t, x, u).
//
// Dryden turbulence, MIL-F-8785C (section 3.7.2.1), temporal form with the airspeed V (Omega = omega / V):
//   Phi_u(omega) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u omega / V)^2)
//   Phi_v(omega) = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v omega / V)^2) / (1 + (L_v omega / V)^2)^2,  w alike,
// one-sided [(m/s)^2 / (rad/s)], each integrating to sigma^2 over omega in [0, inf). MIL-HDBK-1797
// writes the lateral and vertical forms with 2 L (1 + 12 (L Omega)^2) / (1 + 4 (L Omega)^2)^2: the
// same spectrum with its L half of this one's (docs/wind.md). u, v, w are taken along x_W, y_W, z_W.
//
// Realisation: spectral synthesis on a periodic grid. With period P and M = P / dt grid points,
//   u(t) = sum_{k=1}^{M/2 - 1} sqrt(2 Phi_u(omega_k) d_omega) cos(omega_k t + phi_k),  omega_k = k d_omega = 2 pi k / P,
// phases phi_k uniform in [0, 2 pi) from the seed (std::mt19937_64, fully specified: the same on every
// platform), summed once by an inverse FFT onto the grid; velocity(t) interpolates it linearly and
// repeats with period P. Its variance is sum Phi d_omega (Dryden::realised_variance): sigma^2 less
// about Phi(0) d_omega / 2 at the low end (the sum starts at k = 1) and the spectrum above pi / dt.
//
// Many drones, one realisation (issue 31): Spec::offset [s] reads the realisation that much later,
// velocity(t) = u(t + offset) (on the grid: t / dt + offset / dt). shifted(offset) and fleet(n) are
// copies that share the grid (immutable, held by a shared_ptr), so a fleet costs one grid and no
// FFT per drone. fleet(n) spaces the drones' offsets period / n apart: two drones never read the same
// stretch while a flight is shorter than period / n, and at equal times their winds correlate as
// the spectrum's autocorrelation at that lag: exp(-V tau / L_u) for u, (1 - V tau / 2 L)
// exp(-V tau / L) for v and w (docs/wind.md, "Fleets").
#include <cmath>
#include <algorithm>
#include <complex>
#include <cstdint>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/FFT>

namespace quadcopter::wind {

using Vector3d = Eigen::Vector3d;

namespace detail {
inline void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}
inline bool finite3(const Vector3d& v) noexcept { return v.allFinite(); }
}  // namespace detail

/// A constant wind v_W [m/s], world frame.
struct Constant {
  Vector3d v_W = Vector3d::Zero();
  explicit Constant(const Vector3d& v = Vector3d::Zero()) : v_W(v) {
    detail::require(detail::finite3(v), "wind::Constant: the velocity must be finite");
  }
  Vector3d velocity(double /*t*/) const noexcept { return v_W; }
};

/// The discrete gust of MIL-F-8785C (3.7.2.3), "1 - cosine", per world axis: 0 before `start`,
/// amplitude / 2 (1 - cos(pi (t - start) / rise)) for start <= t <= start + rise, then `amplitude`
/// (the standard's gust length d_m flown at airspeed V is rise = d_m / V). With `hold` > 0 it stays
/// at its peak for `hold` seconds, then returns along the mirrored cosine over `rise` (a gust that
/// passes); hold < 0 (the default): it stays.
struct Gust {
  Vector3d amplitude = Vector3d::Zero();  ///< [m/s], world frame
  double start = 0.0;                     ///< [s]
  double rise = 1.0;                      ///< [s], > 0
  double hold = -1.0;                     ///< [s]; < 0: the gust stays at its peak

  Gust(const Vector3d& amplitude_, double start_, double rise_, double hold_ = -1.0)
      : amplitude(amplitude_), start(start_), rise(rise_), hold(hold_) {
    detail::require(detail::finite3(amplitude) && std::isfinite(start) && std::isfinite(hold),
                    "wind::Gust: amplitude, start and hold must be finite");
    detail::require(std::isfinite(rise) && rise > 0.0, "wind::Gust: rise must be finite and > 0 [s]");
  }

  /// The shape in [0, 1] at time t.
  double shape(double t) const noexcept {
    constexpr double kPi = 3.14159265358979323846;
    double s = t - start;
    if (s <= 0.0) return 0.0;
    if (hold >= 0.0 && s > rise + hold) {  // the way back: the rise mirrored
      s = 2.0 * rise + hold - s;
      if (s <= 0.0) return 0.0;
    }
    if (s >= rise) return 1.0;
    return 0.5 * (1.0 - std::cos(kPi * s / rise));
  }
  Vector3d velocity(double t) const noexcept { return shape(t) * amplitude; }
};

/// Dryden turbulence (see the file comment), one seeded realisation.
class Dryden {
 public:
  struct Spec {
    Vector3d sigma = Vector3d(1.0, 1.0, 0.5);   ///< intensities sigma_u, sigma_v, sigma_w [m/s], >= 0
    Vector3d scale = Vector3d(50.0, 25.0, 5.0);  ///< scale lengths L_u, L_v, L_w [m], > 0
    double airspeed = 5.0;                       ///< V [m/s], > 0: turns the spatial spectrum into a temporal one
    std::uint64_t seed = 0;
    double period = 1024.0;  ///< [s], > 0: the realisation repeats after it
    double dt = 0.01;        ///< grid step [s], > 0; period / dt: an even whole number >= 4, no prime factor above 5
    double offset = 0.0;     ///< [s], finite: velocity(t) reads the realisation at t + offset
  };

  explicit Dryden(const Spec& spec) : spec_(spec) {
    using detail::require;
    const Vector3d& s = spec.sigma;
    require(s.allFinite() && s.minCoeff() >= 0.0, "wind::Dryden: sigma (intensities) must be finite and >= 0 [m/s]");
    require(spec.scale.allFinite() && spec.scale.minCoeff() > 0.0,
            "wind::Dryden: scale (lengths L_u, L_v, L_w) must be finite and > 0 [m]");
    require(std::isfinite(spec.airspeed) && spec.airspeed > 0.0, "wind::Dryden: airspeed must be finite and > 0 [m/s]");
    require(std::isfinite(spec.period) && spec.period > 0.0 && std::isfinite(spec.dt) && spec.dt > 0.0,
            "wind::Dryden: period and dt must be finite and > 0 [s]");
    require(std::isfinite(spec.offset), "wind::Dryden: offset must be finite [s]");
    const double m = spec.period / spec.dt;
    require(std::abs(m - std::round(m)) <= 1e-9 * m && m >= 4.0 && std::fmod(std::round(m), 2.0) == 0.0 && m <= 1e8,
            "wind::Dryden: period / dt must be an even whole number in [4, 1e8]");
    n_ = static_cast<std::int64_t>(std::round(m));
    // The FFT's cost has a term in the largest prime factor of the grid size (no Bluestein fallback
    // in Eigen's kissfft): only sizes 2^a 3^b 5^c, which the default 102400 = 2^12 5^2 is.
    if (!smooth(n_)) {
      std::int64_t next = n_ + 2;
      while (!smooth(next)) next += 2;
      std::ostringstream os;
      os << "wind::Dryden: period / dt = " << n_ << " must have no prime factor above 5 (an FFT-friendly grid); "
         << next << " is the next one that has none";
      throw std::invalid_argument(os.str());
    }
    auto grid = std::make_shared<std::vector<double>>(static_cast<std::size_t>(3 * n_));
    std::mt19937_64 rng(spec.seed);
    auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };  // [0, 1), portable
    constexpr double kTwoPi = 6.283185307179586476925286766559;
    const double d_omega = kTwoPi / spec.period;
    Eigen::FFT<double> fft;
    fft.SetFlag(Eigen::FFT<double>::Unscaled);
    std::vector<std::complex<double>> c(static_cast<std::size_t>(n_)), u(static_cast<std::size_t>(n_));
    for (int axis = 0; axis < 3; ++axis) {
      std::fill(c.begin(), c.end(), std::complex<double>(0.0, 0.0));
      double var = 0.0;
      for (std::int64_t k = 1; k < n_ / 2; ++k) {  // phases drawn for every k, axis by axis: a fixed order
        const double phi = kTwoPi * uniform();
        const double omega = static_cast<double>(k) * d_omega;
        const double power = psd(axis, omega) * d_omega;  // (m/s)^2 in this bin
        var += power;
        // sqrt(2 P) cos(omega t + phi) = Re(sqrt(2 P) e^{i phi} e^{i omega t})
        c[static_cast<std::size_t>(k)] = std::polar(std::sqrt(2.0 * power), phi);
      }
      variance_[axis] = var;
      fft.inv(u.data(), c.data(), static_cast<Eigen::Index>(n_));  // sum_k c_k e^{+2 pi i k n / N}
      for (std::int64_t j = 0; j < n_; ++j) (*grid)[static_cast<std::size_t>(3 * j + axis)] = u[static_cast<std::size_t>(j)].real();
    }
    // Finite settings can still overflow (sigma^2 L / V beyond double's range, sigma >= 1e154) or
    // underflow to 0 / 0: refused here rather than flown as a NaN or infinite wind.
    bool finite = std::isfinite(variance_.sum());
    for (double v : *grid) finite = finite && std::isfinite(v);
    if (!finite) {
      std::ostringstream os;
      os << "wind::Dryden: the realisation is not finite for sigma = " << s.transpose() << " m/s, scale = "
         << spec.scale.transpose() << " m, airspeed = " << spec.airspeed
         << " m/s (sigma^2 scale / airspeed overflows or underflows double precision)";
      throw std::invalid_argument(os.str());
    }
    grid_ = std::move(grid);
    origin_ = origin_of(spec.offset);
  }

  /// The same realisation read `offset` [s] later than its start (Spec::offset): a copy that shares
  /// this one's grid, no FFT.
  Dryden shifted(double offset) const {
    detail::require(std::isfinite(offset), "wind::Dryden: offset must be finite [s]");
    Dryden d = *this;
    d.spec_.offset = offset;
    d.origin_ = origin_of(offset);
    return d;
  }
  /// n drones in this realisation: drone i reads it at offset + i period / n (shifted). They share
  /// one grid; see the file comment for what separates them.
  std::vector<Dryden> fleet(std::int64_t n) const {
    detail::require(n >= 1 && n <= n_, "wind::Dryden: a fleet needs 1 <= n <= grid_size() drones (period / dt)");
    std::vector<Dryden> out;
    out.reserve(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i)
      out.push_back(shifted(spec_.offset + spec_.period * static_cast<double>(i) / static_cast<double>(n)));
    return out;
  }

  /// True when n has no prime factor above 5.
  static bool smooth(std::int64_t n) noexcept {
    for (std::int64_t f : {2, 3, 5})
      while (n > 1 && n % f == 0) n /= f;
    return n == 1;
  }

  /// One-sided temporal PSD [(m/s)^2 / (rad/s)] of axis 0 (u), 1 (v) or 2 (w) at omega [rad/s].
  static double psd(double sigma, double scale, double airspeed, int axis, double omega) noexcept {
    constexpr double kPi = 3.14159265358979323846;
    const double a = scale * omega / airspeed, a2 = a * a;
    if (axis == 0) return sigma * sigma * 2.0 * scale / (kPi * airspeed) / (1.0 + a2);
    return sigma * sigma * scale / (kPi * airspeed) * (1.0 + 3.0 * a2) / ((1.0 + a2) * (1.0 + a2));
  }
  double psd(int axis, double omega) const noexcept {
    return psd(spec_.sigma[axis], spec_.scale[axis], spec_.airspeed, axis, omega);
  }

  /// The wind [m/s] at time t [s] (any real t: the realisation repeats with the period).
  Vector3d velocity(double t) const noexcept { return at(grid_->data(), n_, t / spec_.dt + origin_); }

  /// The realisation on grid `g` (n x 3) at grid position s (steps of dt from its start, any real
  /// s: it repeats every n), linearly interpolated. What velocity and the batch lanes' shared
  /// Dryden (batch/lane_winds.hpp, LaneWinds) both evaluate: the same bits.
  static Vector3d at(const double* g, std::int64_t n, double s) noexcept {
    s = wrap(s, n);
    const auto j = static_cast<std::int64_t>(s);
    const double f = s - static_cast<double>(j);
    const std::int64_t j1 = j + 1 == n ? 0 : j + 1;
    Vector3d v;
    for (int a = 0; a < 3; ++a) v[a] = (1.0 - f) * g[3 * j + a] + f * g[3 * j1 + a];
    return v;
  }
  /// s taken into [0, n): fmod's result, with no libm call in the first two periods.
  static double wrap(double s, std::int64_t n) noexcept {
    const double nd = static_cast<double>(n);
    if (s >= 0.0 && s < nd) return s;
    if (s >= nd && s < 2.0 * nd) return s - nd;  // exact (Sterbenz), as fmod is
    s = std::fmod(s, nd);
    if (s < 0.0) s += nd;
    if (!(s < nd)) s = 0.0;  // rounding up to n, or a non-finite t
    return s;
  }

  /// The variance of each axis of this realisation's spectrum, sum Phi d_omega [(m/s)^2].
  const Vector3d& realised_variance() const noexcept { return variance_; }
  const Spec& spec() const noexcept { return spec_; }
  std::int64_t grid_size() const noexcept { return n_; }
  /// The grid (grid_size() x 3, row-major): shared by copies, shifted() and fleet().
  const double* grid() const noexcept { return grid_->data(); }
  /// Where velocity(0) reads the grid: offset / dt taken into [0, grid_size()).
  double origin() const noexcept { return origin_; }

 private:
  Spec spec_;
  std::int64_t n_ = 0;
  Vector3d variance_ = Vector3d::Zero();
  double origin_ = 0.0;                              // offset / dt in [0, n_): origin_of

  // offset / dt in [0, n): t / dt + origin stays in the first two periods, where the wrap is a
  // subtraction, while t < period (and keeps its resolution for a large offset).
  double origin_of(double offset) const {
    const double o = offset / spec_.dt;
    detail::require(std::isfinite(o), "wind::Dryden: offset / dt must be finite");
    return wrap(o, n_);
  }
  std::shared_ptr<const std::vector<double>> grid_;  // n x 3, immutable: copies share it
};

/// A sum of winds (any of the above), itself a wind.
class Sum {
 public:
  using Part = std::variant<Constant, Gust, Dryden>;
  Sum() = default;
  explicit Sum(std::vector<Part> parts) : parts_(std::move(parts)) {}
  void add(Part p) { parts_.push_back(std::move(p)); }
  Vector3d velocity(double t) const noexcept {
    Vector3d v = Vector3d::Zero();
    for (const Part& p : parts_) v += std::visit([t](const auto& w) { return w.velocity(t); }, p);
    return v;
  }
  const std::vector<Part>& parts() const noexcept { return parts_; }

 private:
  std::vector<Part> parts_;
};

}  // namespace quadcopter::wind
