#pragma once
// Exact response of a linear state-feedback loop x_dot = (A - B K) x, u = -K x, on a uniform time
// grid: x_{k+1} = Phi x_k with Phi = exp((A - B K) dt) from Eigen's matrix exponential (scaling
// and squaring with Pade approximants), so the samples carry no integration error (Tang & Phelps
// integrate the same loop with ode45).
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

namespace quadcopter {

struct LinearResponse {
  Eigen::VectorXd t;  ///< (n_samples)
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> x;  ///< (n_samples, n)
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> u;  ///< (n_samples, m), u = -K x
};

/// Any Eigen matrices of doubles; one implementation, detail::linear_response<double>, a template
/// (like analysis/linear_analysis.hpp) so that the matrix exponential is compiled only where it is used.
namespace detail {
template <class Scalar>
LinearResponse linear_response(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& A,
                               const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& B,
                               const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& K,
                               const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& x0, double t_final, int n_samples) {
  const Eigen::Index n = A.rows(), m = B.cols();
  auto fail = [](const std::string& s) { throw std::invalid_argument("linear_response: " + s); };
  if (A.cols() != n || n == 0) fail("A must be square and non-empty");
  if (B.rows() != n) fail("B must have as many rows as A");
  if (K.rows() != m || K.cols() != n) {
    std::ostringstream os;
    os << "K must have shape (" << m << ", " << n << "), got (" << K.rows() << ", " << K.cols() << ")";
    fail(os.str());
  }
  if (x0.size() != n) fail("x0 must have length " + std::to_string(n));
  if (!(A.allFinite() && B.allFinite() && K.allFinite() && x0.allFinite())) fail("inputs must be finite");
  if (!(std::isfinite(t_final) && t_final > 0)) fail("t_final must be finite and > 0");
  if (n_samples < 2) fail("n_samples must be >= 2");
  const double dt = t_final / (n_samples - 1);
  const Eigen::MatrixXd Phi = ((A - B * K) * dt).exp();
  LinearResponse r;
  r.t = Eigen::VectorXd::LinSpaced(n_samples, 0.0, t_final);
  r.x.resize(n_samples, n);
  r.u.resize(n_samples, m);
  Eigen::VectorXd x = x0;
  for (int k = 0; k < n_samples; ++k) {
    r.x.row(k) = x.transpose();
    r.u.row(k) = -(K * x).transpose();
    x = Phi * x;
  }
  return r;
}
}  // namespace detail

template <class DA, class DB, class DK, class DX>
LinearResponse linear_response(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B,
                               const Eigen::MatrixBase<DK>& K, const Eigen::MatrixBase<DX>& x0, double t_final,
                               int n_samples) {
  return detail::linear_response<double>(A, B, K, x0, t_final, n_samples);
}

}  // namespace quadcopter
