#pragma once
// The batch engine's per-lane wind (RolloutProblem::wind, issue 14; shared Dryden grids, issue 31):
// the wind model of a chunk's WithWind<Model<Lanes>, LaneWinds> (rollout.hpp), and StepWinds, a chunk's RK4
// step with one lookup per distinct stage time.
#include <array>
#include <cstdint>
#include <variant>

#include <Eigen/Core>

#include "../disturbance/wind.hpp"
#include "../integrate/fixed_step.hpp"
#include "../scalar.hpp"
#include "../state.hpp"
#include "isa.hpp"
#include "lanes.hpp"

namespace quadcopter::batch {
inline namespace QUADCOPTER_BATCH_ISA_NS {  // per-level symbols (batch/isa.hpp)
namespace detail {

/// The time-varying wind of each lane (RolloutProblem::wind): lane l reads its drone's wind::Sum,
/// none where the pointer is null. The chunk's model is WithWind<Model<Lanes>, LaneWinds>, the
/// single drone's WithWind (models/with_wind.hpp) on lanes: each lane sees its Params' constant wind
/// plus its own wind(t), as one drone does. Without any time-varying wind it is calm(): WithWind
/// then flies the base's own wind (its bits; 2 % more instructions per drone-step than before winds,
/// benchmarks/README.md).
/// When every lane's wind is one Dryden and all of them read one grid (a fleet, Dryden::fleet or
/// shifted), the lanes read it directly at their own origins: no variant visit, no call per lane and
/// stage, and one grid in the cache for the whole batch (issue 31). Bit for bit what Sum::velocity
/// gives: the Sum's zero plus wind::Dryden::at.
template <class T, int W>
struct LaneWinds {
  std::array<const wind::Sum*, W> lane{};  ///< not owned: the caller's winds outlive the rollout
  bool any = false;                        ///< some lane has one
  // The shared Dryden (share()): its grid, size and step, and each lane's origin (offset / dt).
  const double* grid = nullptr;
  std::int64_t grid_size = 0;
  double dt = 0.0;
  std::array<double, W> origin{};

  /// Takes the shared-grid path when every lane has it (call once the lanes are set).
  void share() noexcept {
    grid = nullptr;
    const wind::Dryden* first = nullptr;
    for (int l = 0; l < W; ++l) {
      const wind::Dryden* d = lane[l] && lane[l]->parts().size() == 1 ? std::get_if<wind::Dryden>(&lane[l]->parts()[0])
                                                                      : nullptr;
      if (!d || (first && (d->grid() != first->grid() || d->spec().dt != first->spec().dt))) return;
      if (!first) first = d;
      origin[static_cast<std::size_t>(l)] = d->origin();
    }
    grid = first->grid(), grid_size = first->grid_size(), dt = first->spec().dt;
  }

  bool calm() const noexcept { return !any; }
  Vector3<Lanes<T, W>> velocity(double t) const noexcept {
    Vector3<Lanes<T, W>> v = Vector3<Lanes<T, W>>::Constant(Lanes<T, W>(T(0)));
    if (grid) {
      // wind::Dryden::at for each lane: the same bits as Sum::velocity (zero plus its one part). Lane
      // arrays stored whole and loaded as vectors, or built from registers, measured slower (AVX2).
      const double q = t / dt;  // as Dryden::velocity: t / dt + origin
      for (int l = 0; l < W; ++l) {
        const Eigen::Vector3d wl = wind::Dryden::at(grid, grid_size, q + origin[static_cast<std::size_t>(l)]);
        for (int a = 0; a < 3; ++a) v[a][l] = T(0.0 + wl[a]);
      }
      return v;
    }
    for (int l = 0; l < W; ++l) {
      if (!lane[l]) continue;
      const Eigen::Vector3d w = lane[l]->velocity(t);
      for (int j = 0; j < 3; ++j) v[j][l] = T(w[j]);
    }
    return v;
  }
};

/// The chunk model over one RK4 step from t, with its lanes' winds read once per distinct stage time:
/// at t, t + h/2 (the two midpoint stages share one lookup) and t + h, three lookups instead of four
/// (issue 31). Each stage gets the wind the chunk model would read itself at its time, so a step is
/// rk4_step's on the chunk model, bit for bit (test_batch.cpp); the times are detail::rk4's own
/// (rk4_mid_time, rk4_end_time). A wind that is calm() costs nothing here either (WithWind::wind_at).
template <class M>
struct StepWinds {
  using Scalar = typename M::Scalar;
  using State = typename M::State;
  using Input = typename M::Input;
  static constexpr int kStates = M::kStates;
  static constexpr int kInputs = M::kInputs;
  const M& model;  ///< a WithWind (wind_at, base): the chunk model
  double t0, tm;
  Vector3<Scalar> w0, wm, w1;
  QUADCOPTER_ALWAYS_INLINE StepWinds(const M& m, double t, double hd) noexcept
      : model(m), t0(t), tm(quadcopter::detail::rk4_mid_time(t, hd)), w0(m.wind_at(t)), wm(m.wind_at(tm)),
        w1(m.wind_at(quadcopter::detail::rk4_end_time(t, hd))) {}
  // Only for detail::rk4's stages (lane_rk4_step): any time but t0 and tm gets the end's wind. One derivative
  // inlined per stage: a fallback reading the model's own wind would inline the lanes' lookups again.
  template <class DX, class DU>
  QUADCOPTER_ALWAYS_INLINE State derivative(double t, const Eigen::MatrixBase<DX>& x,
                                            const Eigen::MatrixBase<DU>& u) const noexcept {
    return model.base().derivative(x, u, t == t0 ? w0 : t == tm ? wm : w1);
  }
};

}  // namespace detail
}  // namespace QUADCOPTER_BATCH_ISA_NS
}  // namespace quadcopter::batch
