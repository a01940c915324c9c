#pragma once
// Shared helpers for the C++ tests.
#include <cmath>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
// The engine without the scenario registry (sim/scenarios.hpp, about a minute of compile time in
// every source that includes it): the tests that run the papers' scenarios include
// "compiled_once.hpp" before it.
#include <quadcopter/quadcopter.hpp>

namespace qct {

using quadcopter::NewtonEuler;
using quadcopter::Params;
using State = quadcopter::StateVector<double>;
using Input = quadcopter::RotorSpeeds<double>;

/// Parameters with every external effect removed: no gravity, no drag, no rotor inertia.
inline Params<double> free_body_params() {
  Params<double> p;
  p.g = 0.0;
  p.Ax = p.Ay = p.Az = 0.0;
  p.I_M = 0.0;
  return p;
}

/// A generic non-equilibrium state away from the Euler singularity.
inline State generic_state() {
  State x;
  x << 0.3, -0.2, 1.5, 0.4, -0.7, 0.2, 0.15, -0.25, 0.6, 0.8, -0.5, 1.2;
  return x;
}

/// Max-norm relative error, guarded near zero.
template <class A, class B>
double rel_err(const A& a, const B& b) {
  return (a - b).template lpNorm<Eigen::Infinity>() / std::max(1.0, b.template lpNorm<Eigen::Infinity>());
}

}  // namespace qct
