#pragma once
// The controller interface. In the C++ loop any callable u(t, x) -> rotor speeds works and is used
// through a template parameter (simulate(model, x0, controller, options)), so nothing is virtual
// there. This small virtual base exists for type erasure only: Python subclasses (a pybind11
// trampoline) and bound C++ controllers both derive from it, so the Python simulate() accepts
// either. The concrete C++ controllers are `final`, so calls through their own type devirtualise.
//
// Evaluation (SimulateOptions::control): sampled at the control rate with a zero-order hold, or
// continuously at every integrator stage (as the papers do). A controller used continuously must be
// a pure function of (t, x); one with memory (CheckpointController replans) must be sampled.
#include "../state.hpp"

namespace quadcopter {

class Controller {
 public:
  using State = StateVector<double>;
  using Input = RotorSpeeds<double>;
  virtual ~Controller() = default;
  /// Rotor speeds [rad/s] at time t [s] in state x.
  virtual Input compute(double t, const State& x) = 0;
  /// Back to the initial internal state (for controllers with memory); called by nothing implicitly.
  virtual void reset() {}
  /// True when compute() depends only on (t, x): such a controller may be evaluated continuously.
  virtual bool is_stateless() const { return true; }
  Input operator()(double t, const State& x) { return compute(t, x); }
};

}  // namespace quadcopter
