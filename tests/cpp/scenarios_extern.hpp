#pragma once
// The scenario registry (<quadcopter/sim/scenarios.hpp>) for the tests that run the papers'
// scenarios, with the simulate() of its seven (model, input) pairs declared extern: the registry
// instantiates all seven, with every method, in each source that includes it, used or not, so
// only scenarios_extern.cpp compiles them. Include it before any other quadcopter header. A pair
// the registry no longer uses costs only scenarios_extern.cpp's time; a new one is instantiated
// where it is used, as without this file; a change of simulate()'s signature needs QCT_SIMULATION
// updated.
#include <type_traits>

#include <quadcopter/control/lqr.hpp>
#include <quadcopter/control/pd.hpp>
#include <quadcopter/control/trajectory.hpp>
#include <quadcopter/models/linear.hpp>
#include <quadcopter/models/newton_euler.hpp>
#include <quadcopter/models/wind.hpp>
#include <quadcopter/sim/schedule.hpp>
#include <quadcopter/sim/simulate.hpp>

#ifndef QCT_SCENARIOS_DEFINE
#define QCT_INSTANTIATION extern template
#else
#define QCT_INSTANTIATION template
#endif

// simulate<Model, InputFn>(const Model&, const State&, InputFn&&, const SimulateOptions&); the
// registry passes its inputs as lvalues.
#define QCT_SIMULATION(M, In)                                                              \
  QCT_INSTANTIATION quadcopter::Trajectory<double> quadcopter::simulate<M, In&>(           \
      const M&, const quadcopter::StateVector<double>&, In&, const quadcopter::SimulateOptions&);
QCT_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::Schedule<double>)
QCT_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::PdController)
QCT_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::FeedforwardController)
QCT_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::IntegratedPdController)
QCT_SIMULATION(quadcopter::WindyNewtonEuler<double>, quadcopter::CheckpointController)
QCT_SIMULATION(quadcopter::LinearModel<double>, quadcopter::ConstantInput<quadcopter::RotorSpeeds<double>>)
QCT_SIMULATION(quadcopter::LinearModel<double>, quadcopter::LqrController<quadcopter::LinearModel<double>>)

#undef QCT_SIMULATION
#undef QCT_INSTANTIATION

#include <quadcopter/sim/scenarios.hpp>
