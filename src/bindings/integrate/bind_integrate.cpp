#include "models/bind_model.hpp"
#include "bound_models.hpp"

namespace qcb {

void bind_integrate(py::module_& m) {
  for_each_model([&](auto bound) {
    using B = decltype(bound);
    if constexpr (B::kSteps) def_model_functions<typename B::Model>(m);
  });
}

}  // namespace qcb
