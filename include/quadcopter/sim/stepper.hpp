#pragma once
// The interface between the variable-step driver (sim/adaptive_loop.hpp, run_adaptive) and a
// variable-step solver. A stepper (integrate/rk45_stepper.hpp, integrate/cvode_stepper.hpp) has
//   static constexpr bool kNativeRoots   true: the solver finds event roots itself (roots_found);
//                                        false: the driver brackets them on dense()
//   Advance start(t, x, u)               begin at (t, x) with input u
//   Advance restart(t, x, u)             a zero-order-hold update whose sample changed
//   Advance advance(t_target, t_stop, budget)
//                                        move on: RK45 one accepted step, CVODE to t_target (one
//                                        step if it is inf); never past t_stop, and at most
//                                        `budget` more accepted steps
//   t(), x(), t_prev()                   where it is; where the last advance() began
//   dense(t)                             the state at t within the last step taken
//   steps()                              accepted steps so far (checked against max_steps)
//   roots_found(int* found)              after Advance::root: +1 / -1 / 0 per event
//   too_much_work_tag(), fill(SolverStats&)   message text for max_steps; the counters
#include <string>

#include "trajectory.hpp"

namespace quadcopter {
namespace detail {

/// What one advance() of a variable-step stepper produced.
struct Advance {
  enum Kind { step, root, failed } kind = step;
  Status status = Status::success;  ///< for failed
  std::string message;              ///< for failed
};

}  // namespace detail
}  // namespace quadcopter
