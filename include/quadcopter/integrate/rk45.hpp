#pragma once
// Dormand-Prince 5(4) with error control and dense output, templated on the model like rk4_step.
//
//   dp5_step(model, x, u, h)      one fifth-order step of fixed size h (no error control)
//   Rk45<Model>                   adaptive integrator: FSAL, RMS error norm with rtol and per-state
//                                 atol, PI step-size controller, Hairer's initial step, maximum step,
//                                 and the DP5 continuous extension (4th order) on the last step
//   find_root(f, a, b, fa, fb)    Brent's method, used to locate events on the dense output
//
// The input u is held constant over every step (zero-order hold); restart() starts a new segment
// with a new input at the current state. Rk45 integrates a model or a system that also sees the
// time (integrate/system.hpp): the closed loop of simulate(control = continuous). Seven fixed-size stage vectors live inside the object:
// stepping, interpolating and root finding never allocate and never throw.
//
// References: Dormand & Prince (1980), J. Comp. Appl. Math. 6(1); Hairer, Norsett & Wanner,
// Solving ODEs I (2nd ed.), II.4-II.6 (step-size control, starting step, dense output of DOPRI5).
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "../scalar.hpp"
#include "system.hpp"

namespace quadcopter {

/// Butcher tableau of Dormand-Prince 5(4): c, a, the 5th-order weights b (= a7j, FSAL), the error
/// weights e = b - b_hat, and Hairer's dense-output coefficients d.
namespace dp5 {
inline constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
inline constexpr double a21 = 1.0 / 5;
inline constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
inline constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
inline constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
inline constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                        a65 = -5103.0 / 18656;
inline constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
                        a76 = 11.0 / 84;
inline constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                        e6 = 22.0 / 525, e7 = -1.0 / 40;
inline constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                        d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                        d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
}  // namespace dp5

namespace detail {
/// Stages 2..7 of one DP5 step from (t, x) with k[0] = f(t, x, u); writes x_new and k[1..6]
/// (k[6] = f(t + h, x_new, u)). Stage i is evaluated at t + c_i h (a model ignores the time; a
/// system, integrate/system.hpp, sees it).
template <class Model>
void dp5_stages(const Model& model, double t, const typename Model::State& x, const typename Model::Input& u,
                const typename Model::Scalar& h, typename Model::State* k, typename Model::State& x_new) noexcept {
  using S = typename Model::Scalar;
  using State = typename Model::State;
  using namespace dp5;
  const double hd = static_cast<double>(value_of(h));
  k[1] = rhs(model, t + c2 * hd, State(x + h * (S(a21) * k[0])), u);
  k[2] = rhs(model, t + c3 * hd, State(x + h * (S(a31) * k[0] + S(a32) * k[1])), u);
  k[3] = rhs(model, t + c4 * hd, State(x + h * (S(a41) * k[0] + S(a42) * k[1] + S(a43) * k[2])), u);
  k[4] = rhs(model, t + c5 * hd, State(x + h * (S(a51) * k[0] + S(a52) * k[1] + S(a53) * k[2] + S(a54) * k[3])), u);
  k[5] = rhs(model, t + hd,
             State(x + h * (S(a61) * k[0] + S(a62) * k[1] + S(a63) * k[2] + S(a64) * k[3] + S(a65) * k[4])), u);
  x_new = x + h * (S(a71) * k[0] + S(a73) * k[2] + S(a74) * k[3] + S(a75) * k[4] + S(a76) * k[5]);
  k[6] = rhs(model, t + hd, x_new, u);
}
}  // namespace detail

/// One Dormand-Prince step of fixed size h with the fifth-order weights (7 evaluations; no FSAL
/// reuse, no error control). Order 5: halving h divides the global error by about 32.
template <class Model>
typename Model::State dp5_step(const Model& model, const typename Model::State& x,
                               const typename Model::Input& u, const typename Model::Scalar& h) noexcept {
  typename Model::State k[7];
  typename Model::State x_new;
  k[0] = model.derivative(x, u);
  detail::dp5_stages(model, 0.0, x, u, h, k, x_new);
  return x_new;
}

/// Settings of the adaptive integrator (absolute tolerances are per state, passed separately).
struct Rk45Settings {
  double rtol = 1e-6;          ///< relative tolerance, > 0
  double max_step = std::numeric_limits<double>::infinity();  ///< largest step [s], > 0
  double first_step = 0.0;     ///< first step [s]; 0 picks it automatically (Hairer's hinit)
  double safety = 0.9;         ///< step-size safety factor
  double min_factor = 0.2;     ///< smallest step ratio h_new / h
  double max_factor = 10.0;    ///< largest step ratio h_new / h
  double beta = 0.04;          ///< PI-controller weight of the previous error (0: plain I controller)
};

enum class Rk45Status {
  ok,              ///< a step was accepted
  step_too_small,  ///< the step size fell below 16 eps |t| without meeting the tolerance
  non_finite,      ///< the derivative at the current state is not finite
};

/// Adaptive Dormand-Prince 5(4) for one model. Usage: start(), then step(t_end) repeatedly; each
/// call takes exactly one accepted step and never passes t_end (it lands on t_end exactly when the
/// proposed step would reach it). dense(t) interpolates within the last accepted step.
template <class Model>
class Rk45 {
 public:
  using Scalar = typename Model::Scalar;
  using State = typename Model::State;
  using Input = typename Model::Input;
  static constexpr int N = Model::kStates;
  using Weights = Eigen::Matrix<double, N, 1>;

  /// The model is held by reference and must outlive the integrator. atol: per-state absolute
  /// tolerances, > 0.
  Rk45(const Model& model, const Rk45Settings& settings, const Weights& atol) noexcept
      : model_(model), set_(settings), atol_(atol) {}

  /// Start at (t, x) with input u; picks the first step for an integration towards t_end.
  Rk45Status start(double t, const State& x, const Input& u, double t_end) noexcept {
    t_ = t_prev_ = t;
    x_ = x_prev_ = x;
    u_ = u;
    err_old_ = 1e-4;
    rejected_last_ = false;
    fsal_pending_ = false;
    k_[0] = detail::rhs(model_, t_, x_, u_);
    ++rhs_evals_;
    if (!finite(k_[0])) return Rk45Status::non_finite;
    h_next_ = set_.first_step > 0.0 ? set_.first_step : initial_step(t_end);
    return Rk45Status::ok;
  }

  /// A new input from the current state on (a zero-order-hold update): the derivative is
  /// re-evaluated and the step-size proposal kept. Interpolation is then valid only at t().
  Rk45Status restart(const Input& u) noexcept {
    u_ = u;
    t_prev_ = t_;
    x_prev_ = x_;
    fsal_pending_ = false;
    rejected_last_ = false;
    k_[0] = detail::rhs(model_, t_, x_, u_);
    ++rhs_evals_;
    ++restarts_;
    return finite(k_[0]) ? Rk45Status::ok : Rk45Status::non_finite;
  }

  /// One accepted step towards t_end (> t()).
  Rk45Status step(double t_end) noexcept {
    if (fsal_pending_) {  // first same as last: f(x_new) of the previous step starts this one
      k_[0] = k_[6];
      fsal_pending_ = false;
    }
    const double h_proposed = std::min(h_next_, set_.max_step);
    for (;;) {
      const double remaining = t_end - t_;
      double h = std::min(h_next_, set_.max_step);
      const bool last = h >= remaining;
      if (last) h = remaining;
      if (!(h > 16.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t_), std::abs(t_end))))
        return Rk45Status::step_too_small;

      detail::dp5_stages(model_, t_, x_, u_, Scalar(h), k_, x_new_);
      rhs_evals_ += 6;
      if (detail::rhs_failed(model_)) return Rk45Status::non_finite;  // the system gave up: no retries
      const double err = error_norm(h);

      if (err <= 1.0) {  // accept
        using std::pow;
        const double fac11 = pow(err, 0.2 - 0.75 * set_.beta);
        double fac = fac11 / pow(err_old_, set_.beta) / set_.safety;  // h_new = h / fac
        fac = std::clamp(fac, 1.0 / set_.max_factor, 1.0 / set_.min_factor);
        double h_new = h / fac;
        if (rejected_last_) h_new = std::min(h_new, h);
        if (last) h_new = std::max(h_new, h_proposed);  // a step shortened to land on t_end says little
        err_old_ = std::max(err, 1e-4);
        h_next_ = h_new;
        rejected_last_ = false;
        t_prev_ = t_;
        x_prev_ = x_;
        t_ = last ? t_end : t_ + h;
        h_last_ = h;
        x_ = x_new_;
        // Back onto the state manifold (a quaternion's unit sphere; no-op for most models). The
        // FSAL stage k_[6] = f(x_new_) is kept: it differs from f(x_) by O(|x_ - x_new_|), i.e. by
        // the local error, which the next step's error estimate sees (docs/quaternion.md).
        detail::project(model_, x_);
        fsal_pending_ = true;
        dense_ready_ = false;
        ++steps_;
        return Rk45Status::ok;
      }
      // reject: shrink (a non-finite error estimate counts as a large error)
      const double fac = std::isfinite(err) ? std::min(1.0 / set_.min_factor, std::pow(err, 0.2) / set_.safety)
                                            : 1.0 / set_.min_factor;
      h_next_ = h / fac;
      rejected_last_ = true;
      ++rejected_;
    }
  }

  /// State at t in [t_prev(), t()] from the DP5 continuous extension (4th order); exact at both ends.
  State dense(double t) const noexcept {
    if (t == t_ || t_ == t_prev_) return x_;
    if (t == t_prev_) return x_prev_;
    if (!dense_ready_) prepare_dense();
    const Scalar th = Scalar((t - t_prev_) / h_last_), th1 = Scalar(1) - th;
    return r_[0] + th * (r_[1] + th1 * (r_[2] + th * (r_[3] + th1 * r_[4])));
  }

  double t() const noexcept { return t_; }
  double t_prev() const noexcept { return t_prev_; }
  const State& x() const noexcept { return x_; }
  const Input& input() const noexcept { return u_; }
  double next_step() const noexcept { return h_next_; }  ///< step-size proposal [s]
  long steps() const noexcept { return steps_; }          ///< accepted steps
  long rejected() const noexcept { return rejected_; }    ///< rejected steps (error-test failures)
  long rhs_evals() const noexcept { return rhs_evals_; }
  long restarts() const noexcept { return restarts_; }

 private:
  static bool finite(const State& v) noexcept {
    for (int i = 0; i < N; ++i)
      if (!std::isfinite(value_of(v[i]))) return false;
    return true;
  }

  double scaled_rms(const State& v, const State& ref) const noexcept {
    double s = 0.0;
    for (int i = 0; i < N; ++i) {
      const double sc = atol_[i] + set_.rtol * std::abs(value_of(ref[i]));
      const double r = value_of(v[i]) / sc;
      s += r * r;
    }
    return std::sqrt(s / N);
  }

  /// RMS norm of the embedded error estimate, scaled by atol + rtol max(|x|, |x_new|).
  double error_norm(double h) const noexcept {
    using namespace dp5;
    double s = 0.0;
    for (int i = 0; i < N; ++i) {
      const double e = h * (e1 * value_of(k_[0][i]) + e3 * value_of(k_[2][i]) + e4 * value_of(k_[3][i]) +
                            e5 * value_of(k_[4][i]) + e6 * value_of(k_[5][i]) + e7 * value_of(k_[6][i]));
      const double sc =
          atol_[i] + set_.rtol * std::max(std::abs(value_of(x_[i])), std::abs(value_of(x_new_[i])));
      const double r = e / sc;
      s += r * r;
    }
    return std::sqrt(s / N);  // NaN if anything was not finite
  }

  /// Hairer's starting step (Solving ODEs I, II.4): h ~ (0.01 / max(|f|, |f'|))^(1/5) in the error norm.
  double initial_step(double t_end) noexcept {
    const double span = std::abs(t_end - t_);
    const double d0 = scaled_rms(x_, x_), d1 = scaled_rms(k_[0], x_);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = std::min({h0, set_.max_step, span > 0.0 ? span : h0});
    const State x1 = x_ + Scalar(h0) * k_[0];
    const State f1 = detail::rhs(model_, t_ + h0, x1, u_);
    ++rhs_evals_;
    const double d2 = scaled_rms(State(f1 - k_[0]), x_) / h0;
    const double dm = std::max(d1, d2);
    const double h1 = (dm <= 1e-15 || !std::isfinite(dm)) ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dm, 0.2);
    double h = std::min(100.0 * h0, h1);
    h = std::min(h, set_.max_step);
    if (span > 0.0) h = std::min(h, span);
    return h;
  }

  void prepare_dense() const noexcept {
    using namespace dp5;
    const Scalar h = Scalar(h_last_);
    const State ydiff = x_ - x_prev_;
    const State bspl = h * k_[0] - ydiff;
    r_[0] = x_prev_;
    r_[1] = ydiff;
    r_[2] = bspl;
    r_[3] = ydiff - h * k_[6] - bspl;
    r_[4] = h * (Scalar(d1) * k_[0] + Scalar(d3) * k_[2] + Scalar(d4) * k_[3] + Scalar(d5) * k_[4] +
                 Scalar(d6) * k_[5] + Scalar(d7) * k_[6]);
    dense_ready_ = true;
  }

  const Model& model_;
  Rk45Settings set_;
  Weights atol_;
  State k_[7];
  State x_, x_prev_, x_new_;
  Input u_;
  mutable State r_[5];
  mutable bool dense_ready_ = false;
  double t_ = 0.0, t_prev_ = 0.0, h_next_ = 0.0, h_last_ = 0.0, err_old_ = 1e-4;
  bool rejected_last_ = false, fsal_pending_ = false;
  long steps_ = 0, rejected_ = 0, rhs_evals_ = 0, restarts_ = 0;
};

/// Brent's method on [a, b] with f(a), f(b) of opposite signs (or one of them 0): a root of f to
/// within tol (absolute, in the argument). f is called at most max_iter times.
template <class F>
double find_root(F&& f, double a, double b, double fa, double fb, double tol, int max_iter = 100) {
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < max_iter; ++it) {
    if ((fb > 0.0) == (fc > 0.0)) {  // keep the root between b and c
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b; b = c; c = a;
      fa = fb; fb = fc; fc = fa;
    }
    const double tol1 = 2.0 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * tol;
    const double xm = 0.5 * (c - b);
    if (std::abs(xm) <= tol1 || fb == 0.0) return b;
    if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb)) {  // interpolate
      double p, q, r;
      const double s = fb / fa;
      if (a == c) {  // secant
        p = 2.0 * xm * s;
        q = 1.0 - s;
      } else {  // inverse quadratic
        q = fa / fc;
        r = fb / fc;
        p = s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0));
        q = (q - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q; else p = -p;
      if (2.0 * p < std::min(3.0 * xm * q - std::abs(tol1 * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = xm;
        e = d;
      }
    } else {  // bisect
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol1 ? d : (xm > 0.0 ? tol1 : -tol1);
    fb = f(b);
  }
  return b;
}

}  // namespace quadcopter
