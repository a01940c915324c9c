#pragma once
// A bound model behind function pointers, for simulate(): every bound model with N states and the
// same input check (Saturates: a command the model clamps itself, or rotor speeds range-checked
// against omega_max) runs the one simulate() instantiation of ErasedModel<N, Saturates>, compiled
// once (QCB_SIMULATE_GROUPS, sim/bind_simulate.hpp), where a template per model type compiled simulate() with every
// method (euler, rk4, rk45, CVODE, their closed loops and events) eleven times: most of the module's
// compile time. It is the model concept (models/concept.hpp) with its optional parts as values:
//   derivative        the model's own (model_rhs, compiled once per model type); the integrators
//                     call it through one pointer per evaluation
//   linearization     the model's own linearize() (its Dual instantiation, model_jacobians.cpp),
//                     so CVODE's exact Newton matrices are the same bits
//   singularity       the model's measure and name; 1 (never singular) for a model without one
//   normalize_state, validate_state   the model's, or nothing
//   kStateNames       the model's (every bound model names its states)
// so a run gives the bits the model's own simulate() gives (tests/python: every model, every method).
#include <array>
#include <type_traits>

#include <Eigen/Core>

#include <quadcopter/analysis/linearize.hpp>
#include <quadcopter/models/concept.hpp>
#include <quadcopter/params.hpp>

namespace qcb {

/// f(t, x, u) of model M (detail::rhs: its derivative, time-varying or not), out of line: compiled
/// once per bound model (model_jacobians.cpp, bound_models.hpp's QCB_RHS list), and called from
/// every source that evaluates a bound model's derivative for Python (simulate, the steps, derivative).
template <class M>
typename M::State model_rhs(const M& model, double t, const typename M::State& x,
                            const typename M::Input& u) noexcept {
  return quadcopter::detail::rhs(model, t, x, u);
}

template <int N, bool Saturates>
class ErasedModel {
 public:
  using Scalar = double;
  using State = Eigen::Matrix<double, N, 1>;
  using Input = Eigen::Matrix<double, 4, 1>;
  static constexpr int kStates = N;
  static constexpr int kInputs = 4;
  static constexpr bool kSaturatesInput = Saturates;

  /// `model` must outlive this view (it is the Python object's C++ model, held for the run).
  template <class M>
  explicit ErasedModel(const M& model) noexcept
      : kStateNames(M::kStateNames),
        model_(&model),
        params_(&model.params()),
        f_(&derivative_of<M>),
        lin_(&linearization_of<M>) {
    static_assert(M::kStates == N && M::kInputs == 4 && quadcopter::saturates_input_v<M> == Saturates,
                  "ErasedModel: the model's state size and input check are the view's");
    static_assert(quadcopter::has_state_names_v<M>, "ErasedModel: a model that names its states (kStateNames)");
    static_assert(std::is_same_v<typename M::State, State> && std::is_same_v<typename M::Input, Input>,
                  "ErasedModel: a double-precision model with Eigen column vectors");
    if constexpr (quadcopter::has_singularity_v<M>) {
      sing_ = &singularity_of<M>;
      kSingularityName = M::kSingularityName;
    }
    if constexpr (quadcopter::has_normalize_state_v<M>)
      norm_ = [](const void* m, State& x) noexcept { static_cast<const M*>(m)->normalize_state(x); };
    if constexpr (quadcopter::has_validate_state_v<M>)
      valid_ = [](const void* m, const State& x) { static_cast<const M*>(m)->validate_state(x); };
  }

  State derivative(double t, const State& x, const Input& u) const noexcept { return f_(model_, t, x, u); }
  quadcopter::Linearization<N, 4> linearization(double t, const State& x, const Input& u) const {
    return lin_(model_, t, x, u);
  }
  double singularity_measure(const State& x) const noexcept { return sing_ ? sing_(x) : 1.0; }
  void normalize_state(State& x) const noexcept {
    if (norm_) norm_(model_, x);
  }
  void validate_state(const State& x) const {
    if (valid_) valid_(model_, x);
  }
  /// For the rotor-speed check (omega_max) of a model that does not saturate its input.
  const quadcopter::Params<double>& params() const noexcept { return *params_; }

  // The traits simulate() reads through the model (models/concept.hpp), here values of the view.
  std::array<const char*, N> kStateNames;
  const char* kSingularityName = "";

 private:
  template <class M>
  static State derivative_of(const void* m, double t, const State& x, const Input& u) noexcept {
    return model_rhs(*static_cast<const M*>(m), t, x, u);
  }
  template <class M>
  static quadcopter::Linearization<N, 4> linearization_of(const void* m, double t, const State& x, const Input& u) {
    return quadcopter::linearize(*static_cast<const M*>(m), x, u, t);
  }
  template <class M>
  static double singularity_of(const State& x) noexcept {
    return M::singularity_measure(x);
  }

  const void* model_;
  const quadcopter::Params<double>* params_;
  State (*f_)(const void*, double, const State&, const Input&) noexcept;
  quadcopter::Linearization<N, 4> (*lin_)(const void*, double, const State&, const Input&);
  double (*sing_)(const State&) noexcept = nullptr;
  void (*norm_)(const void*, State&) noexcept = nullptr;
  void (*valid_)(const void*, const State&) = nullptr;
};

/// The view of bound model type M.
template <class M>
using ErasedModelOf = ErasedModel<M::kStates, quadcopter::saturates_input_v<M>>;

}  // namespace qcb
