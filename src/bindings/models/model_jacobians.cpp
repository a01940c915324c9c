// linearize() and the derivative (model_rhs) of every bound model (bound_models.hpp), compiled here
// once: the explicit instantiation definitions the other sources' extern declarations refer to.
#define QCB_JACOBIANS_DEFINE
#include "bound_models.hpp"
