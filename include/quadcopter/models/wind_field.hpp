#pragma once
// Unmodelled disturbance forces for Luukkonen's checkpoint flight (section 5.1, Fig. 14): a
// seeded random horizontal wind field F_W(xi) added to the Newton-Euler translational dynamics,
//   v_W_dot = (eq. 10, 21) + F_W(x, y) / m,
//   F_W(x, y) = F_mean + sum_k A_k u_k sin(kappa_k . (x, y) + phase_k)   [N], world frame.
// The field depends on position, not time, so the model stays a time-invariant (x, u) -> x_dot
// function that every integrator (and the AutoDiff Jacobian) handles. Reproducible: the same seed
// gives the same field on every platform (std::mt19937_64 is fully specified; the conversion to
// [0, 1) is done here, not by a library distribution).
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

#include "newton_euler.hpp"

namespace quadcopter {

struct WindField {
  static constexpr int kModes = 4;
  Vector2<double> mean = Vector2<double>::Zero();  ///< mean force [N]
  std::array<double, kModes> amplitude{};          ///< [N]
  std::array<Vector2<double>, kModes> direction{};  ///< unit force directions
  std::array<Vector2<double>, kModes> wavevector{};  ///< [rad/m]
  std::array<double, kModes> phase{};                ///< [rad]

  /// A random field: mean force of magnitude `mean_force` in a random direction plus kModes
  /// spatial modes of amplitude up to `gust_force`, wavelengths in [wavelength/2, wavelength].
  static WindField random(std::uint64_t seed, double mean_force, double gust_force, double wavelength = 4.0) {
    if (!(mean_force >= 0.0 && std::isfinite(mean_force)) || !(gust_force >= 0.0 && std::isfinite(gust_force)) ||
        !(wavelength > 0.0 && std::isfinite(wavelength)))
      throw std::invalid_argument("WindField::random: need finite mean_force >= 0, gust_force >= 0, wavelength > 0");
    std::mt19937_64 rng(seed);
    auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };  // [0, 1)
    constexpr double kTwoPi = 6.283185307179586476925286766559;
    WindField w;
    const double a0 = kTwoPi * uniform();
    w.mean = mean_force * Vector2<double>(std::cos(a0), std::sin(a0));
    for (int k = 0; k < kModes; ++k) {
      const auto i = static_cast<std::size_t>(k);
      w.amplitude[i] = gust_force * uniform();
      const double ad = kTwoPi * uniform(), ak = kTwoPi * uniform();
      const double kappa = kTwoPi / (wavelength * (0.5 + 0.5 * uniform()));
      w.direction[i] = Vector2<double>(std::cos(ad), std::sin(ad));
      w.wavevector[i] = kappa * Vector2<double>(std::cos(ak), std::sin(ak));
      w.phase[i] = kTwoPi * uniform();
    }
    return w;
  }

  /// Force at horizontal position (x, y) [N], in any scalar type.
  template <class S>
  Vector2<S> force(const S& x, const S& y) const noexcept {
    using std::sin;
    Vector2<S> f;
    f << S(mean[0]), S(mean[1]);
    for (int k = 0; k < kModes; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const S s = S(amplitude[i]) * sin(S(wavevector[i][0]) * x + S(wavevector[i][1]) * y + S(phase[i]));
      f[0] += S(direction[i][0]) * s;
      f[1] += S(direction[i][1]) * s;
    }
    return f;
  }
};

/// NewtonEuler with the wind field's force on the translational dynamics (not to be confused with
/// WithWind<NewtonEuler>, models/with_wind.hpp, which flies through a wind velocity).
template <class Scalar_>
class NewtonEulerInWindField {
 public:
  using Scalar = Scalar_;
  using State = StateVector<Scalar>;
  using Input = RotorSpeeds<Scalar>;
  static constexpr int kStates = kStateSize;
  static constexpr int kInputs = kInputSize;
  static constexpr std::array<const char*, kStates> kStateNames = ::quadcopter::kStateNames;

  NewtonEulerInWindField(const Params<Scalar>& params, const WindField& wind) : ne_(params), wind_(wind) {}

  const Params<Scalar>& params() const noexcept { return ne_.params(); }
  const WindField& wind() const noexcept { return wind_; }
  const NewtonEuler<Scalar>& base() const noexcept { return ne_; }

  template <class T>
  NewtonEulerInWindField<T> cast() const {
    return NewtonEulerInWindField<T>(ne_.params().template cast<T>(), wind_);
  }

  template <class DX, class DU>
  State derivative(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& omega) const noexcept {
    State xd = ne_.derivative(x, omega);
    const Vector2<Scalar> f = wind_.force(Scalar(x[idx::x]), Scalar(x[idx::y]));
    xd[idx::vx] += f[0] / ne_.params().m;
    xd[idx::vy] += f[1] / ne_.params().m;
    return xd;
  }

  static double singularity_measure(const State& x) noexcept { return NewtonEuler<Scalar>::singularity_measure(x); }
  static constexpr const char* kSingularityName = NewtonEuler<Scalar>::kSingularityName;
  State hover_state(const Vector3<Scalar>& xi = Vector3<Scalar>::Zero(), const Scalar& psi = Scalar(0)) const {
    return ne_.hover_state(xi, psi);
  }
  Input hover_input() const { return ne_.hover_input(); }

 private:
  NewtonEuler<Scalar> ne_;
  WindField wind_;
};

/// The former name (until 2026-12: "windy" read as the time-varying wind of WithWind).
template <class Scalar>
using WindyNewtonEuler [[deprecated("use NewtonEulerInWindField (models/wind_field.hpp)")]] = NewtonEulerInWindField<Scalar>;

}  // namespace quadcopter
