#pragma once
// The heaviest templates of the tests, declared extern here and compiled once, in compiled_once.cpp or
// compiled_once_more.cpp:
// lqr() (analysis/linear_analysis.hpp, ~40 s of g++ time wherever it is called), the simulate() of the eight
// (model, input) pairs of the scenario registry (<quadcopter/sim/scenarios.hpp> instantiates all
// eight, with every method, in each source that includes it; test_se3.cpp flies the quaternion
// model with Se3Controller too, and includes this file for it) and the open-loop runs (constant
// rotor speeds) that several test files fly. Include it before the registry. A pair the registry no longer
// uses costs only its defining source's time; a new one is instantiated where it is used, as without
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

// Two groups, each defined by one source (QCT_COMPILED_ONCE_DEFINE = its number): 1, compiled_once.cpp, what
// test_batch.cpp runs, which is all the ThreadSanitizer build compiles besides it; 2, compiled_once_more.cpp,
// the rest. Everywhere else both groups are extern.
#ifndef QCT_COMPILED_ONCE_DEFINE
#define QCT_COMPILED_ONCE_DEFINE 0
#endif
#if QCT_COMPILED_ONCE_DEFINE == 1
#define QCT_INSTANTIATION_1 template
#else
#define QCT_INSTANTIATION_1 extern template
#endif
#if QCT_COMPILED_ONCE_DEFINE == 2
#define QCT_INSTANTIATION_2 template
#else
#define QCT_INSTANTIATION_2 extern template
#endif

QCT_INSTANTIATION_1 quadcopter::LqrResult quadcopter::detail::lqr<double>(const Eigen::MatrixXd&, const Eigen::MatrixXd&,
                                                                       const Eigen::MatrixXd&, const Eigen::MatrixXd&);

// The run behind simulate(model, x0, input, opt): detail::simulate_input<Model, In>, In the input's
// type as the run takes it: const for the immutable inputs (Schedule, ConstantInput; sim/input.hpp),
// however the caller passed them, the controller's own type otherwise.
#define QCT_SIMULATION(group, M, In)                                                                  \
  QCT_INSTANTIATION_##group quadcopter::TrajectoryOf<M> quadcopter::detail::simulate_input<M, In>( \
      const M&, const M::State&, In&, const quadcopter::SimulateOptions&);
using QctConstantSpeeds = const quadcopter::ConstantInput<quadcopter::RotorSpeeds<double>>;
QCT_SIMULATION(1, quadcopter::NewtonEuler<double>, const quadcopter::Schedule<double>)
QCT_SIMULATION(2, quadcopter::NewtonEuler<double>, QctConstantSpeeds)  // the tests' open-loop runs
QCT_SIMULATION(1, quadcopter::NewtonEuler<double>, quadcopter::PdController)
QCT_SIMULATION(2, quadcopter::NewtonEuler<double>, quadcopter::FeedforwardController)
QCT_SIMULATION(2, quadcopter::NewtonEuler<double>, quadcopter::IntegratedPdController)
QCT_SIMULATION(2, quadcopter::NewtonEulerInWindField<double>, quadcopter::CheckpointController)
QCT_SIMULATION(2, quadcopter::LinearModel<double>, QctConstantSpeeds)
QCT_SIMULATION(2, quadcopter::LinearModel<double>, quadcopter::LqrController<quadcopter::LinearModel<double>>)
QCT_SIMULATION(2, quadcopter::NewtonEulerQuaternion<double>, quadcopter::Se3Controller)  // se3-flip, se3-figure-eight
QCT_SIMULATION(1, quadcopter::NewtonEulerQuaternion<double>, QctConstantSpeeds)  // the tests' open-loop runs

#undef QCT_SIMULATION
#undef QCT_INSTANTIATION_1
#undef QCT_INSTANTIATION_2
