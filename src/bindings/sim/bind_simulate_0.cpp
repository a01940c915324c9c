// _simulate for part 0 of the bound model types (bind_simulate.hpp).
#include "sim/bind_simulate.hpp"

namespace qcb {

template <>
void bind_simulate_part<0>(py::module_& m) {
  def_simulate_part<0>(m);
}

}  // namespace qcb
