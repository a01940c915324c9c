#pragma once
// Deprecated path, kept for one release: include <quadcopter/analysis/linear_analysis.hpp>, which holds
// controllability, stability and the LQR design (control/lqr.hpp is the LqrController).
#pragma message("<quadcopter/analysis/lqr.hpp> is deprecated: include <quadcopter/analysis/linear_analysis.hpp>")
#include "linear_analysis.hpp"
