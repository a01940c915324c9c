#include "common.hpp"

namespace qcb {

void bind_integrate(py::module_& m) {
  m.def(
      "rk4_step",
      [](const Model& model, const py::object& x, const py::object& omega, double h) {
        return State(quadcopter::rk4_step(model, to_state(x), to_rotor_speeds(omega, model.params()),
                                          to_positive(h, "h")));
      },
      py::arg("model"), py::arg("x"), py::arg("omega"), py::arg("h"), R"doc(
One classical Runge-Kutta step of size ``h`` [s] with rotor speeds held constant.

Returns
-------
numpy.ndarray, shape (12,)
)doc");
  m.def(
      "euler_step",
      [](const Model& model, const py::object& x, const py::object& omega, double h) {
        return State(quadcopter::euler_step(model, to_state(x), to_rotor_speeds(omega, model.params()),
                                            to_positive(h, "h")));
      },
      py::arg("model"), py::arg("x"), py::arg("omega"), py::arg("h"),
      "One forward-Euler step of size ``h`` [s] with rotor speeds held constant.");
}

}  // namespace qcb
