#pragma once
// Deprecated path, kept for one release: include <quadcopter/control/trajectory_tracking.hpp>, which holds
// the trajectory controllers (sim/trajectory.hpp is a run's samples).
#pragma message("<quadcopter/control/trajectory.hpp> is deprecated: include <quadcopter/control/trajectory_tracking.hpp>")
#include "trajectory_tracking.hpp"
