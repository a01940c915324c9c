#pragma once
// The interface between the variable-step driver (sim/adaptive_loop.hpp, run_adaptive) and a
// variable-step solver. A stepper (integrate/rk45_stepper.hpp, integrate/cvode_stepper.hpp) has
//   static constexpr bool kNativeRoots   true: the solver finds event roots itself (roots_found);
//                                        false: the driver brackets them on dense()
//   Advance start(t, x, u)               begin at (t, x) with input u
//   Advance restart(t, x, u)             a zero-order-hold update whose sample changed
//   Advance advance(t_target, t_stop, budget)
//                                        integrate towards t_target (inf: one step), never past
//                                        t_stop, within `budget` more accepted steps
//   t(), t_prev(), x(), dense(t)         where it is, where the last step began, interpolation
//   steps(), roots_found(int*), too_much_work_tag(), fill(SolverStats&)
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
