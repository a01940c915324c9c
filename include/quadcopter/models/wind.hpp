#pragma once
// Deprecated path, kept for one release: include <quadcopter/models/wind_field.hpp>, which holds
// WindField and NewtonEulerInWindField (the force field of Luukkonen's checkpoint flight; disturbance/wind.hpp is the wind velocity).
#pragma message("<quadcopter/models/wind.hpp> is deprecated: include <quadcopter/models/wind_field.hpp>")
#include "wind_field.hpp"
