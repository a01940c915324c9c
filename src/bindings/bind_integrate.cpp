#include "bind_model.hpp"

namespace qcb {

void bind_integrate(py::module_& m) {
  def_model_functions<Model>(m);
  def_model_functions<quadcopter::EulerLagrange<double>>(m);
  def_model_functions<quadcopter::TangPhelps<double>>(m);
}

}  // namespace qcb
