#pragma once
// CvodeIntegrator<Model> (integrate/cvode.hpp) behind the stepper interface of simulate()'s
// variable-step driver (sim/stepper.hpp): Method::cvode_bdf and Method::cvode_adams. Needs SUNDIALS
// like integrate/cvode.hpp; sim/simulate.hpp includes it only when QUADCOPTER_HAS_CVODE is defined
// (the CMake target quadcopter::cvode).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "../sim/options.hpp"
#include "../sim/stepper.hpp"
#include "../sim/trajectory.hpp"
#include "cvode.hpp"

namespace quadcopter {
namespace detail {

/// CVODE behind the driver's stepper interface: CV_NORMAL to the next output time (CV_ONE_STEP
/// without an output grid), never past the next update time (CVodeSetStopTime); roots by CVODE.
template <class Model>
class CvodeStepper {
 public:
  static constexpr bool kNativeRoots = true;
  using State = typename Model::State;
  using Input = typename Model::Input;
  using Weights = typename CvodeIntegrator<Model>::Weights;
  using RootFn = typename CvodeIntegrator<Model>::RootFn;

  CvodeStepper(const Model& model, const SimulateOptions& opt, const Weights& atol, int n_roots, RootFn roots,
               void* root_ctx, const int* directions)
      : model_(model), atol_(atol), n_roots_(n_roots), roots_(roots), root_ctx_(root_ctx), dirs_(directions) {
    set_.method = opt.method == Method::cvode_adams ? CvodeMethod::adams : CvodeMethod::bdf;
    set_.rtol = opt.rtol;
    set_.max_step = opt.max_step;
    set_.first_step = opt.first_step;
    // RK45's floor (integrate/rk45.hpp): a step below 16 eps |t| no longer moves t. Without it, a
    // closed loop whose command turns infeasible at t* (every trial step past t* fails) creeps up to
    // t* in steps that round to nothing until max_steps: 10^7 input calls instead of an error.
    set_.min_step = std::min(16.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, opt.t_final),
                             0.5 * opt.max_step);
    set_.exact_jacobian = opt.jacobian == Jacobian::exact;
  }
  Advance start(double t, const State& x, const Input& u) {
    cv_.emplace(model_, set_, atol_, t, x, u, n_roots_, roots_, root_ctx_, dirs_);
    return {};
  }
  Advance restart(double t, const State& x, const Input& u) {
    cv_->restart(t, x, u);
    stop_ = std::numeric_limits<double>::quiet_NaN();
    return {};
  }
  Advance advance(double t_target, double t_stop, long budget) {
    if (!(t_stop == stop_)) {
      cv_->set_stop_time(t_stop);
      stop_ = t_stop;
    }
    cv_->set_max_steps(budget);
    const bool one_step = !std::isfinite(t_target);
    t_prev_ = cv_->t();
    const int flag = cv_->advance(one_step ? t_stop : t_target, one_step);
    if (flag == CV_SUCCESS || flag == CV_TSTOP_RETURN) return {};
    if (flag == CV_ROOT_RETURN) return {Advance::root, Status::success, {}};
    std::ostringstream os;
    os << "simulate: CVODE returned " << cvode_flag_name(flag) << " at t = " << cv_->t() << " s";
    if (flag == CV_TOO_MUCH_WORK) os << " (max_steps reached)";
    if (!cv_->message().empty()) os << ": " << cv_->message();
    return {Advance::failed, flag == CV_TOO_MUCH_WORK ? Status::too_much_work : Status::solver_error, os.str()};
  }
  double t() const noexcept { return cv_->t(); }
  double t_prev() const noexcept { return t_prev_; }
  const State& x() const noexcept { return cv_->x(); }
  State dense(double t) const { return cv_->dense(t); }
  long steps() const noexcept { return cv_ ? cv_->steps() : 0; }
  void roots_found(int* found) const { cv_->roots_found(found); }
  /// The budget ran out exactly at the end of a CVode call: the same condition as CVODE's own.
  static std::string too_much_work_tag() { return " (" + cvode_flag_name(CV_TOO_MUCH_WORK) + ")"; }
  void fill(SolverStats& s) const noexcept {
    if (!cv_) return;
    const CvodeStats c = cv_->stats();
    s.steps = c.steps;
    s.rhs_evals = c.rhs_evals;
    s.rhs_evals_jacobian = c.rhs_evals_jacobian;
    s.jac_evals = c.jac_evals;
    s.err_test_fails = c.err_test_fails;
    s.nonlin_iters = c.nonlin_iters;
    s.nonlin_conv_fails = c.nonlin_conv_fails;
    s.lin_setups = c.lin_setups;
    s.reinits = c.reinits;
  }

 private:
  const Model& model_;
  CvodeSettings set_;
  Weights atol_;
  int n_roots_;
  RootFn roots_;
  void* root_ctx_;
  const int* dirs_;
  std::optional<CvodeIntegrator<Model>> cv_;
  double stop_ = std::numeric_limits<double>::quiet_NaN();
  double t_prev_ = 0.0;
};

}  // namespace detail
}  // namespace quadcopter
