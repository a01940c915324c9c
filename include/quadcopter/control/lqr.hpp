#pragma once
// State-feedback LQR around a hover equilibrium, designed on the exact (AutoDiff) linearisation of
// any model and applied to the nonlinear model:
//   rotor-speed inputs:   omega   = omega_h   - K (x - x_ref)
//   squared-speed inputs: omega^2 = omega_h^2 - K (x - x_ref)        (Tang & Phelps' input)
// The yaw error is wrapped to [-pi, pi]. Commands are clipped to [0, omega_max] (the best feasible
// allocation under saturation is a separate step).
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "../analysis/linearize.hpp"
#include "../analysis/lqr.hpp"
#include "../rotors.hpp"
#include "../state.hpp"
#include "controller.hpp"

namespace quadcopter {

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
    State e = x - x_ref_;
    constexpr double kTwoPi = 6.283185307179586476925286766559;
    e[idx::psi] = std::remainder(e[idx::psi], kTwoPi);  // in [-pi, pi]
    const Input du = -(K_ * e);
    Input w;
    for (int i = 0; i < Model::kInputs; ++i) {
      const double v = kind_ == InputKind::rotor_speeds
                           ? omega_ref_[i] + du[i]
                           : std::sqrt(std::max(0.0, omega_ref_[i] * omega_ref_[i] + du[i]));
      w[i] = std::clamp(v, 0.0, omega_max_);
    }
    return w;
  }

  Input compute(double t, const State& x) override { return (*this)(t, x); }

  const Gain& gain() const noexcept { return K_; }
  const State& reference_state() const noexcept { return x_ref_; }
  const Input& reference_input() const noexcept { return omega_ref_; }
  InputKind input_kind() const noexcept { return kind_; }

 private:
  Gain K_;
  State x_ref_;
  Input omega_ref_;
  InputKind kind_;
  double omega_max_;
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
