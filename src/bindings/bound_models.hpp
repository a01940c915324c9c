#pragma once
// The bound models (model_list.hpp's one list) with their traits, read from their types. Every bind
// file that defines something per model type (the classes, _simulate, rk4_step / euler_step, the
// LQR classes, the sensors' truths, rollout's kernels) iterates over BoundModels with for_each_model,
// so adding a model type is its header and one line of QCB_BOUND_MODELS. Each model's linearize()
// (its AutoDiff Jacobian) is compiled once, in model_jacobians.cpp.
#include <cstddef>
#include <type_traits>
#include <utility>

#include <quadcopter/analysis/linearize.hpp>
#include <quadcopter/sensors/sensed_controller.hpp>

#include "model_list.hpp"
#include "sim/erased_model.hpp"

namespace qcb {

/// What a model type is made of, read from its type: the rigid-body model at its root and the layers
/// around it (WithMotors, WithWind), as the Python keywords `Root(params, motors=..., wind=...)` pick.
template <class M>
struct Layers {
  using Root = M;
  static constexpr bool kMotors = false, kWind = false;
};
template <class B>
struct Layers<quadcopter::WithMotors<B>> {
  using Root = typename Layers<B>::Root;
  using Inner = B;
  static constexpr bool kMotors = true, kWind = Layers<B>::kWind;
};
template <class B, class W>
struct Layers<quadcopter::WithWind<B, W>> {
  using Root = typename Layers<B>::Root;
  using Inner = B;
  static constexpr bool kMotors = Layers<B>::kMotors, kWind = true;
};

/// One bound model type M and its Python class name; Steps, LqrClass and Batch as QCB_BOUND_MODELS
/// says. The rest is read from the type: kVariant (a WithMotors / WithWind layer: its class is defined from
/// the registry: models/bind_models.cpp, models/bind_with_wind.cpp), kSensors (a rigid body whose truths the sensors read) and
/// kSensed (a SensedController can fly it).
template <class M, const char* Name, bool Steps, const char* LqrClass, bool Batch>
struct Bound {
  using Model = M;
  using Root = typename Layers<M>::Root;
  static constexpr const char* kName = Name;
  static constexpr bool kSteps = Steps;
  static constexpr const char* kLqrClass = LqrClass;
  static constexpr bool kBatch = Batch;
  static constexpr bool kMotors = Layers<M>::kMotors, kWind = Layers<M>::kWind;
  static constexpr bool kVariant = kMotors || kWind;
  static constexpr bool kSensors = quadcopter::sensors::is_rigid_body_v<M>;
  static constexpr bool kSensed = quadcopter::sensors::SensedController::flies_v<M>;
};

namespace names {
#define QCB_NAME(Name, M, Steps, LqrClass, Batch) inline constexpr char Name[] = #Name;
QCB_BOUND_MODELS(QCB_NAME)
#undef QCB_NAME
}  // namespace names

#define QCB_BOUND_ENTRY(Name, M, Steps, LqrClass, Batch) TypeList<Bound<M, names::Name, Steps, LqrClass, Batch>>,
using BoundModels = Concat<QCB_BOUND_MODELS(QCB_BOUND_ENTRY) TypeList<>>;
#undef QCB_BOUND_ENTRY

}  // namespace qcb

// linearize() of every bound model (and its derivative, model_rhs): its AutoDiff instantiation of the model is the heaviest code of
// the module (the model's whole derivative on derivative vectors of N + M entries, which state_jacobian,
// CVODE's exact Jacobians, the closed loops and the LQR designs all use). Compiled once, in
// model_jacobians.cpp (QCB_JACOBIANS_DEFINE); every other source that includes this file calls it.
#ifdef QCB_JACOBIANS_DEFINE
#define QCB_JACOBIANS_INSTANTIATION template
#else
#define QCB_JACOBIANS_INSTANTIATION extern template
#endif
#define QCB_LINEARIZE(Name, M, Steps, LqrClass, Batch)                                                                \
  QCB_JACOBIANS_INSTANTIATION quadcopter::Linearization<M::kStates, M::kInputs> quadcopter::linearize<M, 0>( \
      const M&, const M::State&, const M::Input&, double);
QCB_BOUND_MODELS(QCB_LINEARIZE)
#undef QCB_LINEARIZE
// And each model's derivative, out of line (sim/erased_model.hpp: model_rhs), in the same source.
#define QCB_RHS(Name, M, Steps, LqrClass, Batch)                                                                \
  QCB_JACOBIANS_INSTANTIATION M::State qcb::model_rhs<M>(const M&, double, const M::State&, const M::Input&) noexcept;
QCB_BOUND_MODELS(QCB_RHS)
#undef QCB_RHS
#undef QCB_JACOBIANS_INSTANTIATION

namespace qcb {

namespace detail {
template <std::size_t I, class List>
struct TypeAt;
template <std::size_t I, class Head, class... Tail>
struct TypeAt<I, TypeList<Head, Tail...>> : TypeAt<I - 1, TypeList<Tail...>> {};
template <class Head, class... Tail>
struct TypeAt<0, TypeList<Head, Tail...>> {
  using type = Head;
};
template <std::size_t Begin, class F, std::size_t... I>
void for_each_model_at(F& f, std::index_sequence<I...>) {
  (f(typename TypeAt<Begin + I, BoundModels>::type{}), ...);
}
}  // namespace detail

/// f(Bound<M, ...>{}) for every bound model type with index in [Begin, End), in list order.
template <std::size_t Begin, std::size_t End, class F>
void for_each_model_in(F&& f) {
  static_assert(Begin <= End && End <= BoundModels::size, "for_each_model_in: range outside BoundModels");
  detail::for_each_model_at<Begin>(f, std::make_index_sequence<End - Begin>{});
}

namespace detail {
template <class Root, class... B>
constexpr bool any_variant_of(TypeList<B...>) noexcept {
  return ((B::kVariant && std::is_same_v<typename B::Root, Root>) || ...);
}
}  // namespace detail
/// Whether the registry has a WithMotors / WithWind variant of the root model Root.
template <class Root>
inline constexpr bool kHasVariants = detail::any_variant_of<Root>(BoundModels{});

/// f(Bound<M, ...>{}) for every bound model type, in list order.
template <class F>
void for_each_model(F&& f) {
  for_each_model_in<0, BoundModels::size>(f);
}

}  // namespace qcb
