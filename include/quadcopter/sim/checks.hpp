#pragma once
// What stops a simulate() run, checked at the boundary and after every step, in one place for the
// fixed-step and the variable-step loops: an unusable initial state (validate_initial_state), a
// new state that is not finite or reached or crossed the model's singularity (check_state), and a
// rotor command outside [0, omega_max] (infeasible_message); with the messages they report.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../rotation.hpp"
#include "../scalar.hpp"
#include "../state.hpp"
#include "trajectory.hpp"

namespace quadcopter {

/// Throws std::invalid_argument when x0 is not finite or sits on the model's attitude singularity.
template <class Model>
void validate_initial_state(const Model&, const typename Model::State& x0) {
  for (int i = 0; i < x0.size(); ++i)
    if (!std::isfinite(value_of(x0[i])))
      throw std::invalid_argument(std::string("simulate: initial state component ") + kStateNames[i] +
                                  " is not finite");
  if (!(std::abs(Model::singularity_measure(x0)) > kEulerSingularityCos))
    throw std::invalid_argument(std::string("simulate: initial state is singular: ") + Model::kSingularityName);
}

/// Why a new state stops the run (Status::success when it does not). A step can jump over the
/// singularity, so a sign change of the model's singularity measure also counts.
template <class Model>
Status check_state(const typename Model::State& x, double measure_before) noexcept {
  if (!x.allFinite()) return Status::non_finite_state;
  const double m = Model::singularity_measure(x);
  if (!(std::abs(m) > kEulerSingularityCos) || m * measure_before < 0.0) return Status::euler_singularity;
  return Status::success;
}

namespace detail {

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

template <class Model>
std::string state_message(Status s, double t) {
  std::ostringstream os;
  os << "simulate: stopped at t = " << t << " s: "
     << (s == Status::non_finite_state ? "the state is no longer finite" : Model::kSingularityName);
  return os.str();
}

}  // namespace detail

}  // namespace quadcopter
