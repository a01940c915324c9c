// The one definition of the templates compiled_once.hpp declares extern, for quadcopter_tests.
#define QCT_COMPILED_ONCE_DEFINE
#include "compiled_once.hpp"
