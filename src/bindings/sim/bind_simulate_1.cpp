// _simulate for part 1 of the bound model types (bind_simulate.hpp).
#include "sim/bind_simulate.hpp"

namespace qcb {

template <>
void bind_simulate_part<1>(py::module_& m) {
  def_simulate_part<1>(m);
}

}  // namespace qcb
