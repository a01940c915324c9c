// _simulate for part 1 of the bound model types, and simulate() of the motored groups, 16 and 17
// states (bind_simulate.hpp).
#include "sim/bind_simulate.hpp"

namespace qcb {

namespace detail {
QCB_SIMULATE_DEFINE(16, true)
QCB_SIMULATE_DEFINE(17, true)
}  // namespace detail

template <>
void bind_simulate_part<1>(py::module_& m) {
  def_simulate_part<1>(m);
}

}  // namespace qcb
