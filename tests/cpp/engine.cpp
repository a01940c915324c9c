// The one definition of the templates engine.hpp declares extern, for quadcopter_tests.
#define QCT_ENGINE_DEFINE
#include "engine.hpp"
