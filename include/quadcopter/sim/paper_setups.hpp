#pragma once
// The papers' experiments as data: the section-3 rotor schedule, the initial states, the jounce
// plans, the checkpoints and their wind, and Tang & Phelps' printed linear model. Light (nothing
// here is simulated); sim/scenarios.hpp puts them together into the named, runnable scenarios.
#include <cstdint>
#include <utility>
#include <vector>

#include "../control/trajectory_tracking.hpp"
#include "../models/linear.hpp"
#include "../models/newton_euler.hpp"
#include "../models/tang_phelps.hpp"
#include "../models/wind_field.hpp"
#include "../params.hpp"
#include "../rotors.hpp"
#include "schedule.hpp"

namespace quadcopter {

/// Rotor-speed steps of the section-3 manoeuvre [rad/s], added to and taken from the hover speed.
/// The paper prints no values; these reproduce its reported outcomes (docs/errata.md, section 3).
struct OpenLoopSteps {
  double climb = 53.0;  ///< all rotors +climb for 0.25 s, then -climb for 0.25 s
  double roll = 20.5;   ///< rotor 4 up and rotor 2 down, then the reverse
  double pitch = 20.0;  ///< rotor 3 up and rotor 1 down, then the reverse
  double yaw = 47.0;    ///< rotors 1, 3 up and 2, 4 down, then the reverse
};

/// Phase length of the section-3 manoeuvre [s]; the whole run is 8 phases = 2 s.
inline constexpr double kOpenLoopPhase = 0.25;

inline Schedule<double> luukkonen_open_loop_schedule(const Params<double>& p,
                                                     const OpenLoopSteps& d = OpenLoopSteps{}) {
  p.validate();
  const double h = hover_speed(p);
  Schedule<double>::Table w(9, 4);
  w << h + d.climb, h + d.climb, h + d.climb, h + d.climb,  // climb
      h - d.climb, h - d.climb, h - d.climb, h - d.climb,   // stop the climb
      h, h - d.roll, h, h + d.roll,                         // roll: 4 up, 2 down
      h, h + d.roll, h, h - d.roll,                         // stop the roll
      h - d.pitch, h, h + d.pitch, h,                       // pitch: 3 up, 1 down
      h + d.pitch, h, h - d.pitch, h,                       // stop the pitch
      h + d.yaw, h - d.yaw, h + d.yaw, h - d.yaw,           // yaw: 1, 3 up, 2, 4 down
      h - d.yaw, h + d.yaw, h - d.yaw, h + d.yaw,           // stop the yaw
      h, h, h, h;                                           // hover
  std::vector<double> t(9);
  for (int i = 0; i < 9; ++i) t[i] = kOpenLoopPhase * i;
  return Schedule<double>(std::move(t), std::move(w));
}

/// Section 4's initial condition: xi = (0, 0, 1) m, eta = (10, 10, 10) deg, at rest.
inline StateVector<double> luukkonen_pd_initial_state() {
  StateVector<double> x = StateVector<double>::Zero();
  x[idx::z] = 1.0;
  x.segment<3>(idx::euler).setConstant(10.0 * 3.14159265358979323846 / 180.0);
  return x;
}

/// Section 5.1's plan: eq. (28) jounce with a = 1, b = 0.5, c = 2 along x, from rest at the origin.
inline JounceTrajectory luukkonen_feedforward_plan() {
  return JounceTrajectory({JounceAxis(1.0, 0.5, 2.0), JounceAxis(), JounceAxis()}, Vector3<double>::Zero());
}

/// Section 5.2's plan: "for all positions x, y and z and their derivatives the values are same as
/// in Figure 10", i.e. the section 5.1 plan (x moves, y and z stay at zero). (The same profile on
/// all three axes is unstable with Table 3's y gain, K_yP = 8.55: docs/errata.md, E10.)
inline JounceTrajectory luukkonen_integrated_pd_plan() { return luukkonen_feedforward_plan(); }

/// Fig. 14: start at the origin, three checkpoints, the final destination (same altitude). The
/// paper prints no coordinates; these make a zig-zag like its figure.
inline std::vector<Vector3<double>> luukkonen_checkpoints() {
  return {{2.0, 1.0, 0.0}, {4.0, -1.0, 0.0}, {6.0, 1.0, 0.0}, {8.0, 0.0, 0.0}};
}
inline constexpr std::uint64_t kCheckpointWindSeed = 2011;
/// The unmodelled forces of the checkpoint flight: mean 0.01 N, gusts up to 0.015 N (the weight is
/// 4.6 N). Strong enough that a leg misses its checkpoint and is replanned, weak enough to arrive.
inline WindField luukkonen_checkpoint_wind(std::uint64_t seed = kCheckpointWindSeed) {
  return WindField::random(seed, 0.01, 0.015, 4.0);
}

/// Tang & Phelps' printed linear model (Appendix A) on squared rotor speeds, around hover.
inline LinearModel<double> tang_phelps_printed_model(const Params<double>& p = Params<double>{}) {
  const TangPhelpsPrintedLinearization lin = tang_phelps_printed_linearization(true);
  return LinearModel<double>(lin.A, lin.B, InputKind::squared_rotor_speeds, p);
}

}  // namespace quadcopter
