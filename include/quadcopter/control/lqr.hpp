#pragma once
// State-feedback LQR around a hover equilibrium, designed on the exact (AutoDiff) linearisation of
// any model and applied to the nonlinear model:
//   rotor-speed inputs:   omega   = omega_h   - K (x - x_ref)
//   squared-speed inputs: omega^2 = omega_h^2 - K (x - x_ref)        (Tang & Phelps' input)
// The yaw error is wrapped to [-pi, pi] (wrap_angle). Saturation: each rotor command is clipped to
// [0, omega_max] (a squared-speed command below 0 becomes 0). The law is linear in the rotor
// commands, so clipping per rotor is its saturation; thrust-and-torque laws use allocate().
//
// linear_feedback is the ONE copy of the law, templated on the scalar: LqrController (double) and
// the batch engine's in-loop feedback (batch/rollout.hpp, on SIMD lanes) evaluate this code.
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "../analysis/linearize.hpp"
#include "../analysis/linear_analysis.hpp"
#include "../rotors.hpp"
#include "../scalar.hpp"
#include "../state.hpp"
#include "controller.hpp"

namespace quadcopter {

/// Rotor speeds of the linear feedback omega = omega_ref - K (x - x_ref) (or its squared-speed
/// form), yaw error wrapped, clipped to [0, omega_max]; any scalar.
template <class Scalar, class GainDerived>
RotorSpeeds<Scalar> linear_feedback(const Eigen::MatrixBase<GainDerived>& K, const StateVector<Scalar>& x_ref,
                                    const RotorSpeeds<Scalar>& omega_ref, InputKind kind, const Scalar& omega_max,
                                    const StateVector<Scalar>& x) noexcept {
  static_assert(std::is_same_v<typename GainDerived::Scalar, Scalar>, "linear_feedback: K in the scalar of x");
  using std::sqrt;
  StateVector<Scalar> e = x - x_ref;
  e[idx::psi] = wrap_angle(e[idx::psi]);
  const RotorSpeeds<Scalar> du = -K.lazyProduct(e);
  const Scalar zero(0);
  RotorSpeeds<Scalar> w;
  for (int i = 0; i < 4; ++i) {
    const Scalar squared = omega_ref[i] * omega_ref[i] + du[i];
    const Scalar v = kind == InputKind::rotor_speeds ? Scalar(omega_ref[i] + du[i])
                                                     : Scalar(sqrt(if_less(squared, zero, zero, squared)));
    w[i] = clamp_to(v, zero, omega_max);
  }
  return w;
}

template <class Model>
class LqrController final : public Controller {
 public:
  using State = typename Model::State;
  using Input = typename Model::Input;
  static_assert(std::is_same_v<State, Controller::State> && std::is_same_v<Input, Controller::Input>,
                "LqrController: a 12-state, 4-input double-precision model");
  using Gain = Eigen::Matrix<double, Model::kInputs, Model::kStates>;

  LqrController(const Gain& K, const State& x_ref, const Input& omega_ref, InputKind kind, double omega_max)
      : K_(K), x_ref_(x_ref), omega_ref_(omega_ref), kind_(kind), omega_max_(omega_max) {}

  Input operator()(double /*t*/, const State& x) const noexcept {
    return linear_feedback(K_, x_ref_, omega_ref_, kind_, omega_max_, x);
  }

  Input compute(double t, const State& x) override { return (*this)(t, x); }

  const Gain& gain() const noexcept { return K_; }
  const State& reference_state() const noexcept { return x_ref_; }
  const Input& reference_input() const noexcept { return omega_ref_; }
  InputKind input_kind() const noexcept { return kind_; }
  double omega_max() const noexcept { return omega_max_; }

 private:
  Gain K_;
  State x_ref_;
  Input omega_ref_;
  InputKind kind_;
  double omega_max_;
};

/// du/dx of the LQR: AutoDiff of linear_feedback, the law it evaluates (-K where no rotor clips).
template <class Model>
struct ControllerJacobian<LqrController<Model>> {
  static constexpr bool available = true;
  template <class X>
  static bool eval(const LqrController<Model>& c, double /*t*/, const X& x, Controller::InputJacobian& du_dx) {
    using AD = detail::ControllerAD;
    const Eigen::Matrix<AD, Model::kInputs, Model::kStates> K = c.gain().template cast<AD>();
    const StateVector<AD> x_ref = c.reference_state().template cast<AD>();
    const RotorSpeeds<AD> w_ref = c.reference_input().template cast<AD>();
    return detail::autodiff_input_jacobian([&](const StateVector<AD>& xa) {
      return linear_feedback(K, x_ref, w_ref, c.input_kind(), AD(c.omega_max()), xa);
    }, x, du_dx);
  }
};

/// Designs the LQR on the exact linearisation of `model` at hover (position xi, yaw psi).
template <class Model>
LqrController<Model> design_hover_lqr(const Model& model, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                      InputKind kind = InputKind::rotor_speeds,
                                      const Eigen::Vector3d& xi = Eigen::Vector3d::Zero(), double psi = 0.0,
                                      LqrResult* design = nullptr) {
  typename Model::State x_ref = Model::State::Zero();
  x_ref.template segment<3>(idx::position) = xi;
  x_ref[idx::psi] = psi;
  const typename Model::Input w_ref = model.hover_input();
  const auto lin = kind == InputKind::rotor_speeds ? linearize(model, x_ref, w_ref)
                                                   : linearize_squared_inputs(model, x_ref, w_ref);
  LqrResult res = lqr(lin.A, lin.B, Q, R);
  typename LqrController<Model>::Gain K = res.K;
  if (design) *design = std::move(res);
  return LqrController<Model>(K, x_ref, w_ref, kind, static_cast<double>(model.params().omega_max));
}

}  // namespace quadcopter
