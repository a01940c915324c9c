#pragma once
// The whole engine (<quadcopter/quadcopter.hpp>) for the tests that use the LQR, the linear
// analysis or the scenarios, with the heaviest templates of those headers declared extern, so that
// only engine.cpp compiles them: the Eigen decompositions of analysis/lqr.hpp (its inline lqr,
// stability and matrix_rank instantiate them wherever the header is included, used or not) and
// simulate() for the seven (model, input) pairs of run_scenario. Include it before any other
// quadcopter header. A pair run_scenario no longer uses costs only engine.cpp's time; a new one is
// instantiated where it is used, as without this file; a change of simulate()'s signature needs
// QCT_SIMULATION updated. (src/bindings/eigen_decompositions.hpp and scenario_simulations.hpp do
// the same for the Python module.)
#include <type_traits>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#ifndef QCT_ENGINE_DEFINE
#define QCT_INSTANTIATION extern template
#else
#define QCT_INSTANTIATION template
#endif

QCT_INSTANTIATION class Eigen::JacobiSVD<Eigen::MatrixXd>;
QCT_INSTANTIATION class Eigen::JacobiSVD<Eigen::MatrixXcd>;
QCT_INSTANTIATION class Eigen::ComplexEigenSolver<Eigen::MatrixXd>;
QCT_INSTANTIATION class Eigen::ComplexSchur<Eigen::MatrixXd>;
QCT_INSTANTIATION class Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>;
QCT_INSTANTIATION class Eigen::LLT<Eigen::MatrixXd>;
QCT_INSTANTIATION class Eigen::PartialPivLU<Eigen::MatrixXd>;
QCT_INSTANTIATION class Eigen::PartialPivLU<Eigen::MatrixXcd>;

// After the Eigen declarations: control/lqr.hpp includes analysis/lqr.hpp.
#include <quadcopter/control/lqr.hpp>
#include <quadcopter/control/pd.hpp>
#include <quadcopter/control/trajectory.hpp>
#include <quadcopter/models/linear.hpp>
#include <quadcopter/models/newton_euler.hpp>
#include <quadcopter/models/wind.hpp>
#include <quadcopter/sim/schedule.hpp>
#include <quadcopter/sim/simulate.hpp>

// simulate<Model, InputFn>(const Model&, const State&, InputFn&&, const SimulateOptions&)
#define QCT_SIMULATION(M, In)                                                              \
  QCT_INSTANTIATION quadcopter::Trajectory<double> quadcopter::simulate<M, In>(            \
      const M&, const quadcopter::StateVector<double>&, std::add_rvalue_reference_t<In>, \
      const quadcopter::SimulateOptions&);
QCT_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::Schedule<double>&)
QCT_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::PdController&)
QCT_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::FeedforwardController&)
QCT_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::IntegratedPdController&)
QCT_SIMULATION(quadcopter::WindyNewtonEuler<double>, quadcopter::CheckpointController&)
QCT_SIMULATION(quadcopter::LinearModel<double>, quadcopter::ConstantInput<quadcopter::RotorSpeeds<double>>&)
QCT_SIMULATION(quadcopter::LinearModel<double>, quadcopter::LqrController<quadcopter::LinearModel<double>>&)

#undef QCT_SIMULATION
#undef QCT_INSTANTIATION

#include <quadcopter/quadcopter.hpp>
