#pragma once
// simulate() for the seven (model, input) pairs of run_scenario (sim/scenarios.hpp), declared
// extern: that inline function instantiates all seven, with every method, in each source that
// includes the header, used or not. bind_sim.cpp, which runs the scenarios, defines them once
// (QCB_SCENARIO_SIMULATIONS_DEFINE). If run_scenario comes to use another pair, it is simply
// instantiated where used, as before; if simulate()'s signature changes, update QCB_SIMULATION.
#include <type_traits>

#include <quadcopter/control/lqr.hpp>
#include <quadcopter/control/pd.hpp>
#include <quadcopter/control/trajectory.hpp>
#include <quadcopter/models/linear.hpp>
#include <quadcopter/models/newton_euler.hpp>
#include <quadcopter/models/wind.hpp>
#include <quadcopter/sim/schedule.hpp>
#include <quadcopter/sim/simulate.hpp>

#ifndef QCB_SCENARIO_SIMULATIONS_DEFINE
#define QCB_SIMULATION_KIND extern template
#else
#define QCB_SIMULATION_KIND template
#endif
// simulate<Model, InputFn>(const Model&, const State&, InputFn&&, const SimulateOptions&)
#define QCB_SIMULATION(M, In)                                                                  \
  QCB_SIMULATION_KIND quadcopter::Trajectory<double> quadcopter::simulate<M, In>(              \
      const M&, const quadcopter::StateVector<double>&, std::add_rvalue_reference_t<In>,     \
      const quadcopter::SimulateOptions&);

QCB_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::Schedule<double>&)
QCB_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::PdController&)
QCB_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::FeedforwardController&)
QCB_SIMULATION(quadcopter::NewtonEuler<double>, quadcopter::IntegratedPdController&)
QCB_SIMULATION(quadcopter::WindyNewtonEuler<double>, quadcopter::CheckpointController&)
QCB_SIMULATION(quadcopter::LinearModel<double>, quadcopter::ConstantInput<quadcopter::RotorSpeeds<double>>&)
QCB_SIMULATION(quadcopter::LinearModel<double>, quadcopter::LqrController<quadcopter::LinearModel<double>>&)

#undef QCB_SIMULATION
#undef QCB_SIMULATION_KIND
