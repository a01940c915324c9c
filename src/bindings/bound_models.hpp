#pragma once
// The model types the module binds, listed once. Every bind file that defines something per model
// type (bind_integrate.cpp: rk4_step / euler_step, bind_lqr.cpp: LqrController* and
// design_hover_lqr, bind_simulate_<k>.cpp: _simulate) iterates over BoundModels with
// for_each_model, so adding a model type is one line below (plus its py::class_, which
// bind_models.cpp or bind_trajectory.cpp defines before any of these run). Each model's
// linearize() (its AutoDiff Jacobian) is compiled once, in model_jacobians.cpp.
#include <cstddef>
#include <utility>

#include <quadcopter/analysis/linearize.hpp>
#include <quadcopter/models/euler_lagrange.hpp>
#include <quadcopter/models/linear.hpp>
#include <quadcopter/models/motors.hpp>
#include <quadcopter/models/newton_euler.hpp>
#include <quadcopter/models/newton_euler_quaternion.hpp>
#include <quadcopter/models/tang_phelps.hpp>
#include <quadcopter/models/wind.hpp>
#include <quadcopter/models/with_wind.hpp>

namespace qcb {

template <class... T>
struct TypeList {
  static constexpr std::size_t size = sizeof...(T);
};

/// One bound model type M: _simulate has an overload for every one; Steps: rk4_step / euler_step
/// overloads too; LqrClass: the Python name of LqrController<M> (with a design_hover_lqr
/// overload), nullptr for none.
template <class M, bool Steps, const char* LqrClass>
struct Bound {
  using Model = M;
  static constexpr bool kSteps = Steps;
  static constexpr const char* kLqrClass = LqrClass;
};

inline constexpr char kLqrNewtonEuler[] = "LqrController";
inline constexpr char kLqrEulerLagrange[] = "LqrControllerEulerLagrange";
inline constexpr char kLqrTangPhelps[] = "LqrControllerTangPhelps";
inline constexpr char kLqrLinear[] = "LqrControllerLinear";

/// The bound model types, in registration order (it is the order of the overloads, and so of the
/// stub's entries): X(model, Steps, LqrClass) per model. The WithWind classes are defined in
/// bind_wind.cpp. A macro so that the one list also gives the explicit instantiations below.
#define QCB_BOUND_MODELS(X)                                                                          \
  X(quadcopter::NewtonEuler<double>, true, kLqrNewtonEuler)                                          \
  X(quadcopter::EulerLagrange<double>, true, kLqrEulerLagrange)                                      \
  X(quadcopter::TangPhelps<double>, true, kLqrTangPhelps)                                            \
  X(quadcopter::WindyNewtonEuler<double>, false, nullptr)                                            \
  X(quadcopter::LinearModel<double>, false, kLqrLinear)                                              \
  X(quadcopter::NewtonEulerQuaternion<double>, true, nullptr)                                        \
  X(quadcopter::WithMotors<quadcopter::NewtonEuler<double>>, true, nullptr)                          \
  X(quadcopter::WithMotors<quadcopter::NewtonEulerQuaternion<double>>, true, nullptr)                \
  X(quadcopter::WithWind<quadcopter::NewtonEuler<double>>, true, nullptr)                            \
  X(quadcopter::WithWind<quadcopter::NewtonEulerQuaternion<double>>, true, nullptr)                  \
  X(quadcopter::WithWind<quadcopter::WithMotors<quadcopter::NewtonEulerQuaternion<double>>>, true, nullptr)

namespace detail {
struct ListEnd {};
template <class In, class Out>
struct StripEnd;
template <class... Out>
struct StripEnd<TypeList<ListEnd>, TypeList<Out...>> {
  using type = TypeList<Out...>;
};
template <class H, class... T, class... Out>
struct StripEnd<TypeList<H, T...>, TypeList<Out...>> : StripEnd<TypeList<T...>, TypeList<Out..., H>> {};
}  // namespace detail

#define QCB_BOUND_ENTRY(M, Steps, LqrClass) Bound<M, Steps, LqrClass>,
using BoundModels = detail::StripEnd<TypeList<QCB_BOUND_MODELS(QCB_BOUND_ENTRY) detail::ListEnd>, TypeList<>>::type;
#undef QCB_BOUND_ENTRY

}  // namespace qcb

// linearize() of every bound model: its AutoDiff instantiation of the model is the heaviest code of
// the module (the model's whole derivative on derivative vectors of N + M entries, which state_jacobian,
// CVODE's exact Jacobians, the closed loops and the LQR designs all use). Compiled once, in
// model_jacobians.cpp (QCB_JACOBIANS_DEFINE); every other source that includes this file calls it.
#ifdef QCB_JACOBIANS_DEFINE
#define QCB_JACOBIANS_INSTANTIATION template
#else
#define QCB_JACOBIANS_INSTANTIATION extern template
#endif
#define QCB_LINEARIZE(M, Steps, LqrClass)                                                                \
  QCB_JACOBIANS_INSTANTIATION quadcopter::Linearization<M::kStates, M::kInputs> quadcopter::linearize<M, 0>( \
      const M&, const M::State&, const M::Input&, double);
QCB_BOUND_MODELS(QCB_LINEARIZE)
#undef QCB_LINEARIZE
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

/// f(Bound<M, ...>{}) for every bound model type, in list order.
template <class F>
void for_each_model(F&& f) {
  for_each_model_in<0, BoundModels::size>(f);
}

}  // namespace qcb
