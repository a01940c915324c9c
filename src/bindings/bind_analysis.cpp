// The linear analysis (analysis/lqr.hpp, analysis/linear.hpp): controllability, rank, stability,
// the LQR and the exact linear response. The only source that compiles lqr(): analysis_once.hpp.
#define QCB_ANALYSIS_DEFINE
#include "analysis_once.hpp"

#include <quadcopter/analysis/linear.hpp>
#include <quadcopter/models/tang_phelps.hpp>

#include "common.hpp"

namespace qcb {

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
}

}  // namespace qcb
