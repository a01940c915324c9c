#pragma once
// The controller interface. In the C++ loop any callable u(t, x) -> rotor speeds works and is used
// through a template parameter (simulate(model, x0, controller, options)), so nothing is virtual
// there. This small virtual base exists for type erasure only: Python subclasses (a pybind11
// trampoline) and bound C++ controllers both derive from it, so the Python simulate() accepts
// either. The concrete C++ controllers are `final`, so calls through their own type devirtualise.
//
// Evaluation (SimulateOptions::control): sampled at the control rate with a zero-order hold, or
// continuously inside the right-hand side of every integrator (as the papers do). A controller used
// continuously must be a pure function of (t, x); one with memory (CheckpointController replans)
// must be sampled. For the CVODE methods' Newton matrix of such a closed loop, input_jacobian gives
// du/dx: the library's controllers specialise ControllerJacobian with forward-mode differentiation
// of their templated law (Dual, dual.hpp; a template: that code is compiled where a CVODE simulate()
// of that controller or an input_jacobian call is instantiated, not by every source that includes a
// controller), and any other input is differenced by the caller (sim/closed_loop.hpp). A controller
// passed as a plain Controller& has no static type to dispatch on and is differenced too.
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "../dual.hpp"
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
  /// Times [s] where compute() is not smooth in t (its plan's piece boundaries, a flip's start and
  /// end): a continuous closed loop's variable-step solver stops and restarts there instead of
  /// stepping across (sim/input.hpp, input_stop_times). None by default.
  virtual std::vector<double> stop_times() const { return {}; }
  /// du/dx of compute(): 4 rotor speeds by 12 states (input_jacobian below).
  using InputJacobian = Eigen::Matrix<double, 4, kStateSize>;
  /// The quaternion-attitude state of NewtonEulerQuaternion (13: x y z vx vy vz qw qx qy qz p q r).
  using QuaternionState = Eigen::Matrix<double, 13, 1>;
  /// True when compute_quaternion is implemented: the controller flies quaternion-attitude models.
  virtual bool accepts_quaternion_state() const { return false; }
  /// Rotor speeds at t in a quaternion-attitude state (controllers that accept it; the others throw).
  virtual Input compute_quaternion(double /*t*/, const QuaternionState& /*x*/) {
    throw std::invalid_argument("this controller takes the 12-state (Euler-angle) state only");
  }
  Input operator()(double t, const State& x) { return compute(t, x); }
};

namespace detail {
/// The forward-mode scalar of the controllers' input_jacobian (Dual, dual.hpp): d/dx of the 12 states.
using ControllerAD = Dual<kStateSize>;

/// du/dx of a law written for any scalar, law(x_AD) -> RotorSpeeds<AD>, by forward-mode
/// differentiation at x for any fixed state size N (AD = Dual<N>: ControllerAD for the 12 states);
/// false if an entry is not finite (e.g. d sqrt at a stopped rotor).
template <class Law, class X, class J>
bool autodiff_input_jacobian(const Law& law, const X& x, J& du_dx) {
  constexpr int N = X::RowsAtCompileTime;
  using AD = Dual<N>;
  Eigen::Matrix<AD, N, 1> xa;
  for (int i = 0; i < N; ++i) xa[i] = AD(x[i], i);
  const RotorSpeeds<AD> u = law(xa);
  for (int r = 0; r < 4; ++r)
    for (int i = 0; i < N; ++i) du_dx(r, i) = u[r].derivatives()[static_cast<std::size_t>(i)];
  return du_dx.allFinite();
}
}  // namespace detail

/// Which controllers have an exact du/dx: the library's specialise it (next to each controller) with
///   static constexpr bool available = true;
///   template <class X> static bool eval(const C& c, double t, const X& x, Controller::InputJacobian& du_dx);
/// (a member template: instantiated only where a Jacobian is asked for).
template <class C, class = void>
struct ControllerJacobian {
  static constexpr bool available = false;
};

/// du/dx of controller c at (t, x), written to du_dx [rad/s per unit of each state]; false if c has
/// no exact one or an entry is not finite. At a kink of the law (a saturating rotor) it is the
/// derivative of the active branch.
template <class C, class X, class J>
bool input_jacobian(const C& c, double t, const X& x, J& du_dx) {
  if constexpr (ControllerJacobian<C>::available) return ControllerJacobian<C>::eval(c, t, x, du_dx);
  else return static_cast<void>(c), static_cast<void>(t), static_cast<void>(x), static_cast<void>(du_dx), false;
}

}  // namespace quadcopter
