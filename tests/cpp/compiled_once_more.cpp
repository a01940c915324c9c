// The one definition of the second group of templates compiled_once.hpp declares extern (the scenario
// registry's runs and the tests' open-loop runs), for quadcopter_tests.
#define QCT_COMPILED_ONCE_DEFINE 2
#include "compiled_once.hpp"
