#pragma once
// A linear(ised) model run through the same engine as the nonlinear ones:
//   x_dot = A (x - x_ref) + B (v(omega) - v_ref),
// with v = omega (rotor-speed inputs) or v = omega^2 (squared speeds, Tang & Phelps' u_i = Omega_i^2),
// and v_ref the input at the operating point. Tang & Phelps (2017) section 3.2 simulates exactly
// this with their printed A and B (Appendix A, ode45 on eom), so their experiments become scenarios
// with the engine's integrators, controllers, CSV and plots. A linear model has no attitude
// singularity.
#include <array>
#include <cmath>
#include <stdexcept>

#include "../params.hpp"
#include "../rotors.hpp"
#include "../scalar.hpp"
#include "../state.hpp"

namespace quadcopter {

template <class Scalar_>
class LinearModel {
 public:
  using Scalar = Scalar_;
  using State = StateVector<Scalar>;
  using Input = RotorSpeeds<Scalar>;
  static constexpr int kStates = kStateSize;
  static constexpr int kInputs = kInputSize;
  static constexpr std::array<const char*, kStates> kStateNames = ::quadcopter::kStateNames;
  using MatrixA = Eigen::Matrix<Scalar, kStates, kStates>;
  using MatrixB = Eigen::Matrix<Scalar, kStates, kInputs>;

  /// omega_ref: the operating point's rotor speeds [rad/s]; params: limits (omega_max) and hover.
  LinearModel(const MatrixA& A, const MatrixB& B, InputKind kind, const Params<Scalar>& params,
              const State& x_ref = State::Zero())
      : A_(A), B_(B), kind_(kind), p_(params), x_ref_(x_ref) {
    p_.validate();
    for (int i = 0; i < A.size(); ++i)
      if (!std::isfinite(value_of(A.data()[i]))) throw std::invalid_argument("LinearModel: A is not finite");
    for (int i = 0; i < B.size(); ++i)
      if (!std::isfinite(value_of(B.data()[i]))) throw std::invalid_argument("LinearModel: B is not finite");
    for (int i = 0; i < x_ref.size(); ++i)
      if (!std::isfinite(value_of(x_ref[i]))) throw std::invalid_argument("LinearModel: x_ref is not finite");
    const Scalar wh = hover_speed(p_);
    v_ref_ = Input::Constant(kind == InputKind::rotor_speeds ? wh : wh * wh);
  }

  const Params<Scalar>& params() const noexcept { return p_; }
  const MatrixA& A() const noexcept { return A_; }
  const MatrixB& B() const noexcept { return B_; }
  InputKind input_kind() const noexcept { return kind_; }
  const State& reference_state() const noexcept { return x_ref_; }

  template <class T>
  LinearModel<T> cast() const {
    return LinearModel<T>(A_.template cast<T>(), B_.template cast<T>(), kind_, p_.template cast<T>(),
                          x_ref_.template cast<T>());
  }
  template <class DX, class DU>
  State derivative(const Eigen::MatrixBase<DX>& x, const Eigen::MatrixBase<DU>& omega) const noexcept {
    Input v;
    for (int i = 0; i < kInputs; ++i) v[i] = kind_ == InputKind::rotor_speeds ? Scalar(omega[i]) : Scalar(omega[i] * omega[i]);
    return A_ * (State(x) - x_ref_) + B_ * (v - v_ref_);
  }

  State hover_state() const { return x_ref_; }
  Input hover_input() const { return Input::Constant(hover_speed(p_)); }

 private:
  MatrixA A_;
  MatrixB B_;
  InputKind kind_;
  Params<Scalar> p_;
  State x_ref_;
  Input v_ref_;
};

}  // namespace quadcopter
