#pragma once
// Umbrella header with SUNDIALS CVODE: everything of quadcopter.hpp plus integrate/cvode.hpp.
// Link the CMake target quadcopter::cvode, which adds SUNDIALS and defines QUADCOPTER_HAS_CVODE=1
// (so that simulate() offers Method::cvode_bdf and Method::cvode_adams in every translation unit).
#if !defined(QUADCOPTER_HAS_CVODE) || !QUADCOPTER_HAS_CVODE
#error "quadcopter/cvode.hpp: link the CMake target quadcopter::cvode (it defines QUADCOPTER_HAS_CVODE=1)"
#endif
#include "quadcopter.hpp"
#include "integrate/cvode.hpp"
