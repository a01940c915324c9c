#pragma once
// Umbrella header: everything that needs only Eigen.
#include "version.hpp"
#include "scalar.hpp"
#include "params.hpp"
#include "state.hpp"
#include "rotation.hpp"
#include "rotors.hpp"
#include "models/newton_euler.hpp"
#include "integrate/fixed_step.hpp"
#include "sim/schedule.hpp"
#include "sim/simulate.hpp"
#include "sim/scenarios.hpp"
#include "analysis/linearize.hpp"
