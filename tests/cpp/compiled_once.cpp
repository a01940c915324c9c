// The one definition of the first group of templates compiled_once.hpp declares extern (what test_batch.cpp
// runs), for quadcopter_tests; compiled_once_more.cpp defines the second.
#define QCT_COMPILED_ONCE_DEFINE 1
#include "compiled_once.hpp"
