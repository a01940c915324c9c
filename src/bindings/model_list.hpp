#pragma once
// The model types the module binds, listed once (QCB_BOUND_MODELS), with only what the list itself
// needs: the model headers and a type list. bound_models.hpp reads the rest of each model's traits
// from its type; the batch kernels (batch/batch_kernels.hpp) take the batchable ones from here, so
// every ISA level's kernel table follows the same list without including the binding layer.
#include <cstddef>
#include <type_traits>

#include <quadcopter/models/euler_lagrange.hpp>
#include <quadcopter/models/linear.hpp>
#include <quadcopter/models/motors.hpp>
#include <quadcopter/models/newton_euler.hpp>
#include <quadcopter/models/newton_euler_quaternion.hpp>
#include <quadcopter/models/tang_phelps.hpp>
#include <quadcopter/models/wind_field.hpp>
#include <quadcopter/models/with_wind.hpp>

#ifdef QUADCOPTER_REGISTRY_PROBE
#include "registry_probe.hpp"
#endif

namespace qcb {

template <class... T>
struct TypeList {
  static constexpr std::size_t size = sizeof...(T);
};

namespace detail {
template <class... Lists>
struct Concat;
template <>
struct Concat<> {
  using type = TypeList<>;
};
template <class... A>
struct Concat<TypeList<A...>> {
  using type = TypeList<A...>;
};
template <class... A, class... B, class... Rest>
struct Concat<TypeList<A...>, TypeList<B...>, Rest...> : Concat<TypeList<A..., B...>, Rest...> {};
}  // namespace detail
/// The type lists Lists... one after the other.
template <class... Lists>
using Concat = typename detail::Concat<Lists...>::type;

inline constexpr char kLqrNewtonEuler[] = "LqrController";
inline constexpr char kLqrEulerLagrange[] = "LqrControllerEulerLagrange";
inline constexpr char kLqrTangPhelps[] = "LqrControllerTangPhelps";
inline constexpr char kLqrLinear[] = "LqrControllerLinear";

#ifdef QUADCOPTER_REGISTRY_PROBE
#define QCB_PROBE_MODELS(X) QCB_REGISTRY_PROBE_MODELS(X)
#else
#define QCB_PROBE_MODELS(X)
#endif

/// The bound model types, in registration order (it is the order of the overloads, and so of the
/// stub's entries): X(PythonName, model, Steps, LqrClass, Batch) per model. Steps: rk4_step /
/// euler_step overloads; LqrClass: the Python name of LqrController<M> (nullptr: none); Batch: the
/// batch engine flies it (quadcopter.rollout(model=...), a kernel per scalar at every ISA level; the
/// model's cast<Lanes>() must be evaluable on batch::Lanes). A root model
/// without a hand-written class gets a generic one (bind_models.cpp); a variant's (WithMotors,
/// WithWind) class comes from this line alone, after its inner model's. A macro so that the one
/// list also gives the names, the batch list and the explicit instantiations.
#define QCB_BOUND_MODELS(X)                                                                                \
  X(NewtonEuler, quadcopter::NewtonEuler<double>, true, kLqrNewtonEuler, true)                              \
  X(EulerLagrange, quadcopter::EulerLagrange<double>, true, kLqrEulerLagrange, false)                       \
  X(TangPhelps, quadcopter::TangPhelps<double>, true, kLqrTangPhelps, false)                                \
  X(NewtonEulerInWindField, quadcopter::NewtonEulerInWindField<double>, false, nullptr, false)              \
  X(LinearModel, quadcopter::LinearModel<double>, false, kLqrLinear, false)                                 \
  X(NewtonEulerQuaternion, quadcopter::NewtonEulerQuaternion<double>, true, nullptr, true)                  \
  X(NewtonEulerWithMotors, quadcopter::WithMotors<quadcopter::NewtonEuler<double>>, true, nullptr, false)   \
  X(NewtonEulerQuaternionWithMotors, quadcopter::WithMotors<quadcopter::NewtonEulerQuaternion<double>>, true, \
    nullptr, true)                                                                                         \
  X(NewtonEulerWithWind, quadcopter::WithWind<quadcopter::NewtonEuler<double>>, true, nullptr, false)       \
  X(NewtonEulerQuaternionWithWind, quadcopter::WithWind<quadcopter::NewtonEulerQuaternion<double>>, true,    \
    nullptr, false)                                                                                        \
  X(NewtonEulerQuaternionWithMotorsWithWind,                                                               \
    quadcopter::WithWind<quadcopter::WithMotors<quadcopter::NewtonEulerQuaternion<double>>>, true, nullptr,  \
    false)                                                                                                 \
  QCB_PROBE_MODELS(X)

#define QCB_BATCH_ENTRY(Name, M, Steps, LqrClass, Batch) std::conditional_t<Batch, TypeList<M>, TypeList<>>,
/// The model types the batch engine flies, in list order (each kernel table's order).
using BatchModelTypes = Concat<QCB_BOUND_MODELS(QCB_BATCH_ENTRY) TypeList<>>;
#undef QCB_BATCH_ENTRY

}  // namespace qcb
