#pragma once
// Deprecated path, kept for one release: include <quadcopter/analysis/linear_response.hpp>, which holds
// linear_response (models/linear.hpp is the LinearModel).
#pragma message("<quadcopter/analysis/linear.hpp> is deprecated: include <quadcopter/analysis/linear_response.hpp>")
#include "linear_response.hpp"
