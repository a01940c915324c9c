// The one definition of the simulations scenarios_extern.hpp declares extern, for quadcopter_tests.
#define QCT_SCENARIOS_DEFINE
#include "scenarios_extern.hpp"
