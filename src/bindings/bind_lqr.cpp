// LqrController<Model> and design_hover_lqr for every bound model type with an LQR class
// (bound_models.hpp): the exact linearisation at hover (AutoDiff) and the controller.
#include "analysis_once.hpp"

#include <quadcopter/control/lqr.hpp>

#include "bind_model.hpp"
#include "bound_models.hpp"

namespace qcb {
namespace {

template <class Model>
void def_lqr_controller(py::module_& m, const char* name) {
  using C = quadcopter::LqrController<Model>;
  py::class_<C, quadcopter::Controller>(m, name, py::is_final(), R"doc(
LQR state feedback around hover: ``omega = omega_h - K (x - x_ref)`` (or the same on ``omega**2``),
yaw error wrapped to (-pi, pi], commands clipped to [0, omega_max]. Callable as ``ctrl(t, x)``, so it
plugs straight into ``simulate``. Build one with ``design_hover_lqr``.
)doc")
      .def("__call__", [](const C& c, double t, const ArrayLike& x) { return Input(c(t, to_state<Model>(x))); },
           py::arg("t"), py::arg("x"))
      .def_property_readonly("K", [](const C& c) { return Eigen::MatrixXd(c.gain()); }, "Gain (4, 12).")
      .def_property_readonly("x_ref", [](const C& c) { return typename Model::State(c.reference_state()); })
      .def_property_readonly("omega_ref", [](const C& c) { return Input(c.reference_input()); })
      .def_property_readonly("squared_inputs", [](const C& c) {
        return c.input_kind() == quadcopter::InputKind::squared_rotor_speeds;
      });
  m.def(
      "design_hover_lqr",
      [](const Model& model, const ArrayLike& Q, const ArrayLike& R, bool squared_inputs, const ArrayLike& position,
         double psi) {
        quadcopter::LqrResult design;
        auto c = quadcopter::design_hover_lqr(model, to_matrix(Q, "Q"), to_matrix(R, "R"),
                                              squared_inputs ? quadcopter::InputKind::squared_rotor_speeds
                                                             : quadcopter::InputKind::rotor_speeds,
                                              to_vector<3>(position, "position"), to_finite(psi, "psi"), &design);
        return py::make_tuple(c, design.P, design.closed_loop_eigenvalues);
      },
      py::arg("model"), py::arg("Q"), py::arg("R"), py::arg("squared_inputs") = false,
      py::arg("position") = py::make_tuple(0.0, 0.0, 0.0), py::arg("psi") = 0.0, R"doc(
Design an LQR on the exact linearisation of ``model`` at hover (position, yaw psi).

Returns
-------
controller : LqrController
    Callable ``controller(t, x) -> omega``.
P : numpy.ndarray, shape (12, 12)
    Riccati solution.
closed_loop_eigenvalues : numpy.ndarray, shape (12,), complex
)doc");
}

}  // namespace

void bind_lqr(py::module_& m) {
  for_each_model([&](auto bound) {
    using B = decltype(bound);
    if constexpr (B::kLqrClass != nullptr) def_lqr_controller<typename B::Model>(m, B::kLqrClass);
  });
}

}  // namespace qcb
