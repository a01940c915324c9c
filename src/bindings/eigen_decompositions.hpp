#pragma once
// The Eigen decompositions of analysis/lqr.hpp (lqr, stability, matrix_rank), compiled once, in
// eigen_decompositions.cpp. Its inline functions instantiate them in every translation unit that
// includes the header, used or not; declared extern here, the sources that include lqr.hpp,
// analysis/linear.hpp or the scenarios skip that work. Include this before those headers.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#ifndef QCB_EIGEN_DECOMPOSITIONS_DEFINE
#define QCB_EIGEN_DECOMPOSITION extern template
#else
#define QCB_EIGEN_DECOMPOSITION template
#endif

QCB_EIGEN_DECOMPOSITION class Eigen::JacobiSVD<Eigen::MatrixXd>;
QCB_EIGEN_DECOMPOSITION class Eigen::JacobiSVD<Eigen::MatrixXcd>;
QCB_EIGEN_DECOMPOSITION class Eigen::ComplexEigenSolver<Eigen::MatrixXd>;
QCB_EIGEN_DECOMPOSITION class Eigen::ComplexSchur<Eigen::MatrixXd>;
QCB_EIGEN_DECOMPOSITION class Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>;
QCB_EIGEN_DECOMPOSITION class Eigen::LLT<Eigen::MatrixXd>;
QCB_EIGEN_DECOMPOSITION class Eigen::PartialPivLU<Eigen::MatrixXd>;
QCB_EIGEN_DECOMPOSITION class Eigen::PartialPivLU<Eigen::MatrixXcd>;

#undef QCB_EIGEN_DECOMPOSITION
