#pragma once
// Fixed-step simulation loop: integrate a model from x0 over [0, t_final] with rotor speeds from
// any input source u(t, x) (a constant, a Schedule, a controller, a Python callable through the
// bindings). The input is sampled at the start of each step and held over it.
//
// Errors at this boundary: bad options throw std::invalid_argument before anything runs; problems
// met during the run (an infeasible rotor command, a non-finite state, the Euler singularity at
// theta = +-90 deg) stop the loop and are reported through Trajectory::status and ::message, with
// every sample up to that point kept.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../integrate/fixed_step.hpp"
#include "../rotation.hpp"
#include "../scalar.hpp"
#include "../state.hpp"

namespace quadcopter {

enum class Method { euler, rk4 };

inline const char* to_string(Method m) noexcept {
  switch (m) {
    case Method::euler: return "euler";
    case Method::rk4: return "rk4";
  }
  return "?";
}
inline Method method_from_string(const std::string& name) {
  if (name == "euler") return Method::euler;
  if (name == "rk4") return Method::rk4;
  throw std::invalid_argument("unknown integration method '" + name + "'; valid methods: euler, rk4");
}

struct SimulateOptions {
  double t_final = 1.0;    ///< end time [s], >= 0; the run starts at t = 0
  double dt = 1e-3;        ///< fixed step [s], > 0; the last step is shortened to land on t_final
  Method method = Method::rk4;
  int record_every = 1;    ///< keep every k-th step (the first and last samples are always kept)
};

enum class Status { success, infeasible_input, non_finite_state, euler_singularity };

inline const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::success: return "success";
    case Status::infeasible_input: return "infeasible_input";
    case Status::non_finite_state: return "non_finite_state";
    case Status::euler_singularity: return "euler_singularity";
  }
  return "?";
}

/// Samples of a run: t (n), x (n x 12, row-major like NumPy), u (n x 4) = input applied from t on
/// (the last row repeats the final input).
template <class Scalar>
struct Trajectory {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> t;
  Eigen::Matrix<Scalar, Eigen::Dynamic, kStateSize, Eigen::RowMajor> x;
  Eigen::Matrix<Scalar, Eigen::Dynamic, kInputSize, Eigen::RowMajor> u;
  Status status = Status::success;
  std::string message;
  long steps = 0;  ///< integration steps taken
  bool ok() const noexcept { return status == Status::success; }
};

/// Throws std::invalid_argument with a clear message when options are unusable.
inline void validate_options(const SimulateOptions& opt) {
  if (!(std::isfinite(opt.dt) && opt.dt > 0.0)) {
    std::ostringstream os;
    os << "simulate: step dt = " << opt.dt << " must be finite and > 0";
    throw std::invalid_argument(os.str());
  }
  if (!(std::isfinite(opt.t_final) && opt.t_final >= 0.0)) {
    std::ostringstream os;
    os << "simulate: t_final = " << opt.t_final << " must be finite and >= 0";
    throw std::invalid_argument(os.str());
  }
  if (opt.record_every < 1) throw std::invalid_argument("simulate: record_every must be >= 1");
  if (opt.t_final / opt.dt > 1e10) throw std::invalid_argument("simulate: t_final / dt exceeds 1e10 steps");
}

/// Throws std::invalid_argument when x0 is not finite or sits on the model's attitude singularity.
template <class Model>
void validate_initial_state(const Model&, const typename Model::State& x0) {
  for (int i = 0; i < x0.size(); ++i)
    if (!std::isfinite(value_of(x0[i])))
      throw std::invalid_argument(std::string("simulate: initial state component ") + kStateNames[i] +
                                  " is not finite");
  if (!(std::abs(Model::singularity_measure(x0)) > kEulerSingularityCos))
    throw std::invalid_argument(std::string("simulate: initial state is singular: ") + Model::kSingularityName);
}

/// Why a new state stops the run (Status::success when it does not). A step can jump over the
/// singularity, so a sign change of the model's singularity measure also counts.
template <class Model>
Status check_state(const typename Model::State& x, double measure_before) noexcept {
  if (!x.allFinite()) return Status::non_finite_state;
  const double m = Model::singularity_measure(x);
  if (!(std::abs(m) > kEulerSingularityCos) || m * measure_before < 0.0) return Status::euler_singularity;
  return Status::success;
}

template <class Model, class InputFn>
Trajectory<typename Model::Scalar> simulate(const Model& model, const typename Model::State& x0,
                                            InputFn&& input, const SimulateOptions& opt) {
  using Scalar = typename Model::Scalar;
  using State = typename Model::State;
  using Input = typename Model::Input;
  validate_options(opt);
  validate_initial_state(model, x0);

  // Step count: the last step is shortened so the run ends exactly at t_final.
  const double ratio = opt.t_final / opt.dt;
  long n_steps = static_cast<long>(std::ceil(ratio - 1e-9 * (ratio > 1.0 ? ratio : 1.0)));
  if (n_steps < 0) n_steps = 0;
  const long n_samples = n_steps == 0 ? 1 : (n_steps - 1) / opt.record_every + 2;

  Trajectory<Scalar> tr;
  tr.t.resize(n_samples);
  tr.x.resize(n_samples, kStateSize);
  tr.u.resize(n_samples, kInputSize);

  const double wmax = value_of(model.params().omega_max);
  State x = x0;
  long k_sample = 0;
  auto record = [&](double t, const State& xs, const Input& us) {
    tr.t[k_sample] = Scalar(t);
    tr.x.row(k_sample) = xs.transpose();
    tr.u.row(k_sample) = us.transpose();
    ++k_sample;
  };
  auto finish = [&](Status s, std::string msg) {
    tr.status = s;
    tr.message = std::move(msg);
    tr.t.conservativeResize(k_sample);
    tr.x.conservativeResize(k_sample, kStateSize);
    tr.u.conservativeResize(k_sample, kInputSize);
    return tr;
  };

  Input u = input(Scalar(0), x);
  for (long k = 0; k < n_steps; ++k) {
    const double t = static_cast<double>(k) * opt.dt;
    if (k > 0) u = input(Scalar(t), x);
    for (int i = 0; i < kInputSize; ++i) {
      const double w = value_of(u[i]);
      if (!(w >= 0.0 && w <= wmax)) {  // also rejects NaN
        record(t, x, u);
        std::ostringstream os;
        os << "simulate: infeasible rotor command at t = " << t << " s: rotor " << (i + 1) << " speed "
           << w << " rad/s is outside [0, " << wmax << "]";
        return finish(Status::infeasible_input, os.str());
      }
    }
    if (k % opt.record_every == 0) record(t, x, u);
    const double t_next = k + 1 == n_steps ? opt.t_final : static_cast<double>(k + 1) * opt.dt;
    const Scalar h = Scalar(t_next - t);
    const double measure_before = Model::singularity_measure(x);
    x = opt.method == Method::rk4 ? rk4_step(model, x, u, h) : euler_step(model, x, u, h);
    tr.steps = k + 1;
    if (const Status s = check_state<Model>(x, measure_before); s != Status::success) {
      record(t_next, x, u);
      std::ostringstream os;
      os << "simulate: stopped at t = " << t_next << " s: "
         << (s == Status::non_finite_state ? "the state is no longer finite" : Model::kSingularityName);
      return finish(s, os.str());
    }
  }
  record(opt.t_final, x, u);
  return finish(Status::success, "");
}

}  // namespace quadcopter
