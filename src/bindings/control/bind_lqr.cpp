// LqrController<Model> and design_hover_lqr for every bound model type with an LQR class
// (bound_models.hpp): the exact linearisation at hover (AutoDiff) and the controller.
#include "analysis/analysis_once.hpp"

#include <quadcopter/control/lqr.hpp>

#include "models/bind_model.hpp"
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
      .def(py::init([](const ArrayLike& K, const ArrayLike& x_ref, const ArrayLike& omega_ref, bool squared_inputs,
                       double omega_max) {
             if (!(omega_max > 0.0)) throw py::value_error("omega_max must be > 0 (inf: no upper clip)");
             const Input w = to_vector<4>(omega_ref, "omega_ref");
             for (int i = 0; i < 4; ++i)
               if (!(w[i] >= 0.0 && w[i] <= omega_max))
                 throw py::value_error("omega_ref must be within [0, omega_max]");
             return C(to_vector_matrix<4, 12>(K, "K"), to_state<Model>(x_ref, "x_ref"), w,
                      squared_inputs ? quadcopter::InputKind::squared_rotor_speeds : quadcopter::InputKind::rotor_speeds,
                      omega_max);
           }),
           py::arg("K"), py::arg("x_ref"), py::arg("omega_ref"), py::arg("squared_inputs") = false,
           py::arg("omega_max") = std::numeric_limits<double>::infinity(),
           "The law from its pieces: gain K (4, 12), reference state and rotor speeds, the input kind and the "
           "upper clip (``design_hover_lqr`` designs K on a model).")
      .def("__call__", [](const C& c, double t, const ArrayLike& x) { return Input(c(t, to_state<Model>(x))); },
           py::arg("t"), py::arg("x"))
      .def_property_readonly("K", [](const C& c) { return Eigen::MatrixXd(c.gain()); }, "Gain (4, 12).")
      .def_property_readonly("x_ref", [](const C& c) { return typename Model::State(c.reference_state()); })
      .def_property_readonly("omega_ref", [](const C& c) { return Input(c.reference_input()); })
      .def_property_readonly("squared_inputs", [](const C& c) {
        return c.input_kind() == quadcopter::InputKind::squared_rotor_speeds;
      })
      .def_property_readonly("omega_max", &C::omega_max, "Upper clip of every rotor command [rad/s].")
      .def(py::pickle(
          [](const C& c) {
            return py::make_tuple(Eigen::MatrixXd(c.gain()), typename Model::State(c.reference_state()),
                                  Input(c.reference_input()), c.input_kind() == quadcopter::InputKind::squared_rotor_speeds,
                                  c.omega_max());
          },
          [](const py::tuple& t) {
            if (t.size() != 5) throw py::value_error("LQR controller: bad pickle state (expected 5 items)");
            return C(to_vector_matrix<4, 12>(py::object(t[0]), "K"), to_state<Model>(py::object(t[1]), "x_ref"),
                     to_vector<4>(py::object(t[2]), "omega_ref"),
                     t[3].cast<bool>() ? quadcopter::InputKind::squared_rotor_speeds : quadcopter::InputKind::rotor_speeds,
                     t[4].cast<double>());
          }));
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
