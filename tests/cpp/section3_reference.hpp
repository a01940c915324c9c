#pragma once
// The section-3 reference shared by the variable-step tests (test_rk45.cpp, test_cvode.cpp).
#include "test_support.hpp"

namespace qct {

/// Tight reference of section 3: RK4 in long double at dt = 1e-4, whose steps land on every 0.25 s
/// breakpoint, so that it is an exact zero-order hold of the schedule. Samples every 1e-4 s.
inline const quadcopter::Trajectory<long double>& section3_reference() {
  static const quadcopter::Trajectory<long double> ref = [] {
    const Params<double> p;
    const auto sched = quadcopter::luukkonen_open_loop_schedule(p);
    const NewtonEuler<long double> model(p.cast<long double>());
    quadcopter::SimulateOptions opt;
    opt.method = quadcopter::Method::rk4;
    opt.t_final = 2.0;
    opt.dt = 1e-4;
    return quadcopter::simulate(model, quadcopter::StateVector<long double>::Zero().eval(),
                                [&](long double t, const auto&) {
                                  return quadcopter::RotorSpeeds<long double>(sched(double(t)).cast<long double>());
                                }, opt);
  }();
  return ref;
}

/// Max-norm error of a run on a 0.01 s grid against the section-3 reference.
inline double section3_error(const quadcopter::Trajectory<double>& tr) {
  const auto& ref = section3_reference();
  double e = 0.0;
  for (Eigen::Index k = 0; k < tr.x.rows(); ++k)
    e = std::max(e, (State(tr.x.row(k).transpose()) - State(ref.x.row(100 * k).transpose().cast<double>()))
                        .lpNorm<Eigen::Infinity>());
  return e;
}

}  // namespace qct
