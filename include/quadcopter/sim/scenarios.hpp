#pragma once
// The papers' experiments as data. Luukkonen (2011) section 3: an open-loop manoeuvre of eight
// 0.25 s phases around hover (climb, roll, pitch, yaw, each started and then stopped).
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

}  // namespace quadcopter
