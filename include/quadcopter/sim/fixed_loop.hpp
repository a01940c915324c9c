#pragma once
// The fixed-step loop of simulate() (Method::euler, Method::rk4): steps of dt, the last one
// shortened to land on t_final, the input sampled at the start of every step (or every control_dt)
// and held, or evaluated at every RK4 stage (ControlMode::continuous).
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <utility>

#include "../integrate/fixed_step.hpp"
#include "../scalar.hpp"
#include "checks.hpp"
#include "input.hpp"
#include "options.hpp"
#include "trajectory.hpp"

namespace quadcopter {
namespace detail {

template <class Model, class InputFn>
TrajectoryOf<Model> simulate_fixed(const Model& model, const typename Model::State& x0, InputFn& input,
                                   const SimulateOptions& opt) {
  using Scalar = typename Model::Scalar;
  using State = typename Model::State;
  using Input = typename Model::Input;
  const long n_steps = fixed_step_count(opt.t_final, opt.dt);
  const long n_samples = n_steps == 0 ? 1 : (n_steps - 1) / opt.record_every + 2;
  // Input sampled every `every` steps (control_dt a multiple of dt; inf: once).
  long every = 1;  // continuous control: the sample at each step start is the first stage's input
  if (opt.control_dt > 0.0)
    every = std::isfinite(opt.control_dt) ? static_cast<long>(std::round(opt.control_dt / opt.dt))
                                          : std::numeric_limits<long>::max();

  TrajectoryOf<Model> tr;
  Recorder<Scalar, Model::kStates, Model::kInputs> rec(tr, n_samples);
  const InputCheck<Model> check_input(model);
  const long evals_per_step = opt.method == Method::rk4 ? 4 : 1;
  State x = x0;
  auto finish = [&](Status s, std::string msg) {
    tr.stats.steps = tr.steps;
    tr.stats.rhs_evals = tr.steps * evals_per_step;
    return std::move(rec.finish(s, std::move(msg)));
  };

  StopPoll stop(opt, 64);
  // An exception of the input ends the run with the samples so far (Status::input_error).
  std::exception_ptr error;
  double t_error = 0.0;
  detail::GuardedInput<InputFn> guarded{input, error, t_error};
  Input u = Input::Constant(Scalar(std::numeric_limits<double>::quiet_NaN()));  // none applied yet
  double t_now = 0.0;
  try {
    u = guarded(Scalar(0), x);
    tr.stats.input_updates = 1;
    for (long k = 0; k < n_steps; ++k) {
      const double t = static_cast<double>(k) * opt.dt;
      t_now = t;
      if (stop()) {
        rec.push(t, x, u);
        return finish(Status::cancelled, cancelled_message(t));
      }
      if (k > 0 && k % every == 0) {
        u = guarded(Scalar(t), x);
        ++tr.stats.input_updates;
      }
      if (std::string msg = check_input(u, t); !msg.empty()) {
        rec.push(t, x, u);
        return finish(Status::infeasible_input, std::move(msg));
      }
      if (k % opt.record_every == 0) rec.push(t, x, u);
      const double t_next = k + 1 == n_steps ? opt.t_final : static_cast<double>(k + 1) * opt.dt;
      const Scalar h = Scalar(t_next - t);
      const double measure_before = singularity_measure_of(model, x);
      if (opt.control == ControlMode::continuous && opt.method == Method::rk4)
        x = rk4_step_closed_loop(model, guarded, Scalar(t), x, u, h);  // u is the first stage's input
      else
        x = opt.method == Method::rk4 ? rk4_step(model, t, x, u, h) : euler_step(model, t, x, u, h);
      normalize_if_any(model, x);  // back onto the state manifold after every step (concept.hpp)
      tr.steps = k + 1;
      if (const Status s = check_state(model, x, measure_before); s != Status::success) {
        rec.push(t_next, x, u);
        return finish(s, state_message(model, s, t_next));
      }
    }
  } catch (const InputThrew&) {  // the samples up to the last state reached
    if (rec.last_t() != t_now) rec.push(t_now, x, u);
    tr.error = error;
    return finish(Status::input_error, input_error_message(t_error, error));
  }
  rec.push(opt.t_final, x, u);
  return finish(Status::success, "");
}

}  // namespace detail
}  // namespace quadcopter
