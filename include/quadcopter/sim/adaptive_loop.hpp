#pragma once
// The variable-step loop of simulate() (Method::rk45 and the CVODE methods), written once for
// every stepper (sim/stepper.hpp): the output grid (or one sample per step, or t_eval), the
// zero-order-hold update times (UpdateClock: multiples of control_dt and the input's
// breakpoints), where the solver stops and, if the sample changed, restarts, and the events
// (EventSet), bracketed on the dense output or found by the solver.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "../integrate/rk45.hpp"
#include "../scalar.hpp"
#include "../state.hpp"
#include "checks.hpp"
#include "closed_loop.hpp"
#include "input.hpp"
#include "options.hpp"
#include "stepper.hpp"
#include "trajectory.hpp"

namespace quadcopter {
namespace detail {

/// The update times of the zero-order hold after t: multiples of `period` and the breakpoints.
class UpdateClock {
 public:
  UpdateClock(double period, std::vector<double> breakpoints, double t_final)
      : period_(period), bps_(std::move(breakpoints)), t_final_(t_final) {
    std::sort(bps_.begin(), bps_.end());
  }
  /// The first update time > t (merging times within 64 eps of t), or t_final. Call it at an
  /// update time t before sampling the input there: sample_time() is then the time to sample at.
  double next_after(double t) {
    const double eps = 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
    double next = t_final_;
    merged_ = t;
    if (period_ > 0.0 && std::isfinite(period_)) {
      for (; static_cast<double>(k_) * period_ <= t + eps; ++k_) merged_ = std::max(merged_, static_cast<double>(k_) * period_);
      next = std::min(next, static_cast<double>(k_) * period_);
    }
    for (; ib_ < bps_.size() && bps_[ib_] <= t + eps; ++ib_) merged_ = std::max(merged_, bps_[ib_]);
    if (ib_ < bps_.size()) next = std::min(next, bps_[ib_]);
    return next;
  }
  /// The last update time merged into the update at t by next_after(t): sampling there applies
  /// the input in force after every merged breakpoint (a row of a Schedule that lasts under 64 eps
  /// is skipped, not the one after it).
  double sample_time() const noexcept { return merged_; }

 private:
  double period_;
  std::vector<double> bps_;
  double t_final_;
  double merged_ = 0.0;
  long k_ = 1;
  std::size_t ib_ = 0;
};

/// Evaluates the events (g as double) and counts the evaluations; also CVODE's root function.
template <class Model>
struct EventSet {
  const std::vector<Event>* events = nullptr;
  long evals = 0;
  int size() const noexcept { return static_cast<int>(events->size()); }
  template <class X>
  double eval(int i, double t, const X& x) {
    ++evals;
    const Eigen::Matrix<double, Model::kStates, 1> xd = x.template cast<double>();
    return (*events)[static_cast<std::size_t>(i)].g(t, xd);
  }
  /// All of them: CVODE's root function (CvodeIntegrator::RootFn; Model::Scalar is double there).
  static int all(void* ctx, double t, const typename Model::State& x, double* g) {
    auto* self = static_cast<EventSet*>(ctx);
    for (int i = 0; i < self->size(); ++i) g[i] = self->eval(i, t, x);
    return 0;
  }
};

/// The variable-step loop, shared by RK45 and CVODE, whose stepper integrates `sys` (the model with
/// its input held or, for ControlMode::continuous, inside the right-hand side: sim/closed_loop.hpp).
template <class Model, class InputFn, class Stepper>
TrajectoryOf<Model> run_adaptive(const Model& model, const typename Model::State& x0, InputFn& input,
                                 const SimulateOptions& opt, Stepper& st, EventSet<Model>& ev,
                                 const InputRhs<Model, InputFn>& sys) {
  using Scalar = typename Model::Scalar;
  using State = typename Model::State;
  using Input = typename Model::Input;
  const double t_final = opt.t_final;
  const InputCheck<Model> check_input(model);
  const bool continuous = sys.continuous();

  // Output times (grid mode) or one sample per accepted step (natural mode).
  std::vector<double> out;
  const bool natural = opt.t_eval.empty() && opt.dt == 0.0;
  if (!opt.t_eval.empty()) {
    out = opt.t_eval;
  } else if (!natural) {
    const long n_steps = fixed_step_count(t_final, opt.dt);
    out.reserve(static_cast<std::size_t>(n_steps / opt.record_every + 2));
    for (long k = 0; k < n_steps; k += opt.record_every) out.push_back(static_cast<double>(k) * opt.dt);
    out.push_back(t_final);
  }
  std::size_t io = 0;

  // Zero-order-hold update times.
  double period = opt.control_dt;
  std::vector<double> bps;
  bool piecewise = false;  // a piecewise-constant input: updated at its breakpoints only
  if constexpr (has_input_breakpoints_v<InputFn>) {
    piecewise = input_is_piecewise_constant(input);
    if (piecewise)
      for (const auto& b : input_breakpoints(input)) {
        const double tb = static_cast<double>(value_of(b));
        if (tb > 0.0 && tb < t_final) bps.push_back(tb);
      }
  }
  if (!piecewise && !continuous) {
    if (period == 0.0) period = opt.dt;
    if (period == 0.0)
      throw std::invalid_argument(
          "simulate: an input without breakpoints (a feedback law) needs a sampling period with a variable-step "
          "method: set control_dt > 0 or dt > 0 (control_dt = inf holds the first sample; wrap a constant in "
          "ConstantInput)");
  }
  // A continuous closed loop is not integrated across the law's own kinks in t (input_stop_times).
  if (continuous)
    for (const double ts : input_stop_times(input))
      if (ts > 0.0 && ts < t_final) bps.push_back(ts);
  UpdateClock clock(period, std::move(bps), t_final);

  TrajectoryOf<Model> tr;
  Recorder<Scalar, Model::kStates, Model::kInputs> rec(tr, natural ? 64 : static_cast<long>(out.size()) + 2);
  // Every recorded state on the model's manifold (normalize_state, if any): CVODE's own state
  // is not projected between restarts (models/concept.hpp, docs/quaternion.md).
  auto record = [&](double ts, const State& xs, const Input& u) {
    State xp = xs;
    normalize_if_any(model, xp);
    rec.push(ts, xp, u);
  };
  const int n_events = ev.size();
  std::vector<double> g_prev(static_cast<std::size_t>(n_events)), g_new(static_cast<std::size_t>(n_events));
  struct Pending {
    int index;
    double t;
    int direction;
  };
  std::vector<Pending> hits;
  hits.reserve(static_cast<std::size_t>(n_events));
  std::vector<int> found(static_cast<std::size_t>(n_events));

  double t = 0.0;
  State x = x0;
  long natural_count = 0;
  auto finish = [&](Status s, std::string msg) {
    st.fill(tr.stats);
    tr.stats.root_evals = ev.evals;
    if (continuous) tr.stats.input_updates += sys.evaluations();  // every evaluation of the input
    tr.steps = tr.stats.steps;
    return std::move(rec.finish(s, std::move(msg)));
  };
  // A sample (ts, xs): the held input, or for a continuous closed loop the input at (ts, xs).
  // The input's exceptions outside the solver end the run too (Status::input_error, below).
  std::exception_ptr error;
  double t_error = 0.0;
  detail::GuardedInput<InputFn> sample{input, error, t_error};
  auto closed_loop_at = [&](double ts, const State& xs) { return sys.input_at(ts, xs); };
  detail::GuardedInput<decltype(closed_loop_at)> closed{closed_loop_at, error, t_error};
  bool started = false;  // the stepper holds a state (st.t(), st.x())
  auto push = [&](double ts, const State& xs, const Input& u) {
    if (continuous) record(ts, xs, closed(ts, xs));
    else record(ts, xs, u);
  };
  // A failed advance: the closed loop's own failure (an infeasible input; an exception, kept in
  // Trajectory::error) takes precedence over what the solver made of it.
  auto cause = [&](Advance& a) {
    if (!sys.failed()) {  // a solver that gave up where the command was infeasible: that is why
      if (continuous && !sys.infeasible_message().empty()) {
        a.status = Status::infeasible_input;
        a.message = sys.infeasible_message();
      }
      return;
    }
    tr.error = sys.exception();
    a.status = sys.failure_status();
    a.message = sys.failure_message();
  };
  // Grid samples up to time `upto` (inclusive or not) within the step just taken.
  auto emit_outputs = [&](double upto, bool inclusive, const Input& u) {
    while (io < out.size() && (out[io] < upto || (inclusive && out[io] == upto))) {
      const double to = out[io++];
      if (to == st.t()) push(to, st.x(), u);
      else push(to, st.dense(to), u);
    }
  };

  // Grid samples at the current time (within 64 eps: a grid time that rounding put a hair after
  // an update time is that update time), taken from the current state.
  auto emit_due = [&](const Input& u) {
    const double eps = 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
    while (io < out.size() && out[io] <= t + eps) push(out[io++], x, u);
  };

  double t_stop = t_final > 0.0 ? clock.next_after(0.0) : 0.0;
  Input u = Input::Constant(Scalar(std::numeric_limits<double>::quiet_NaN()));  // none applied yet
  try {
    u = sample(Scalar(clock.sample_time()), x);
    tr.stats.input_updates = 1;
    if (std::string msg = check_input(u, 0.0); !msg.empty()) {
      record(0.0, x, u);
      return finish(Status::infeasible_input, std::move(msg));
    }
    if (Advance a = st.start(0.0, x, u); a.kind == Advance::failed) {
      cause(a);
      record(0.0, x, u);
      return finish(a.status, std::move(a.message));
    }
    started = true;
    if (natural) push(0.0, x, u);
    emit_due(u);
    for (int i = 0; i < n_events; ++i) g_prev[static_cast<std::size_t>(i)] = ev.eval(i, 0.0, x);

    StopPoll stop(opt, 8);
    while (t < t_final) {
      if (stop()) {
        if (rec.last_t() != t) push(t, x, u);
        return finish(Status::cancelled, cancelled_message(t));
      }
      const long budget = opt.max_steps - st.steps();
      if (budget <= 0) {
        if (rec.last_t() != t) push(t, x, u);
        std::ostringstream os;
        os << "simulate: too much work" << st.too_much_work_tag() << ": max_steps = " << opt.max_steps
           << " steps taken, stopped at t = " << t << " s of t_final = " << t_final << " s";
        return finish(Status::too_much_work, os.str());
      }
      const double t_target = natural ? std::numeric_limits<double>::infinity()
                                      : std::min(io < out.size() ? out[io] : t_final, t_stop);
      const double measure_before = singularity_measure_of(model, x);
      // With a stop hook, one CVODE call takes at most kStepsPerCall steps, so that the hook is
      // polled between calls even when the next output is far; running out of them is no failure
      // (CVODE goes on from where it stopped). RK45 takes one step per call anyway.
      constexpr long kStepsPerCall = 512;
      const long per_call = opt.should_stop ? std::min(budget, kStepsPerCall) : budget;
      Advance a = st.advance(t_target, t_stop, per_call);
      if (a.kind == Advance::failed && a.status == Status::too_much_work && per_call < budget) a = Advance{};
      if (a.kind == Advance::failed) {
        cause(a);
        // The samples up to where the solver stopped (the closed loop's input there is not
        // evaluated again: it may be what failed).
        if (!sys.failed()) emit_outputs(st.t(), false, u);
        if (rec.last_t() != st.t()) record(st.t(), st.x(), u);
        return finish(a.status, std::move(a.message));
      }
      const double t_new = st.t();
      const State& x_new = st.x();
      if (const Status s = check_state(model, x_new, measure_before); s != Status::success) {
        emit_outputs(t_new, false, u);
        record(t_new, x_new, u);
        return finish(s, state_message(model, s, t_new));
      }
      if (continuous) {  // the command on the accepted state: what the closed loop applies there
        Input u_acc = closed(t_new, x_new);
        if (std::string msg = check_input(u_acc, t_new); !msg.empty()) {
          emit_outputs(t_new, false, u);
          record(t_new, x_new, u_acc);
          return finish(Status::infeasible_input, std::move(msg));
        }
        u = u_acc;  // recorded with a failure at the next step
      }

      // Events in (t, t_new].
      if (n_events > 0) {
        hits.clear();
        if constexpr (Stepper::kNativeRoots) {
          if (a.kind == Advance::root) {
            st.roots_found(found.data());
            for (int i = 0; i < n_events; ++i)
              if (found[static_cast<std::size_t>(i)] != 0) hits.push_back({i, t_new, found[static_cast<std::size_t>(i)]});
          }
        } else {
          const double t0 = st.t_prev();
          const double tol = 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t_new));
          for (int i = 0; i < n_events; ++i) {
            const std::size_t k = static_cast<std::size_t>(i);
            g_new[k] = ev.eval(i, t_new, x_new);
            const double ga = g_prev[k], gb = g_new[k];
            const int dir = (*ev.events)[k].direction;
            const bool rising = ga < 0.0 && gb >= 0.0, falling = ga > 0.0 && gb <= 0.0;
            if ((rising && dir >= 0) || (falling && dir <= 0)) {
              const double tr_ = find_root([&](double tt) { return ev.eval(i, tt, st.dense(tt)); }, t0, t_new, ga, gb, tol);
              hits.push_back({i, tr_, rising ? 1 : -1});
            }
            g_prev[k] = gb;
          }
          std::sort(hits.begin(), hits.end(), [](const Pending& p, const Pending& q) { return p.t < q.t; });
        }
        for (const Pending& h : hits) {
          const Event& e = (*ev.events)[static_cast<std::size_t>(h.index)];
          BasicEventHit<Model::kStates> hit;
          hit.index = h.index;
          hit.name = e.name;
          hit.t = h.t;
          hit.direction = h.direction;
          State xh = h.t == t_new ? x_new : st.dense(h.t);
          normalize_if_any(model, xh);
          for (int j = 0; j < Model::kStates; ++j) hit.x[j] = value_of(xh[j]);
          tr.events.push_back(std::move(hit));
          if (e.terminal) {
            emit_outputs(h.t, true, u);
            if (rec.last_t() != h.t) push(h.t, xh, u);
            std::ostringstream os;
            os << "stopped at event '" << e.name << "' at t = " << h.t << " s";
            return finish(Status::event, os.str());
          }
        }
      }

      // Samples in (t, t_new]; one exactly at an update time waits for the new input.
      const bool at_update = t_new >= t_stop && t_stop < t_final;
      emit_outputs(t_new, !at_update, u);
      const bool keep_step =
          natural && a.kind != Advance::root && (++natural_count % opt.record_every == 0 || t_new >= t_final);
      if (keep_step && !at_update) push(t_new, x_new, u);
      t = t_new;
      x = x_new;
      normalize_if_any(model, x);  // what a restart hands back to the solver (CVodeReInit)

      if (at_update) {  // zero-order-hold update
        t_stop = clock.next_after(t);
        const Input u_new = sample(Scalar(clock.sample_time()), x);
        ++tr.stats.input_updates;
        if (std::string msg = check_input(u_new, t); !msg.empty()) {
          record(t, x, u_new);
          return finish(Status::infeasible_input, std::move(msg));
        }
        // A closed loop restarts at every breakpoint of its input (it may jump there).
        if (u_new != u || continuous) {
          u = u_new;
          if (Advance r = st.restart(t, x, u); r.kind == Advance::failed) {
            cause(r);
            record(t, x, u);
            return finish(r.status, std::move(r.message));
          }
        }
        if (keep_step) push(t, x, u);
        emit_due(u);
      }
    }
    if (natural && rec.last_t() != t) push(t, x, u);
    emit_outputs(t_final, true, u);
  } catch (const InputThrew&) {  // the samples so far, the last at the last state reached
    // The stepper's state is the latest accepted one (it may be ahead of t: the input threw on it).
    if (started && rec.last_t() < st.t()) record(st.t(), st.x(), u);
    else if (rec.last_t() < t) record(t, x, u);
    tr.error = error;
    return finish(Status::input_error, input_error_message(t_error, error));
  }
  return finish(Status::success, "");
}

}  // namespace detail
}  // namespace quadcopter
