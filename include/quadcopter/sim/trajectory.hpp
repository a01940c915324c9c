#pragma once
// What a simulate() run returns: the samples (Trajectory), how the run ended (Status), the
// integrator's counters (SolverStats) and the events it found (EventHit); and the Recorder the
// loops append samples with. Sized by the model (kStates, kInputs); the defaults are the 12
// states and 4 rotor speeds of the quadrotor models, so Trajectory<double> is theirs.
#include <algorithm>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "../scalar.hpp"
#include "../state.hpp"

namespace quadcopter {

enum class Status {
  success,            ///< reached t_final
  infeasible_input,   ///< a rotor command outside [0, omega_max]
  non_finite_state,
  euler_singularity,
  event,              ///< stopped at a terminal event (a normal end: ok() is true)
  too_much_work,      ///< max_steps taken before t_final
  step_too_small,     ///< the step size underflowed (RK45)
  solver_error,       ///< CVODE failed (error-test or convergence failures, ...); message names the flag
  cancelled,          ///< SimulateOptions::should_stop returned true
  input_error,        ///< the input (a controller) threw; Trajectory::error holds the exception
};

inline const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::success: return "success";
    case Status::infeasible_input: return "infeasible_input";
    case Status::non_finite_state: return "non_finite_state";
    case Status::euler_singularity: return "euler_singularity";
    case Status::event: return "event";
    case Status::too_much_work: return "too_much_work";
    case Status::step_too_small: return "step_too_small";
    case Status::solver_error: return "solver_error";
    case Status::cancelled: return "cancelled";
    case Status::input_error: return "input_error";
  }
  return "?";
}

/// Integrator counters of a run. Fixed-step methods fill steps, rhs_evals and input_updates.
struct SolverStats {
  long steps = 0;               ///< accepted steps
  long rhs_evals = 0;           ///< right-hand-side evaluations, all included
  long rhs_evals_jacobian = 0;  ///< ... of which for difference-quotient Jacobians (CVODE, jacobian = fd)
  long jac_evals = 0;           ///< Jacobian evaluations (CVODE)
  long err_test_fails = 0;      ///< rejected steps: local error test failures
  long nonlin_iters = 0;        ///< Newton iterations (CVODE)
  long nonlin_conv_fails = 0;   ///< Newton convergence failures (CVODE)
  long lin_setups = 0;          ///< Newton matrix set-ups (CVODE)
  long root_evals = 0;          ///< evaluations of the event functions
  long input_updates = 0;       ///< input samples (zero-order-hold updates), t = 0 included; with
                                ///< continuous control and a variable-step method: every evaluation
  long reinits = 0;             ///< solver restarts at input updates whose sample changed
};

/// The fields of SolverStats, listed once: fn(name, member pointer) for each, in declaration order.
/// The bindings build the Python SolverStats (attributes, mapping access, repr, equality) from it.
template <class Fn>
void for_each_stat(Fn&& fn) {
  fn("steps", &SolverStats::steps);
  fn("rhs_evals", &SolverStats::rhs_evals);
  fn("rhs_evals_jacobian", &SolverStats::rhs_evals_jacobian);
  fn("jac_evals", &SolverStats::jac_evals);
  fn("err_test_fails", &SolverStats::err_test_fails);
  fn("nonlin_iters", &SolverStats::nonlin_iters);
  fn("nonlin_conv_fails", &SolverStats::nonlin_conv_fails);
  fn("lin_setups", &SolverStats::lin_setups);
  fn("root_evals", &SolverStats::root_evals);
  fn("input_updates", &SolverStats::input_updates);
  fn("reinits", &SolverStats::reinits);
}

/// An event located during a run, on a model of N states.
template <int N>
struct BasicEventHit {
  int index = 0;       ///< position in SimulateOptions::events
  std::string name;
  double t = 0.0;      ///< [s]
  int direction = 0;   ///< +1: g increased through 0, -1: decreased
  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();
};
/// An event located during a run of a 12-state model.
using EventHit = BasicEventHit<kStateSize>;

namespace detail {
/// Storage order of an n x C sample matrix: row-major like NumPy (Eigen has no row-major column).
template <int C>
inline constexpr int kSampleLayout = C == 1 ? Eigen::ColMajor : Eigen::RowMajor;
}  // namespace detail

/// Samples of a run: t (n), x (n x N, row-major like NumPy), u (n x M) = input applied from t on
/// (the last row repeats the final input). N, M: the model's kStates, kInputs (12 and 4 for the
/// quadrotor models, the defaults).
template <class Scalar, int N = kStateSize, int M = kInputSize>
struct Trajectory {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> t;
  Eigen::Matrix<Scalar, Eigen::Dynamic, N, detail::kSampleLayout<N>> x;
  Eigen::Matrix<Scalar, Eigen::Dynamic, M, detail::kSampleLayout<M>> u;
  Status status = Status::success;
  std::string message;
  long steps = 0;  ///< integration steps taken (accepted)
  SolverStats stats;
  std::vector<BasicEventHit<N>> events;
  /// Status::input_error: what the input threw (std::rethrow_exception(tr.error) to handle it as such).
  std::exception_ptr error;
  /// Reached t_final, or stopped at a terminal event.
  bool ok() const noexcept { return status == Status::success || status == Status::event; }
};

/// What simulate() returns for Model: its scalar, kStates and kInputs.
template <class Model>
using TrajectoryOf = Trajectory<typename Model::Scalar, Model::kStates, Model::kInputs>;

namespace detail {

/// Appends samples to a Trajectory, growing geometrically when the count is not known up front.
template <class Scalar, int N, int M>
class Recorder {
 public:
  explicit Recorder(Trajectory<Scalar, N, M>& tr, long capacity) : tr_(tr) { reserve(std::max(capacity, 1L)); }
  template <class X, class U>
  void push(double t, const X& x, const U& u) {
    if (n_ == tr_.t.size()) reserve(2 * n_ + 16);
    tr_.t[n_] = Scalar(t);
    tr_.x.row(n_) = x.transpose();
    tr_.u.row(n_) = u.transpose();
    ++n_;
  }
  Eigen::Index size() const noexcept { return n_; }
  double last_t() const noexcept { return n_ > 0 ? static_cast<double>(value_of(tr_.t[n_ - 1])) : -1.0; }
  Trajectory<Scalar, N, M>& finish(Status s, std::string msg) {
    tr_.status = s;
    tr_.message = std::move(msg);
    tr_.t.conservativeResize(n_);
    tr_.x.conservativeResize(n_, N);
    tr_.u.conservativeResize(n_, M);
    return tr_;
  }

 private:
  void reserve(Eigen::Index n) {
    tr_.t.conservativeResize(n);
    tr_.x.conservativeResize(n, N);
    tr_.u.conservativeResize(n, M);
  }
  Trajectory<Scalar, N, M>& tr_;
  Eigen::Index n_ = 0;
};

}  // namespace detail

}  // namespace quadcopter
