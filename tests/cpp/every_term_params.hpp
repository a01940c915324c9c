#pragma once
// Parameters with every physics switch on, so that each term of a model is exercised (aerodynamics,
// products of inertia, ground effect and contact, the constant wind, the rotor limits): the
// recorder's graph (test_recorder.cpp) and Dual's Jacobians (test_dual.cpp) are checked on them.
#include <quadcopter/params.hpp>

namespace qct {

inline quadcopter::Params<double> every_term_params() {
  quadcopter::Params<double> p;
  p.c_Dx = 0.02, p.c_Dy = 0.03, p.c_Dz = 0.05;
  p.k_d = 1e-5, p.k_z = 2e-5, p.k_h = 1e-4, p.k_flap = 3e-6;
  p.Ixy = 1e-4, p.Ixz = -2e-4, p.Iyz = 5e-5;
  p.wind_x = 1.5, p.wind_y = -0.7, p.wind_z = 0.2;
  p.rotor_radius = 0.1, p.ground_z = 0.0;
  p.ground_stiffness = 2000.0, p.ground_damping = 30.0, p.ground_friction = 0.6;
  p.omega_min = 100.0, p.omega_max = 900.0;
  return p;
}

}  // namespace qct
