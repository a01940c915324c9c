#include <quadcopter/analysis/linear.hpp>
#include <quadcopter/analysis/lqr.hpp>
#include <quadcopter/control/lqr.hpp>

#include "bind_model.hpp"
#include "bound_models.hpp"

namespace qcb {
namespace {

using Eigen::MatrixXd;

/// A 2-D float array as an Eigen matrix, with the argument's name in every error.
MatrixXd to_matrix(const py::handle& obj, const char* name) {
  const DoubleArray a = as_double_array(obj, name);
  if (a.ndim() != 2) throw py::value_error(std::string(name) + " must be a 2-D array, got shape " + shape_of(a));
  require_finite(a.data(), a.size(), name);
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(a.data(), a.shape(0),
                                                                                                  a.shape(1));
}

template <class Model>
void def_lqr_controller(py::module_& m, const char* name) {
  using C = quadcopter::LqrController<Model>;
  py::class_<C, quadcopter::Controller>(m, name, R"doc(
LQR state feedback around hover: ``omega = omega_h - K (x - x_ref)`` (or the same on ``omega**2``),
yaw error wrapped to (-pi, pi], commands clipped to [0, omega_max]. Callable as ``ctrl(t, x)``, so it
plugs straight into ``simulate``. Build one with ``design_hover_lqr``.
)doc")
      .def("__call__", [](const C& c, double t, const py::object& x) { return Input(c(t, to_state<Model>(x))); },
           py::arg("t"), py::arg("x"))
      .def_property_readonly("K", [](const C& c) { return Eigen::MatrixXd(c.gain()); }, "Gain (4, 12).")
      .def_property_readonly("x_ref", [](const C& c) { return typename Model::State(c.reference_state()); })
      .def_property_readonly("omega_ref", [](const C& c) { return Input(c.reference_input()); })
      .def_property_readonly("squared_inputs", [](const C& c) {
        return c.input_kind() == quadcopter::InputKind::squared_rotor_speeds;
      });
  m.def(
      "design_hover_lqr",
      [](const Model& model, const py::object& Q, const py::object& R, bool squared_inputs, const py::object& position,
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

void bind_analysis(py::module_& m) {
  m.def(
      "controllability_matrix",
      [](const py::object& A, const py::object& B) {
        return quadcopter::controllability_matrix(to_matrix(A, "A"), to_matrix(B, "B"));
      },
      py::arg("A"), py::arg("B"), "[B, AB, ..., A^(n-1) B], shape (n, n m).");
  m.def(
      "matrix_rank", [](const py::object& M, double rtol) { return quadcopter::matrix_rank(to_matrix(M, "M"), rtol); },
      py::arg("M"), py::arg("rtol") = 1e-10, "Numerical rank by SVD (relative tolerance rtol).");
  m.def(
      "stability",
      [](const py::object& A, double tol) {
        const auto rep = quadcopter::stability(to_matrix(A, "A"), tol);
        py::list distinct;
        for (const auto& e : rep.distinct)
          distinct.append(py::dict(py::arg("value") = e.value, py::arg("algebraic_multiplicity") = e.algebraic_multiplicity,
                                   py::arg("index") = e.index));
        return py::dict(py::arg("classification") = std::string(quadcopter::to_string(rep.classification)),
                        py::arg("eigenvalues") = rep.eigenvalues, py::arg("distinct") = distinct,
                        py::arg("minimal_polynomial") = rep.minimal_polynomial);
      },
      py::arg("A"), py::arg("tol") = 1e-8, R"doc(
Stability of ``x_dot = A x`` (Tang & Phelps section 2.3).

Returns
-------
dict
    ``classification`` ("asymptotically stable", "marginally stable" or "unstable"),
    ``eigenvalues`` (n,), ``distinct`` (value, algebraic multiplicity, index in the minimal
    polynomial), ``minimal_polynomial`` (coefficients, highest power first).
)doc");
  m.def(
      "lqr",
      [](const py::object& A, const py::object& B, const py::object& Q, const py::object& R) {
        const auto res = quadcopter::lqr(to_matrix(A, "A"), to_matrix(B, "B"), to_matrix(Q, "Q"), to_matrix(R, "R"));
        return py::make_tuple(res.K, res.P, res.closed_loop_eigenvalues);
      },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), R"doc(
Continuous-time LQR: minimises the integral of x^T Q x + u^T R u subject to x_dot = A x + B u.

Solves A^T P + P A - P B R^-1 B^T P + Q = 0 by the Schur method on the (scaled) Hamiltonian with
Newton-Kleinman refinement (for n <= 20).

Returns
-------
K : numpy.ndarray, shape (m, n)
    Optimal gain, u = -K x.
P : numpy.ndarray, shape (n, n)
    Stabilising Riccati solution.
closed_loop_eigenvalues : numpy.ndarray, shape (n,), complex
    eig(A - B K).

Raises
------
ValueError
    Mismatched shapes, non-finite entries, Q not symmetric positive semi-definite, R not
    positive definite, or no stabilising solution ((A, B) not stabilisable, or a mode on the
    imaginary axis that Q does not see).
RuntimeError
    If the problem is too ill-conditioned for the computed closed loop to come out stable.
)doc");
  m.def(
      "tang_phelps_printed_linearization",
      [](bool appendix) {
        const auto p = quadcopter::tang_phelps_printed_linearization(appendix);
        return py::make_tuple(Eigen::MatrixXd(p.A), Eigen::MatrixXd(p.B), State(p.x0));
      },
      py::arg("appendix") = true,
      "Tang & Phelps' printed A (12, 12), B (12, 4) (inputs Omega^2) and initial state X0 (Appendix A).");

  m.def(
      "linear_response",
      [](const py::object& A, const py::object& B, const py::object& K, const py::object& x0, double t_final,
         int n_samples) {
        const Eigen::MatrixXd x0m = to_matrix(py::module_::import("numpy").attr("atleast_2d")(x0), "x0");
        if (x0m.rows() != 1) throw py::value_error("x0 must be a vector");
        auto r = quadcopter::linear_response(to_matrix(A, "A"), to_matrix(B, "B"), to_matrix(K, "K"),
                                             Eigen::VectorXd(x0m.row(0).transpose()), t_final, n_samples);
        return py::make_tuple(to_numpy(std::move(r.t)), to_numpy(std::move(r.x)), to_numpy(std::move(r.u)));
      },
      py::arg("A"), py::arg("B"), py::arg("K"), py::arg("x0"), py::arg("t_final"), py::arg("n_samples"), R"doc(
Exact response of x_dot = (A - B K) x from x0 on ``n_samples`` evenly spaced times over [0, t_final]
(matrix exponential, no integration error).

Returns
-------
t : (n_samples,)
x : (n_samples, n)
u : (n_samples, m), u = -K x
)doc");

  for_each_model([&](auto bound) {
    using B = decltype(bound);
    if constexpr (B::kLqrClass != nullptr) def_lqr_controller<typename B::Model>(m, B::kLqrClass);
  });
}

}  // namespace qcb
