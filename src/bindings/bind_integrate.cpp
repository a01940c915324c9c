#include "bind_model.hpp"

namespace qcb {

void bind_integrate(py::module_& m) { def_model_functions<Model>(m); }

}  // namespace qcb
