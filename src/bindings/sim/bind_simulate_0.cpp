// _simulate for part 0 of the bound model types, and simulate() of the 12- and 13-state groups
// (bind_simulate.hpp).
#include "sim/bind_simulate.hpp"

namespace qcb {

namespace detail {
QCB_SIMULATE_DEFINE(12, false)
QCB_SIMULATE_DEFINE(13, false)
}  // namespace detail

template <>
void bind_simulate_part<0>(py::module_& m) {
  def_simulate_part<0>(m);
}

}  // namespace qcb
