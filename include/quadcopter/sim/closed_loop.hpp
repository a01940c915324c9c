#pragma once
// The system the variable-step methods of simulate() integrate (integrate/system.hpp): the model
// driven by the input, either held (ControlMode::sampled, a zero-order hold between restarts)
// or evaluated inside the right-hand side (ControlMode::continuous): one smooth closed-loop ODE
//   x_dot = f(t, x) = model(x, u(t, x)),
// integrated to the tolerance asked for, without restarts.
//
// The Newton matrix of CVODE (Jacobian::exact) of the closed loop is, by the chain rule,
//   df/dx = A + B du/dx,   A = d model / dx, B = d model / du   (AutoDiff of the model, exact),
// with du/dx from input_jacobian for the library's controllers (AutoDiff of their templated law,
// control/controller.hpp), or the input's own member jacobian(t, x, du_dx) -> bool where it has one,
// and otherwise central differences of the input alone (a Python controller or any callable); Jacobian::finite_difference leaves all of it to
// CVODE's difference quotients. Saturation is a kink of u(t, x): the derivative there is that of
// the active branch, and the error control takes the kink as it takes any loss of smoothness
// (smaller steps around it; no event location). tests/cpp/test_closed_loop.cpp flies a saturated
// closed loop against a reference.
//
// Failures inside the right-hand side cannot leave it: the solvers call it from noexcept code and
// from C. An infeasible command at a trial state makes the step fail (NaN: RK45 rejects it, CVODE
// retries smaller), while the driver (sim/adaptive_loop.hpp) checks the command on every accepted
// state and ends the run there with Status::infeasible_input. An exception the input throws is kept,
// every later evaluation returns NaN at once, failed() tells the solver to stop (no retries), and the
// driver ends the run with Status::input_error, the samples so far and the exception in
// Trajectory::error; the solver's memory is freed by its owner as usual.
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "../analysis/linearize.hpp"
#include "../control/controller.hpp"
#include "../scalar.hpp"
#include "checks.hpp"
#include "input.hpp"
#include "trajectory.hpp"

namespace quadcopter {
namespace detail {

/// input.jacobian(t, x, du_dx) -> bool exists (the bindings' erased inputs, any user type).
template <class Fn, class State, class J, class = void>
struct has_input_jacobian : std::false_type {};
template <class Fn, class State, class J>
struct has_input_jacobian<Fn, State, J,
                          std::void_t<decltype(bool(std::declval<Fn&>().jacobian(0.0, std::declval<const State&>(),
                                                                               std::declval<J&>())))>>
    : std::true_type {};

template <class Model, class InputFn>
class InputRhs {
 public:
  using Scalar = typename Model::Scalar;
  using State = typename Model::State;
  using Input = typename Model::Input;
  static constexpr int kStates = Model::kStates;
  static constexpr int kInputs = Model::kInputs;
  using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
  using InputJacobian = Eigen::Matrix<double, kInputs, kStates>;

  InputRhs(const Model& model, InputFn& input, bool continuous) noexcept
      : model_(model), input_(input), continuous_(continuous), check_(model) {}

  bool continuous() const noexcept { return continuous_; }

  /// The model's projection onto its state manifold (a no-op for a model without one): Rk45
  /// applies it to every accepted step (integrate/system.hpp, project).
  void normalize_state(State& x) const noexcept { normalize_if_any(model_, x); }

  /// x_dot at (t, x): with the held u (sampled) or with u(t, x) (continuous).
  State derivative(double t, const State& x, const Input& held) const noexcept {
    if (!continuous_) return detail::rhs(model_, t, x, held);
    // A stage built from a failed one (NaN) is no state to ask the input about: the step fails anyway.
    if (failed_ || !finite(x)) return nan_state();
    const Input* u = evaluate(t, x);
    return u ? State(detail::rhs(model_, t, x, *u)) : nan_state();
  }

  /// df/dx of the closed loop (see the file comment); false if not available here.
  bool jacobian(double t, const State& x, const Input& held, StateMatrix& A) const noexcept {
    if constexpr (is_differentiable_v<Model>) {
      if (!continuous_) {
        try {
          A = state_jacobian(model_, x, held, t);
        } catch (...) {
          return false;
        }
        return true;
      }
      if (failed_) return false;
      const Input* pu = evaluate(t, x);
      if (!pu) return false;
      const Input u = *pu;
      InputJacobian du;
      bool own = false;
      try {
        if constexpr (ControllerJacobian<std::remove_cv_t<InputFn>>::available)
          own = input_jacobian(input_, t, x, du) && du.allFinite();
        else if constexpr (has_input_jacobian<InputFn, State, InputJacobian>::value)
          own = input_.jacobian(t, x, du) && du.allFinite();
      } catch (...) {  // a failing jacobian() is the input's failure, not a reason to guess
        fail(t, "the input's jacobian()", std::current_exception());
        return false;
      }
      if (!own && !difference_input(t, x, du)) return false;
      try {
        const auto lin = linearize(model_, x, u, t);
        A = lin.A + lin.B * du;
      } catch (...) {
        return false;
      }
      return true;
    } else {
      static_cast<void>(t), static_cast<void>(x), static_cast<void>(held), static_cast<void>(A);
      return false;
    }
  }

  /// The input at (t, x), for the samples of a continuous run (exceptions propagate: not in a solver).
  Input input_at(double t, const State& x) const {
    ++evals_;
    return input_(Scalar(t), x);
  }

  bool failed() const noexcept { return failed_; }
  Status failure_status() const noexcept { return status_; }
  const std::string& failure_message() const noexcept { return message_; }
  /// The exception the input threw inside the right-hand side, if that was the failure.
  std::exception_ptr exception() const noexcept { return exception_; }
  /// Input evaluations so far (continuous mode).
  long evaluations() const noexcept { return evals_; }
  /// The last infeasible command met at a trial state (empty if none).
  const std::string& infeasible_message() const noexcept { return infeasible_; }

 private:
  static State nan_state() noexcept { return State::Constant(Scalar(std::numeric_limits<double>::quiet_NaN())); }
  static bool finite(const State& x) noexcept {
    for (int i = 0; i < kStates; ++i)
      if (!std::isfinite(static_cast<double>(value_of(x[i])))) return false;
    return true;
  }

  /// u(t, x) checked like a sampled input; nullptr if it cannot be applied. An infeasible command
  /// at a trial state (a stage, a Newton iterate, a difference quotient) is not yet a failure: the
  /// solver rejects the step (NaN), and the driver checks the command on every accepted state; the
  /// message is kept for a solver that gives up there. An exception is a failure.
  const Input* evaluate(double t, const State& x) const noexcept {
    try {
      ++evals_;
      u_ = input_(Scalar(t), x);
      std::string msg = check_(u_, t);
      if (msg.empty()) return &u_;
      infeasible_ = std::move(msg);
    } catch (...) {
      fail(t, "the input", std::current_exception());
    }
    return nullptr;
  }

  /// du/dx by central differences of the input alone (steps cbrt(eps) max(1, |x_j|)).
  bool difference_input(double t, const State& x, InputJacobian& du) const noexcept {
    const double h0 = std::cbrt(std::numeric_limits<double>::epsilon());
    State xp = x;
    for (int j = 0; j < kStates; ++j) {
      const double xj = static_cast<double>(value_of(x[j]));
      const double h = h0 * std::max(1.0, std::abs(xj));
      xp[j] = Scalar(xj + h);
      const Input* up = evaluate(t, xp);
      if (!up) return false;
      const Input u_plus = *up;
      xp[j] = Scalar(xj - h);
      const Input* um = evaluate(t, xp);
      if (!um) return false;
      for (int i = 0; i < kInputs; ++i)
        du(i, j) = (static_cast<double>(value_of(u_plus[i])) - static_cast<double>(value_of((*um)[i]))) / (2.0 * h);
      xp[j] = x[j];
    }
    return du.allFinite();
  }

  void fail(double t, const char* who, std::exception_ptr e) const noexcept {
    if (failed_) return;
    failed_ = true;
    status_ = Status::input_error;
    try {
      message_ = input_error_message(t, e, who);
    } catch (...) {
    }
    exception_ = std::move(e);
  }

  const Model& model_;
  InputFn& input_;
  bool continuous_;
  InputCheck<Model> check_;
  // What evaluating the input leaves behind (the solvers hold the system as const; none of this
  // changes the derivative's value, which is a function of (t, x) alone).
  mutable Input u_ = Input::Zero();
  mutable long evals_ = 0;
  mutable bool failed_ = false;
  mutable Status status_ = Status::success;
  mutable std::string message_;
  mutable std::exception_ptr exception_;
  mutable std::string infeasible_;
};

}  // namespace detail
}  // namespace quadcopter
