// The one definition of the Eigen decompositions declared extern in eigen_decompositions.hpp.
#define QCB_EIGEN_DECOMPOSITIONS_DEFINE
#include "eigen_decompositions.hpp"
