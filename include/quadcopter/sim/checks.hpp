#pragma once
// What stops a simulate() run, checked at the boundary and after every step, in one place for the
// fixed-step and the variable-step loops: an unusable initial state (validate_initial_state), a
// new state that is not finite or reached or crossed the model's singularity (check_state), and a
// rotor command outside [0, omega_max] (InputCheck); with the messages they report. The
// singularity and rotor-limit checks apply to models that have those parts (models/concept.hpp).
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../models/concept.hpp"
#include "../rotation.hpp"
#include "../scalar.hpp"
#include "../state.hpp"
#include "trajectory.hpp"

namespace quadcopter {

namespace detail {
/// Name of state component i in messages: the model's kStateNames, else "x[i]". The model's traits
/// are read through the instance here and below (a static member or a member of it: concept.hpp).
template <class Model>
std::string state_name(const Model& model, int i) {
  if constexpr (has_state_names_v<Model>) return model.kStateNames[static_cast<std::size_t>(i)];
  else return static_cast<void>(model), "x[" + std::to_string(i) + "]";
}

/// Projects x onto the model's state manifold (normalize_state) for a model that has one; the
/// integrators' normalisation policy, models/concept.hpp.
template <class Model>
void normalize_if_any(const Model& model, typename Model::State& x) noexcept {
  if constexpr (has_normalize_state_v<Model>) model.normalize_state(x);
  else static_cast<void>(model), static_cast<void>(x);
}
}  // namespace detail

/// Throws std::invalid_argument when x0 is not finite, sits on the model's attitude singularity
/// (for a model that has one: has_singularity_v, models/concept.hpp) or is refused by the model's
/// own validate_state (has_validate_state_v).
template <class Model>
void validate_initial_state(const Model& model, const typename Model::State& x0) {
  for (int i = 0; i < x0.size(); ++i)
    if (!std::isfinite(value_of(x0[i])))
      throw std::invalid_argument(std::string("simulate: initial state component ") + detail::state_name(model, i) +
                                  " is not finite");
  if constexpr (has_singularity_v<Model>)
    if (!(std::abs(model.singularity_measure(x0)) > kEulerSingularityCos))
      throw std::invalid_argument(std::string("simulate: initial state is singular: ") + model.kSingularityName);
  if constexpr (has_validate_state_v<Model>) {
    try {
      model.validate_state(x0);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("simulate: initial state: ") + e.what());
    }
  }
}

/// Why a new state stops the run (Status::success when it does not). A step can jump over the
/// singularity, so a sign change of the model's singularity measure also counts. A model without
/// a singularity is only checked for finiteness (measure_before is then unused).
template <class Model>
Status check_state(const Model& model, const typename Model::State& x, double measure_before) noexcept {
  if (!x.allFinite()) return Status::non_finite_state;
  if constexpr (has_singularity_v<Model>) {
    const double m = model.singularity_measure(x);
    if (!(std::abs(m) > kEulerSingularityCos) || m * measure_before < 0.0) return Status::euler_singularity;
  } else {
    static_cast<void>(model), static_cast<void>(measure_before);
  }
  return Status::success;
}

namespace detail {

/// The model's singularity measure at x (the argument check_state compares with), or 1 for a
/// model without a singularity.
template <class Model>
double singularity_measure_of(const Model& model, const typename Model::State& x) noexcept {
  if constexpr (has_singularity_v<Model>) {
    return model.singularity_measure(x);
  } else {
    static_cast<void>(model), static_cast<void>(x);
    return 1.0;
  }
}

/// Empty if every rotor speed is in [0, wmax] (NaN is not), else the message.
template <class Input>
std::string infeasible_message(const Input& u, double wmax, double t) {
  for (int i = 0; i < u.size(); ++i) {
    const double w = value_of(u[i]);
    if (!(w >= 0.0 && w <= wmax)) {
      std::ostringstream os;
      os << "simulate: infeasible rotor command at t = " << t << " s: rotor " << (i + 1) << " speed " << w
         << " rad/s is outside [0, " << wmax << "]";
      return os.str();
    }
  }
  return {};
}

/// The check of every applied input: rotor speeds within [0, params().omega_max] for a model with
/// a rotor limit (has_rotor_limit_v, models/concept.hpp); for a model without one (its inputs need
/// not be rotor speeds, or it saturates them itself: WithMotors) only finiteness.
template <class Model>
class InputCheck {
 public:
  explicit InputCheck(const Model& model) noexcept {
    if constexpr (has_rotor_limit_v<Model>) wmax_ = value_of(model.params().omega_max);
    else static_cast<void>(model);  // no limit: nothing to read
  }
  /// Empty if u may be applied at t, else the message.
  template <class Input>
  std::string operator()(const Input& u, double t) const {
    if constexpr (has_rotor_limit_v<Model>) {
      return infeasible_message(u, wmax_, t);
    } else {
      for (int i = 0; i < u.size(); ++i)
        if (!std::isfinite(value_of(u[i]))) {
          std::ostringstream os;
          os << "simulate: non-finite input at t = " << t << " s: component " << (i + 1) << " is " << value_of(u[i]);
          return os.str();
        }
      return {};
    }
  }

 private:
  double wmax_ = 0.0;
};

template <class Model>
std::string state_message(const Model& model, Status s, double t) {
  std::ostringstream os;
  os << "simulate: stopped at t = " << t << " s: ";
  if constexpr (has_singularity_v<Model>)
    os << (s == Status::non_finite_state ? "the state is no longer finite" : model.kSingularityName);
  else
    os << (s == Status::non_finite_state ? "the state is no longer finite" : to_string(s)), static_cast<void>(model);
  return os.str();
}

inline std::string cancelled_message(double t) {
  std::ostringstream os;
  os << "simulate: cancelled by should_stop at t = " << t << " s";
  return os.str();
}

}  // namespace detail

}  // namespace quadcopter
