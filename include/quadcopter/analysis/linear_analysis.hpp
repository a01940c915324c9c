#pragma once
// Linear analysis on Eigen: controllability, stability classification (Tang & Phelps section 2.3),
// and the continuous-time LQR via the algebraic Riccati equation
//   A^T P + P A - P B R^{-1} B^T P + Q = 0,   K = R^{-1} B^T P.
//
// Method: the Schur method (Laub 1979) on the Hamiltonian H = [A, -G; -Q, -A^T], G = B R^{-1} B^T,
// after a Hamiltonian-preserving scaling diag(I, s I) that evens its off-diagonal blocks. Eigen has no real-Schur reordering, so the *complex* Schur
// form is used, whose reordering is a sequence of 2x2 Givens swaps; the stable invariant subspace
// [U11; U21] gives P = U21 U11^{-1}. It is backward stable and, unlike the matrix-sign or
// eigenvector methods, does not break down on defective or clustered spectra. The result is then
// polished by Newton-Kleinman steps (each a Lyapunov solve, here via its Kronecker form, done for
// n <= 20), which restores full accuracy on ill-conditioned problems; the final relative residual is
// reported. Problems without a stabilising solution are refused with the reason.
#include <cmath>
#include <complex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace quadcopter {

// The public functions take any Eigen matrix or expression of doubles (MatrixBase) and call one
// implementation each, detail::*<double> on MatrixXd. Both are templates, not inline functions on
// MatrixXd: an inline function instantiates the SVD, Schur and eigensolver code it calls in every
// translation unit that includes this header, used or not (about 25 s of g++ time per unit); a
// template only where it is called, and the implementation once per unit whatever the argument types.

using MatrixXd = Eigen::MatrixXd;
using VectorXcd = Eigen::VectorXcd;

namespace detail {
inline void require(bool ok, const std::string& msg) {
  if (!ok) throw std::invalid_argument(msg);
}
inline std::string shape(const MatrixXd& M) {
  return "(" + std::to_string(M.rows()) + ", " + std::to_string(M.cols()) + ")";
}
/// Singular values of X (any shape), largest first: a Householder QR reduces X (or X^H, whichever is
/// tall) to its square R factor, which has the same singular values, then an unpreconditioned
/// Jacobi SVD. Eigen's default JacobiSVD does the same with a column-pivoting QR, but instantiating
/// its preconditioners for both shapes costs about 10 s of g++ time in every unit that calls it.
template <class Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> singular_values(
    const Eigen::Matrix<std::complex<Scalar>, Eigen::Dynamic, Eigen::Dynamic>& X) {
  using MatrixC = Eigen::Matrix<std::complex<Scalar>, Eigen::Dynamic, Eigen::Dynamic>;
  using Svd = Eigen::JacobiSVD<MatrixC, Eigen::NoQRPreconditioner>;
  if (X.rows() == X.cols()) return Svd(X).singularValues();
  const MatrixC T = X.rows() > X.cols() ? MatrixC(X) : MatrixC(X.adjoint());
  const Eigen::HouseholderQR<MatrixC> qr(T);
  const MatrixC R = qr.matrixQR().topRows(T.cols()).template triangularView<Eigen::Upper>();
  return Svd(R).singularValues();
}

template <class Scalar>
int numerical_rank(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& M, double rtol) {
  if (!(std::isfinite(rtol) && rtol > 0 && rtol < 1)) throw std::invalid_argument("matrix_rank: rtol must be in (0, 1)");
  if (M.size() == 0) return 0;
  const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> s = singular_values<Scalar>(M.template cast<std::complex<Scalar>>());
  if (!(s[0] > 0)) return 0;
  // Relative to the largest singular value, so that the rank does not depend on the units.
  const double tol = rtol * s[0] * static_cast<double>(std::max(M.rows(), M.cols()));
  int r = 0;
  for (int i = 0; i < s.size(); ++i) r += s[i] > tol;
  return r;
}}  // namespace detail

/// [B, AB, ..., A^{n-1} B] (n x n m).
template <class DA, class DB>
MatrixXd controllability_matrix(const Eigen::MatrixBase<DA>& A_in, const Eigen::MatrixBase<DB>& B_in) {
  const MatrixXd A = A_in, B = B_in;
  detail::require(A.rows() == A.cols(), "controllability_matrix: A must be square, got " + detail::shape(A));
  detail::require(B.rows() == A.rows(), "controllability_matrix: B must have " + std::to_string(A.rows()) +
                                            " rows, got " + detail::shape(B));
  const Eigen::Index n = A.rows(), m = B.cols();
  MatrixXd C(n, n * m);
  MatrixXd block = B;
  for (Eigen::Index i = 0; i < n; ++i) {
    C.middleCols(i * m, m) = block;
    block = A * block;
  }
  return C;
}

/// Numerical rank (SVD, relative tolerance rtol) — e.g. of the controllability matrix.
template <class Derived>
int matrix_rank(const Eigen::MatrixBase<Derived>& M, double rtol = 1e-10) {
  return detail::numerical_rank<double>(M, rtol);
}

enum class Stability { asymptotically_stable, marginally_stable, unstable };

inline const char* to_string(Stability s) noexcept {
  switch (s) {
    case Stability::asymptotically_stable: return "asymptotically stable";
    case Stability::marginally_stable: return "marginally stable";
    case Stability::unstable: return "unstable";
  }
  return "?";
}

/// One distinct eigenvalue: algebraic multiplicity and its index (the size of its largest Jordan
/// block, i.e. its multiplicity as a root of the minimal polynomial).
struct EigenvalueInfo {
  std::complex<double> value;
  int algebraic_multiplicity;
  int index;
};

struct StabilityReport {
  Stability classification;
  VectorXcd eigenvalues;                  ///< all n eigenvalues
  std::vector<EigenvalueInfo> distinct;   ///< clustered within `tol`
  Eigen::VectorXd minimal_polynomial;     ///< real coefficients, highest power first (monic)
};

/// Stability of x_dot = A x by the criterion of Tang & Phelps section 2.3 (Chen 1995): asymptotically
/// stable iff every eigenvalue has Re < 0; marginally stable iff every Re <= 0 and those with Re = 0
/// are simple roots of the minimal polynomial; unstable otherwise. An eigenvalue counts as on the
/// imaginary axis when |Re| <= tol ||A||. Eigenvalues closer than sqrt(tol) ||A|| are one cluster,
/// never across the axis. A cluster's index (its multiplicity in the minimal polynomial) is the
/// smallest k with rank (A - lambda I)^k = rank (A - lambda I)^{k+1}, each rank relative to the
/// largest singular value of that power, so that other small eigenvalues do not pass for zeros.
namespace detail {
template <class Scalar>
StabilityReport stability(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& A, double tol) {
  detail::require(A.rows() == A.cols() && A.rows() > 0, "stability: A must be square and non-empty, got " +
                                                            detail::shape(A));
  detail::require(A.allFinite(), "stability: A must be finite");
  detail::require(std::isfinite(tol) && tol > 0 && tol < 1, "stability: tol must be in (0, 1)");
  const Eigen::Index n = A.rows();
  const double scale = std::max(1.0, A.cwiseAbs().maxCoeff());
  StabilityReport rep;
  rep.eigenvalues = Eigen::ComplexEigenSolver<MatrixXd>(A, false).eigenvalues();
  auto on_axis = [&](std::complex<double> z) { return std::abs(z.real()) <= tol * scale; };
  const Eigen::MatrixXcd Ac = A.template cast<std::complex<double>>();
  auto relative_rank = [&](const Eigen::MatrixXcd& M) {
    const Eigen::VectorXd s = singular_values<double>(M);
    if (!(s[0] > 1e-300)) return 0;
    int r = 0;
    for (int q = 0; q < s.size(); ++q) r += s[q] > std::sqrt(tol) * s[0];
    return r;
  };
  std::vector<bool> used(n, false);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (used[i]) continue;
    const bool axis = on_axis(rep.eigenvalues[i]);
    std::complex<double> sum = 0;
    int count = 0;
    for (Eigen::Index j = i; j < n; ++j)
      if (!used[j] && on_axis(rep.eigenvalues[j]) == axis &&
          std::abs(rep.eigenvalues[j] - rep.eigenvalues[i]) <= std::sqrt(tol) * scale) {
        used[j] = true;
        sum += rep.eigenvalues[j];
        ++count;
      }
    std::complex<double> lambda = sum / static_cast<double>(count);
    if (axis) lambda.real(0.0);
    if (std::abs(lambda.imag()) <= tol * scale) lambda.imag(0.0);
    const Eigen::MatrixXcd N = Ac - lambda * Eigen::MatrixXcd::Identity(n, n);
    Eigen::MatrixXcd Nk = N;
    int k = 1, r_prev = relative_rank(Nk);
    while (k < count && r_prev > 0) {
      Nk = Nk * N;
      const int r = relative_rank(Nk);
      if (r == r_prev) break;
      r_prev = r;
      ++k;
    }
    rep.distinct.push_back({lambda, count, k});
  }
  // The classification reads the raw eigenvalues; only the index test needs the clusters.
  bool any_positive = false, all_negative = true, imaginary_axis_simple = true;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto z = rep.eigenvalues[i];
    if (!on_axis(z) && z.real() > 0) any_positive = true;
    if (on_axis(z) || z.real() > 0) all_negative = false;
  }
  for (const auto& e : rep.distinct)
    if (e.value.real() == 0.0 && e.index > 1) imaginary_axis_simple = false;
  rep.classification = all_negative ? Stability::asymptotically_stable
                       : (!any_positive && imaginary_axis_simple) ? Stability::marginally_stable
                                                                  : Stability::unstable;
  // Minimal polynomial: prod (s - lambda)^index, expanded (complex pairs give real coefficients).
  Eigen::VectorXcd poly = Eigen::VectorXcd::Ones(1);
  for (const auto& e : rep.distinct)
    for (int q = 0; q < e.index; ++q) {
      Eigen::VectorXcd next = Eigen::VectorXcd::Zero(poly.size() + 1);
      next.head(poly.size()) += poly;
      next.tail(poly.size()) -= e.value * poly;
      poly = next;
    }
  rep.minimal_polynomial = poly.real();
  return rep;
}
}  // namespace detail

template <class Derived>
StabilityReport stability(const Eigen::MatrixBase<Derived>& A, double tol = 1e-8) {
  return detail::stability<double>(A, tol);
}

struct LqrResult {
  MatrixXd K;                        ///< optimal gain, u = -K x
  MatrixXd P;                        ///< stabilising solution of the CARE (symmetric, PSD)
  VectorXcd closed_loop_eigenvalues; ///< eig(A - B K)
  double residual;                   ///< ||A^T P + P A - P G P + Q||_F / max(1, ||Q||_F)
  int newton_steps;                  ///< Newton-Kleinman polishing steps taken
};

namespace detail {

/// Reorders a complex Schur form T = U^* H U so that eigenvalues with Re < 0 come first.
template <class MatrixC>
void reorder_stable_first(MatrixC& T, MatrixC& U) {
  const Eigen::Index n = T.rows();
  // Bubble sort with adjacent Givens swaps: each swap exchanges T(k,k) and T(k+1,k+1).
  bool swapped = true;
  while (swapped) {
    swapped = false;
    for (Eigen::Index k = 0; k + 1 < n; ++k) {
      if (T(k, k).real() >= 0 && T(k + 1, k + 1).real() < 0) {
        const std::complex<double> t11 = T(k, k), t22 = T(k + 1, k + 1), t12 = T(k, k + 1);
        Eigen::JacobiRotation<std::complex<double>> G;
        G.makeGivens(t12, t22 - t11);
        T.applyOnTheLeft(k, k + 1, G.adjoint());
        T.applyOnTheRight(k, k + 1, G);
        U.applyOnTheRight(k, k + 1, G);
        T(k + 1, k) = 0;
        swapped = true;
      }
    }
  }
}

/// Solves A_c^T X + X A_c = -M by the Kronecker form (n^2 x n^2 LU).
template <class MatrixR>
MatrixXd lyapunov_kron(const MatrixR& Ac, const MatrixXd& M) {
  const Eigen::Index n = Ac.rows();
  MatrixXd L = MatrixXd::Zero(n * n, n * n);
  // vec(A^T X + X A) = (I kron A^T + A^T kron I) vec(X), column-major vec.
  for (Eigen::Index j = 0; j < n; ++j) L.block(j * n, j * n, n, n) += Ac.transpose();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) L.block(i * n, j * n, n, n).diagonal().array() += Ac(j, i);
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(M.data(), n * n);
  const Eigen::VectorXd v = L.partialPivLu().solve(rhs);
  MatrixXd X = Eigen::Map<const MatrixXd>(v.data(), n, n);
  return 0.5 * (X + X.transpose());
}

}  // namespace detail

/// Continuous-time LQR. Throws std::invalid_argument with the reason for: mismatched shapes,
/// non-finite entries, Q not symmetric positive semi-definite, R not symmetric positive definite,
/// and problems without a stabilising solution ((A, B) not stabilisable, or a mode on the imaginary
/// axis that Q does not see). Throws std::runtime_error if the computed closed loop is not stable.
namespace detail {
template <class Scalar>
LqrResult lqr(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& A,
              const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& B,
              const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& Q,
              const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& R) {
  using detail::require;
  using detail::shape;
  const Eigen::Index n = A.rows(), m = B.cols();
  require(n > 0 && A.cols() == n, "lqr: A must be square and non-empty, got " + shape(A));
  require(B.rows() == n && m > 0, "lqr: B must have shape (" + std::to_string(n) + ", m), got " + shape(B));
  require(Q.rows() == n && Q.cols() == n, "lqr: Q must have shape (" + std::to_string(n) + ", " +
                                              std::to_string(n) + "), got " + shape(Q));
  require(R.rows() == m && R.cols() == m, "lqr: R must have shape (" + std::to_string(m) + ", " +
                                              std::to_string(m) + "), got " + shape(R));
  require(A.allFinite() && B.allFinite() && Q.allFinite() && R.allFinite(), "lqr: A, B, Q and R must be finite");
  const double qs = std::max(1.0, Q.cwiseAbs().maxCoeff()), rs = std::max(1e-300, R.cwiseAbs().maxCoeff());
  require((Q - Q.transpose()).cwiseAbs().maxCoeff() <= 1e-10 * qs, "lqr: Q must be symmetric");
  require((R - R.transpose()).cwiseAbs().maxCoeff() <= 1e-10 * rs, "lqr: R must be symmetric");
  {
    // The general eigensolver (already needed for A) on the symmetric Q: real eigenvalues to rounding.
    const double q_min = Eigen::ComplexEigenSolver<MatrixXd>(Q, false).eigenvalues().real().minCoeff();
    require(q_min >= -1e-10 * qs, "lqr: Q must be positive semi-definite (smallest eigenvalue " + std::to_string(q_min) + ")");
  }
  const Eigen::LLT<MatrixXd> Rllt(R);
  require(Rllt.info() == Eigen::Success &&
              Eigen::ComplexEigenSolver<MatrixXd>(R, false).eigenvalues().real().minCoeff() > 0,
          "lqr: R must be positive definite");

  // PBH tests on the modes that matter, for a clear reason when there is no stabilising solution:
  // a mode lambda with Re >= 0 is unstabilisable if some left eigenvector w has w^H B = 0, and
  // undetectable if some right eigenvector v has Q v = 0. Eigenvectors span the null space of
  // A - lambda I (SVD); the tests are relative to |B| and |Q| so that badly scaled weights pass.
  const double scale = std::max({1.0, A.cwiseAbs().maxCoeff()});
  const Eigen::VectorXcd lam = Eigen::ComplexEigenSolver<MatrixXd>(A, false).eigenvalues();
  const Eigen::MatrixXcd Ac = A.template cast<std::complex<double>>();
  auto null_space = [&](const Eigen::MatrixXcd& M) {
    Eigen::JacobiSVD<Eigen::MatrixXcd, Eigen::NoQRPreconditioner> svd(M, Eigen::ComputeFullV);  // M is square
    const auto& sv = svd.singularValues();
    Eigen::Index k = 0;
    for (Eigen::Index q = 0; q < sv.size(); ++q) k += sv[q] <= 1e-9 * scale;
    return Eigen::MatrixXcd(svd.matrixV().rightCols(k));
  };
  auto smallest_singular = [](const Eigen::MatrixXcd& X) {
    return X.cols() > X.rows() ? 0.0 : detail::singular_values<double>(X).minCoeff();
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    if (lam[i].real() < -1e-9 * scale) continue;
    const Eigen::MatrixXcd M = Ac - lam[i] * Eigen::MatrixXcd::Identity(n, n);
    std::ostringstream os;
    os << lam[i];
    const Eigen::MatrixXcd left = null_space(M.adjoint()), right = null_space(M);
    if (left.cols() > 0)
      require(smallest_singular((left.adjoint() * B.template cast<std::complex<double>>()).adjoint()) > 1e-13 * B.norm(),
              "lqr: (A, B) is not stabilisable: the mode at eigenvalue " + os.str() +
                  " is not strictly stable and not controllable");
    // Only an unobservable mode *on* the imaginary axis rules out a stabilising solution; one with
    // Re > 0 that Q does not see is still stabilised (the solution is then not the maximal one).
    if (right.cols() > 0 && std::abs(lam[i].real()) <= 1e-9 * scale)
      require(smallest_singular(Q.template cast<std::complex<double>>() * right) > 1e-13 * Q.norm(),
              "lqr: the mode at eigenvalue " + os.str() +
                  " is on the imaginary axis and not seen by Q (unobservable), so no stabilising solution exists");
  }

  const MatrixXd Rinv = Rllt.solve(MatrixXd::Identity(m, m));
  const MatrixXd G = B * Rinv * B.transpose();
  MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  // Similarity by diag(I, s I) keeps H Hamiltonian: [A, -G/s; -s Q, -A^T], whose stable subspace
  // is [I; s P]. s = sqrt(|G| / |Q|) evens the off-diagonal blocks.
  const double gn = G.norm(), qn = Q.norm();
  const double s = (gn > 0 && qn > 0) ? std::sqrt(gn / qn) : 1.0;
  MatrixXd Hs = H;
  Hs.topRightCorner(n, n) /= s;
  Hs.bottomLeftCorner(n, n) *= s;
  Eigen::ComplexSchur<MatrixXd> schur(Hs);
  require(schur.info() == Eigen::Success, "lqr: the Schur decomposition of the Hamiltonian did not converge");
  Eigen::MatrixXcd T = schur.matrixT(), U = schur.matrixU();
  for (Eigen::Index i = 0; i < 2 * n; ++i)
    require(std::abs(T(i, i).real()) > 1e-12 * std::max(1.0, Hs.norm()),
            "lqr: the Hamiltonian has eigenvalues on the imaginary axis: no stabilising solution");
  detail::reorder_stable_first(T, U);
  for (Eigen::Index i = 0; i < 2 * n; ++i)
    require((T(i, i).real() < 0) == (i < n), "lqr: the Hamiltonian does not split into n stable and n unstable "
                                             "eigenvalues: no stabilising solution");
  const Eigen::MatrixXcd U11 = U.topLeftCorner(n, n), U21 = U.bottomLeftCorner(n, n);
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(U11.transpose());
  const double rcond = lu.rcond();
  require(rcond > 1e-14, "lqr: the stable invariant subspace is not a graph (U11 singular): no stabilising solution");
  // s P = U21 U11^{-1}.
  const Eigen::MatrixXcd Pc = lu.solve(U21.transpose()).transpose() / s;
  if (!(Pc.imag().norm() <= 1e-8 * std::max(1e-300, Pc.real().norm())))
    throw std::runtime_error("lqr: the Riccati solution came out complex; the problem is too ill-conditioned");
  MatrixXd P = Pc.real();
  P = 0.5 * (P + P.transpose());

  auto residual = [&](const MatrixXd& X) {
    return A.transpose() * X + X * A - X * G * X + Q;
  };
  LqrResult out;
  out.newton_steps = 0;
  double res = residual(P).norm();
  // Newton-Kleinman polishing while it helps; each step is an n^2 x n^2 LU, so only for small n.
  auto converged = [&](const MatrixXd& X, double r) {
    return r <= 1e-14 * ((A.transpose() * X).norm() + (X * G * X).norm() + Q.norm());
  };
  if (n <= 20) {
    for (int it = 0; it < 8 && !converged(P, res); ++it) {
      const MatrixXd Acl = A - G * P;
      const MatrixXd dP = detail::lyapunov_kron(Acl, residual(P));
      const MatrixXd Pn = P + dP;
      const double rn = residual(Pn).norm();
      if (!(rn < res)) break;
      P = 0.5 * (Pn + Pn.transpose());
      res = rn;
      ++out.newton_steps;
    }
  }
  out.P = P;
  out.K = Rinv * B.transpose() * P;
  // Extreme weights (e.g. R near DBL_MAX with Q near 0) can overflow P while the closed loop still
  // looks stable (A - B K with K = inf): a result that is not finite is no design.
  if (!out.P.allFinite() || !out.K.allFinite())
    throw std::runtime_error("lqr: the Riccati solution is not finite; the problem is too ill-conditioned");
  out.closed_loop_eigenvalues = Eigen::ComplexEigenSolver<MatrixXd>(A - B * out.K, false).eigenvalues();
  out.residual = res / std::max(1.0, Q.norm());
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(out.closed_loop_eigenvalues[i].real() < 0))
      throw std::runtime_error("lqr: the computed closed loop is not stable; the problem is too ill-conditioned");
  return out;
}
}  // namespace detail

template <class DA, class DB, class DQ, class DR>
LqrResult lqr(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B, const Eigen::MatrixBase<DQ>& Q,
              const Eigen::MatrixBase<DR>& R) {
  return detail::lqr<double>(A, B, Q, R);
}

}  // namespace quadcopter
