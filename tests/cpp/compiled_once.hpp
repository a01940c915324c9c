#pragma once
// The heaviest templates of the tests, declared extern here and compiled once, in compiled_once.cpp:
// lqr() (analysis/linear_analysis.hpp, ~40 s of g++ time wherever it is called), the simulate() of the eight
// (model, input) pairs of the scenario registry (<quadcopter/sim/scenarios.hpp> instantiates all
// eight, with every method, in each source that includes it; test_se3.cpp flies the quaternion
// model with Se3Controller too, and includes this file for it) and the open-loop runs (constant
// rotor speeds) that several test files fly. Include it before the registry. A pair the registry no longer
// uses costs only compiled_once.cpp's time; a new one is instantiated where it is used, as without
// this file; a change of simulate()'s signature needs QCT_SIMULATION updated.
#include <type_traits>

#include <quadcopter/analysis/linear_analysis.hpp>
#include <quadcopter/control/lqr.hpp>
#include <quadcopter/control/pd.hpp>
#include <quadcopter/control/se3.hpp>
#include <quadcopter/control/trajectory_tracking.hpp>
#include <quadcopter/models/linear.hpp>
#include <quadcopter/models/newton_euler.hpp>
#include <quadcopter/models/newton_euler_quaternion.hpp>
#include <quadcopter/models/wind_field.hpp>
#include <quadcopter/sim/schedule.hpp>
#include <quadcopter/sim/simulate.hpp>

#ifndef QCT_COMPILED_ONCE_DEFINE
#define QCT_INSTANTIATION extern template
#else
#define QCT_INSTANTIATION template
#endif

QCT_INSTANTIATION quadcopter::LqrResult quadcopter::detail::lqr<double>(const Eigen::MatrixXd&, const Eigen::MatrixXd&,
                                                                       const Eigen::MatrixXd&, const Eigen::MatrixXd&);

// The run behind simulate(model, x0, input, opt): detail::simulate_input<Model, In>, In the input's
// type as the run takes it: const for the immutable inputs (Schedule, ConstantInput; sim/input.hpp),
// however the caller passed them, the controller's own type otherwise.
#define QCT_SIMULATION(M, In)                                                              \
  QCT_INSTANTIATION quadcopter::TrajectoryOf<M> quadcopter::detail::simulate_input<M, In>( \
      const M&, const M::State&, In&, const quadcopter::SimulateOptions&);
using QctConstantSpeeds = const quadcopter::ConstantInput<quadcopter::RotorSpeeds<double>>;
QCT_SIMULATION(quadcopter::NewtonEuler<double>, const quadcopter::Schedule<double>)
QCT_SIMULATION(quadcopter::NewtonEuler<double>, QctConstantSpeeds)  // the tests' open-loop runs
QCT_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::PdController)
QCT_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::FeedforwardController)
QCT_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::IntegratedPdController)
QCT_SIMULATION(quadcopter::NewtonEulerInWindField<double>, quadcopter::CheckpointController)
QCT_SIMULATION(quadcopter::LinearModel<double>, QctConstantSpeeds)
QCT_SIMULATION(quadcopter::LinearModel<double>, quadcopter::LqrController<quadcopter::LinearModel<double>>)
QCT_SIMULATION(quadcopter::NewtonEulerQuaternion<double>, quadcopter::Se3Controller)  // se3-flip, se3-figure-eight
QCT_SIMULATION(quadcopter::NewtonEulerQuaternion<double>, QctConstantSpeeds)  // the tests' open-loop runs

#undef QCT_SIMULATION
#undef QCT_INSTANTIATION
