#pragma once
// Rk45<Model> (integrate/rk45.hpp) behind the stepper interface of simulate()'s variable-step
// driver (sim/stepper.hpp): Method::rk45.
#include <sstream>
#include <string>

#include "../sim/options.hpp"
#include "../sim/stepper.hpp"
#include "../sim/trajectory.hpp"
#include "rk45.hpp"

namespace quadcopter {
namespace detail {

/// RK45 behind the driver's stepper interface: one accepted step per advance(), events found by
/// the driver on the dense output.
template <class Model>
class Rk45Stepper {
 public:
  static constexpr bool kNativeRoots = false;
  using State = typename Model::State;
  using Input = typename Model::Input;
  using Weights = typename Rk45<Model>::Weights;

  Rk45Stepper(const Model& model, const SimulateOptions& opt, const Weights& atol)
      : rk_(model, settings(opt), atol), t_final_(opt.t_final) {}

  Advance start(double t, const State& x, const Input& u) {
    return rk_.start(t, x, u, t_final_) == Rk45Status::ok ? Advance{} : non_finite();
  }
  Advance restart(double, const State&, const Input& u) {
    return rk_.restart(u) == Rk45Status::ok ? Advance{} : non_finite();
  }
  Advance advance(double /*t_target*/, double t_stop, long /*budget*/) {
    const Rk45Status s = rk_.step(t_stop);
    if (s == Rk45Status::ok) return {};
    if (s == Rk45Status::non_finite) return non_finite();
    std::ostringstream os;
    os << "simulate: rk45 step size underflow at t = " << rk_.t() << " s (h < 16 eps |t|): rtol/atol cannot be met";
    return {Advance::failed, Status::step_too_small, os.str()};
  }
  double t() const noexcept { return rk_.t(); }
  double t_prev() const noexcept { return rk_.t_prev(); }
  const State& x() const noexcept { return rk_.x(); }
  State dense(double t) const noexcept { return rk_.dense(t); }
  long steps() const noexcept { return rk_.steps(); }
  void roots_found(int*) const noexcept {}
  static std::string too_much_work_tag() { return {}; }
  void fill(SolverStats& s) const noexcept {
    s.steps = rk_.steps();
    s.rhs_evals = rk_.rhs_evals();
    s.err_test_fails = rk_.rejected();
    s.reinits = rk_.restarts();
  }

 private:
  static Rk45Settings settings(const SimulateOptions& opt) {
    Rk45Settings s;
    s.rtol = opt.rtol;
    s.max_step = opt.max_step;
    s.first_step = opt.first_step;
    return s;
  }
  Advance non_finite() const {
    std::ostringstream os;
    os << "simulate: stopped at t = " << rk_.t() << " s: the state derivative is no longer finite";
    return {Advance::failed, Status::non_finite_state, os.str()};
  }
  Rk45<Model> rk_;
  double t_final_;
};

}  // namespace detail
}  // namespace quadcopter
