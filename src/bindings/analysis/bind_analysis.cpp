// The linear analysis (analysis/linear_analysis.hpp, analysis/linear_response.hpp): controllability, rank, stability,
// the LQR and the exact linear response. The only source that compiles lqr(): analysis_once.hpp.
#define QCB_ANALYSIS_DEFINE
#include "analysis/analysis_once.hpp"

#include <quadcopter/analysis/linear_response.hpp>
#include <quadcopter/models/tang_phelps.hpp>

#include <pybind11/complex.h>

#include <cmath>
#include <sstream>
#include <string>

#include "common.hpp"

namespace qcb {

void bind_analysis(py::module_& m) {
  m.def(
      "controllability_matrix",
      [](const ArrayLike& A, const ArrayLike& B) {
        return quadcopter::controllability_matrix(to_matrix(A, "A"), to_matrix(B, "B"));
      },
      py::arg("A"), py::arg("B"), "[B, AB, ..., A^(n-1) B], shape (n, n m).");
  m.def(
      "matrix_rank", [](const ArrayLike& M, double rtol) { return quadcopter::matrix_rank(to_matrix(M, "M"), rtol); },
      py::arg("M"), py::arg("rtol") = 1e-10, "Numerical rank by SVD (relative tolerance rtol).");
  using quadcopter::EigenvalueInfo;
  using quadcopter::StabilityReport;
  py::class_<EigenvalueInfo>(m, "EigenvalueInfo", "One distinct eigenvalue (a cluster within tol) of a StabilityReport.")
      .def_readonly("value", &EigenvalueInfo::value, "The eigenvalue (complex).")
      .def_readonly("algebraic_multiplicity", &EigenvalueInfo::algebraic_multiplicity,
                    "How many of the n eigenvalues it stands for.")
      .def_readonly("index", &EigenvalueInfo::index,
                    "Its multiplicity as a root of the minimal polynomial (the size of its largest Jordan block).")
      .def("__repr__", [](const EigenvalueInfo& e) {
        std::ostringstream os;
        os << "EigenvalueInfo(value=" << e.value.real() << (e.value.imag() < 0 ? "-" : "+") << std::abs(e.value.imag())
           << "j, algebraic_multiplicity=" << e.algebraic_multiplicity << ", index=" << e.index << ")";
        return os.str();
      });
  py::class_<StabilityReport>(m, "StabilityReport", "The result of ``stability(A)``: read-only.")
      .def_property_readonly(
          "classification", [](const StabilityReport& r) { return std::string(quadcopter::to_string(r.classification)); },
          "\"asymptotically stable\", \"marginally stable\" or \"unstable\".")
      .def_property_readonly(
          "eigenvalues", [](const StabilityReport& r) { return Eigen::VectorXcd(r.eigenvalues); }, "All n eigenvalues (n,), complex.")
      .def_property_readonly(
          "distinct", [](const StabilityReport& r) { return py::tuple(py::cast(r.distinct)); },
          "The distinct eigenvalues, a tuple of EigenvalueInfo.")
      .def_property_readonly(
          "minimal_polynomial", [](const StabilityReport& r) { return Eigen::VectorXd(r.minimal_polynomial); },
          "Coefficients of the minimal polynomial, highest power first (monic, real).")
      .def("__repr__", [](const StabilityReport& r) {
        return "StabilityReport(classification='" + std::string(quadcopter::to_string(r.classification)) + "', n=" +
               std::to_string(r.eigenvalues.size()) + ", distinct=" + std::to_string(r.distinct.size()) + ")";
      });
  m.def(
      "stability", [](const ArrayLike& A, double tol) { return quadcopter::stability(to_matrix(A, "A"), tol); },
      py::arg("A"), py::arg("tol") = 1e-8, R"doc(
Stability of ``x_dot = A x`` (Tang & Phelps section 2.3).

Asymptotically stable iff every eigenvalue has Re < 0; marginally stable iff every Re <= 0 and those
on the imaginary axis are simple roots of the minimal polynomial; unstable otherwise.

Returns
-------
StabilityReport
    ``classification``, ``eigenvalues`` (n,), ``distinct`` (EigenvalueInfo: value, algebraic
    multiplicity, index in the minimal polynomial), ``minimal_polynomial`` (highest power first).
)doc");
  m.def(
      "lqr",
      [](const ArrayLike& A, const ArrayLike& B, const ArrayLike& Q, const ArrayLike& R) {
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
      [](const ArrayLike& A, const ArrayLike& B, const ArrayLike& K, const ArrayLike& x0, double t_final,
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
}

}  // namespace qcb
