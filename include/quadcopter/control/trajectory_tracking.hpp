#pragma once
// Trajectory control, Luukkonen (2011) section 5.
//   FeedforwardController  (5.1): open-loop inversion of a planned flat output: the rotor speeds
//                          are a function of time only ("the simulation is performed with given
//                          control inputs").
//   IntegratedPdController (5.2): the inversion with d of eq. (26) from a PD on position, eq. (29),
//                          and the attitude from a PD, eq. (30).
//   CheckpointController   (Fig. 14): the 5.1 method flown checkpoint to checkpoint, replanning from
//                          the actual position whenever a plan ends.
// All take their own Params (the controller's model of the vehicle, which may differ from the
// simulated one).
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "../models/rigid_body.hpp"
#include "../params.hpp"
#include "../rotation.hpp"
#include "allocation.hpp"
#include "controller.hpp"
#include "inversion.hpp"
#include "jounce.hpp"
#include "pd.hpp"

namespace quadcopter {

class FeedforwardController final : public Controller {
 public:
  FeedforwardController(const Params<double>& p, JounceTrajectory plan) : p_(p), plan_(std::move(plan)) { p_.validate(); }
  InversionResult command(double t, const State& /*x*/) const { return invert_flat_output(p_, plan_.at(t)); }
  Input compute(double t, const State& x) override { return command(t, x).allocation.omega; }
  std::vector<double> stop_times() const override { return plan_.breakpoints(); }
  const JounceTrajectory& plan() const noexcept { return plan_; }

 private:
  Params<double> p_;
  JounceTrajectory plan_;
};

/// Table 3 gains: position P, D, DD per axis (x, y, z) and attitude P, D per angle.
struct IntegratedPdGains {
  Vector3<double> kp{1.85, 8.55, 1.85}, kd{0.75, 0.75, 0.75}, kdd{1.0, 1.0, 1.0};
  Vector3<double> katt_p{3.0, 3.0, 3.0}, katt_d{0.75, 0.75, 0.75};
};

/// eq. (29)-(30). The printed eq. (29), d = K_P e + K_D e_dot + K_DD (xi_ddot_d - xi_ddot), feeds back
/// the measured acceleration xi_ddot, which is not part of the 12-state model and depends on the
/// very d being computed (an algebraic loop). With eq. (27)'s own relation xi_ddot = d - A v_a / m
/// (v_a = xi_dot - wind, the airspeed) the loop solves exactly, per axis:
///   d = (K_P e + K_D e_dot + K_DD (xi_ddot_d + A v_a / m)) / (1 + K_DD)
/// On the plan (e = 0) this is K_DD / (1 + K_DD) times the section 5.1 inversion's d (half of it with
/// Table 3's K_DD = 1), so the loop does not fly the plan exactly (centimetres, as the paper reports);
/// K_DD -> inf would recover the inversion and K_DD = 0 gives the printed PD. Simply
/// dropping xi_ddot (d = K_DD xi_ddot_d + ...) makes Table 3's gains unstable (docs/errata.md, E10).
/// The commanded angle rates of eq. (30) are those of the plan (from the jets of the inversion), the
/// yaw error is wrapped.
class IntegratedPdController final : public Controller {
 public:
  IntegratedPdController(const Params<double>& p, JounceTrajectory plan, const IntegratedPdGains& g = {})
      : p_(p), plan_(std::move(plan)), k_(g) {
    p_.validate();
  }

  InversionResult command(double t, const State& x) const noexcept {
    const Command<double> c = law(plan_.at(t), x);
    InversionResult r;
    r.eta = c.eta;
    r.eta_dot = c.eta_dot;
    r.thrust = c.thrust;
    r.tau_B = c.tau_B;
    r.allocation = allocate(p_, r.thrust, r.tau_B);
    return r;
  }
  Input compute(double t, const State& x) override { return command(t, x).allocation.omega; }
  std::vector<double> stop_times() const override { return plan_.breakpoints(); }
  const JounceTrajectory& plan() const noexcept { return plan_; }
  const Params<double>& params() const noexcept { return p_; }

  /// eq. (29)-(30) up to the allocation, for any scalar (double; AutoDiff for input_jacobian):
  /// the commanded attitude, its rates, the thrust and the torques at the plan point f.
  template <class S>
  struct Command {
    Vector3<S> eta;
    Vector3<double> eta_dot;  ///< the plan's rates: independent of x
    S thrust;
    Vector3<S> tau_B;
  };
  template <class S>
  Command<S> law(const FlatOutput& f, const StateVector<S>& x) const noexcept {
    const double A[3] = {p_.Ax, p_.Ay, p_.Az}, wind[3] = {p_.wind_x, p_.wind_y, p_.wind_z};
    Vector3<S> d;
    for (int i = 0; i < 3; ++i) {
      const S pos = x[idx::x + i], vel = x[idx::vx + i];
      d[i] = (S(k_.kp[i]) * (S(f.pos[i]) - pos) + S(k_.kd[i]) * (S(f.vel[i]) - vel) +
              S(k_.kdd[i]) * (S(f.acc[i]) + linear_drag(S(A[i]), vel, S(wind[i])) / S(p_.m))) /  // eq. (27)
             S(1.0 + k_.kdd[i]);
    }
    const TiltThrust<S> tt = tilt_thrust(p_, d[0], d[1], d[2], S(f.psi));
    const TiltThrust<Jet2<double>> plan_tt = tilt_thrust_jet(p_, f);
    const Vector3<S> eta = x.template segment<3>(idx::euler);
    const Vector3<S> eta_dot = body_to_euler_rates(eta) * x.template segment<3>(idx::body_rates);
    Command<S> r;
    r.eta << tt.phi, tt.theta, S(f.psi);
    r.eta_dot << plan_tt.phi.d, plan_tt.theta.d, f.psi_dot;
    r.thrust = tt.thrust;
    Vector3<S> e = r.eta - eta;
    e[2] = wrap_angle(e[2]);
    const double I[3] = {p_.Ixx, p_.Iyy, p_.Izz};
    for (int i = 0; i < 3; ++i)
      r.tau_B[i] = S(I[i]) * (S(k_.katt_p[i]) * e[i] + S(k_.katt_d[i]) * (S(r.eta_dot[i]) - eta_dot[i]));
    return r;
  }
  const IntegratedPdGains& gains() const noexcept { return k_; }

 private:
  Params<double> p_;
  JounceTrajectory plan_;
  IntegratedPdGains k_;
};

/// du/dx of the feedforward: 0, its rotor speeds are a function of time only.
template <>
struct ControllerJacobian<FeedforwardController> {
  static constexpr bool available = true;
  template <class X>
  static bool eval(const FeedforwardController&, double, const X&, Controller::InputJacobian& du_dx) {
    du_dx.setZero();
    return true;
  }
};

/// du/dx of the integrated PD: AutoDiff of law() and its allocation, the code compute() evaluates.
template <>
struct ControllerJacobian<IntegratedPdController> {
  static constexpr bool available = true;
  template <class X>
  static bool eval(const IntegratedPdController& c, double t, const X& x, Controller::InputJacobian& du_dx) {
    using AD = detail::ControllerAD;
    const FlatOutput f = c.plan().at(t);
    const Params<AD> pa = c.params().cast<AD>();
    return detail::autodiff_input_jacobian([&](const StateVector<AD>& xa) {
      const auto cmd = c.law(f, xa);
      return allocate_speeds(pa, cmd.thrust, cmd.tau_B).omega;
    }, x, du_dx);
  }
};

/// Fig. 14: fly through checkpoints with the 5.1 feedforward, replanning from the actual position.
/// Each leg is a straight jounce plan (shape b, c) from where the vehicle is to the current target.
/// When a leg's plan has ended, the vehicle is "close enough" if within `radius` of the target:
/// the target advances to the next checkpoint; otherwise the leg is replanned to the same target.
/// After the last checkpoint it hovers (still open loop). Must be sampled (it has memory).
class CheckpointController final : public Controller {
 public:
  struct Options {
    double b = 0.5;       ///< jounce shape [s]
    double c = 1.0;       ///< coasting time [s]
    double radius = 0.25;  ///< "close enough" [m]
    int max_legs = 100;   ///< replanning budget (a leg that never gets closer would loop forever)
  };
  struct Leg {
    double t0;
    Vector3<double> from, to;
    int target;  ///< checkpoint index
  };

  CheckpointController(const Params<double>& p, std::vector<Vector3<double>> checkpoints, const Options& opt)
      : p_(p), cps_(std::move(checkpoints)), opt_(opt) {
    p_.validate();
    if (cps_.empty()) throw std::invalid_argument("CheckpointController: need at least one checkpoint");
    for (const auto& c : cps_)
      if (!c.allFinite()) throw std::invalid_argument("CheckpointController: checkpoints must be finite");
    if (!(opt.b > 0.0) || !(opt.c >= 0.0) || !(opt.radius > 0.0) || opt.max_legs < 1)
      throw std::invalid_argument("CheckpointController: need b > 0, c >= 0, radius > 0, max_legs >= 1");
  }
  explicit CheckpointController(const Params<double>& p, std::vector<Vector3<double>> checkpoints)
      : CheckpointController(p, std::move(checkpoints), Options{}) {}

  Input compute(double t, const State& x) override {
    const Vector3<double> pos = x.segment<3>(idx::position);
    if (!started_ || (t >= plan_.t_end() && !done_)) {
      if (started_ && (pos - cps_[static_cast<std::size_t>(target_)]).norm() <= opt_.radius) ++target_;
      if (target_ >= static_cast<int>(cps_.size())) {
        done_ = true;
        arrival_time_ = t;
        arrival_position_ = pos;
        plan_ = JounceTrajectory({}, pos, 0.0);  // hover where it is
      } else if (static_cast<int>(legs_.size()) >= opt_.max_legs) {
        done_ = true;
        plan_ = JounceTrajectory({}, pos, 0.0);
      } else {
        plan_ = JounceTrajectory::line(pos, cps_[static_cast<std::size_t>(target_)], opt_.b, opt_.c, t);
        legs_.push_back({t, pos, cps_[static_cast<std::size_t>(target_)], target_});
      }
      started_ = true;
    }
    return invert_flat_output(p_, plan_.at(t)).allocation.omega;
  }
  void reset() override {
    started_ = done_ = false;
    arrival_time_ = std::numeric_limits<double>::quiet_NaN();
    arrival_position_.setConstant(std::numeric_limits<double>::quiet_NaN());
    target_ = 0;
    legs_.clear();
    plan_ = JounceTrajectory();
  }
  bool is_stateless() const override { return false; }

  /// Every leg planned so far (a replan to the same target is a new leg).
  const std::vector<Leg>& legs() const noexcept { return legs_; }
  /// All checkpoints reached (or the leg budget spent: then reached() is false).
  bool done() const noexcept { return done_; }
  int checkpoints_reached() const noexcept { return target_; }
  bool reached() const noexcept { return target_ >= static_cast<int>(cps_.size()); }
  const std::vector<Vector3<double>>& checkpoints() const noexcept { return cps_; }
  /// When and where the final destination was found reached (NaN until then).
  double arrival_time() const noexcept { return arrival_time_; }
  const Vector3<double>& arrival_position() const noexcept { return arrival_position_; }
  const Options& options() const noexcept { return opt_; }

 private:
  Params<double> p_;
  std::vector<Vector3<double>> cps_;
  Options opt_;
  bool started_ = false, done_ = false;
  int target_ = 0;
  JounceTrajectory plan_;
  std::vector<Leg> legs_;
  double arrival_time_ = std::numeric_limits<double>::quiet_NaN();
  Vector3<double> arrival_position_ = Vector3<double>::Constant(std::numeric_limits<double>::quiet_NaN());
};

}  // namespace quadcopter
