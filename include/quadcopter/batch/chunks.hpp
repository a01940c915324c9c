#pragma once
// What both batched entry points (rollout.hpp, env.hpp) share: the packing of N drones W at a time
// into chunks of lanes, the thread plan over those chunks, and a parameter table's rows as Params.
// One copy, so that a lane holds the same drone, and a thread the same chunks, in both.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>

#include "../params.hpp"
#include "isa.hpp"
#include "lanes.hpp"
#include "parallel.hpp"

namespace quadcopter::batch {
inline namespace QUADCOPTER_BATCH_ISA_NS {  // per-level symbols (batch/isa.hpp)
namespace detail {

/// A motored model's lanes read once, through value_of (lane 0), whether their input is a normalised
/// command (WithMotors: Params::motor_gain > 0), so the drones of one call must agree. Given the n
/// drones' motor_gain(i), the message naming the first drone of another kind ("" when they agree).
template <class Gain>
std::string mixed_command_kinds(std::int64_t n, const Gain& motor_gain) {
  for (std::int64_t i = 1; i < n; ++i)
    if ((motor_gain(i) > 0.0) != (motor_gain(0) > 0.0))
      return "drone " + std::to_string(i) + ": every drone's motors must take one kind of command, motor_gain > 0 "
             "(normalised commands) for all or for none (drone 0: motor_gain = " + std::to_string(motor_gain(0)) +
             ", drone " + std::to_string(i) + ": " + std::to_string(motor_gain(i)) + ")";
  return "";
}

/// Chunks of W lanes for n drones.
template <int W>
constexpr std::int64_t chunk_count(std::int64_t n) noexcept {
  return (n + W - 1) / W;
}

/// The drones of chunk c: `count` real ones from `first`; the padding lanes repeat the last one,
/// so every lane computes on a real drone's numbers (no spurious non-finite padding).
struct ChunkSpan {
  std::int64_t first;
  int count;
  std::int64_t drone(int lane) const noexcept { return first + std::min(lane, count - 1); }
};

template <int W>
constexpr ChunkSpan chunk_span(std::int64_t c, std::int64_t n) noexcept {
  const std::int64_t first = c * W;
  return {first, static_cast<int>(std::min<std::int64_t>(W, n - first))};
}

inline int resolve_threads(int threads) noexcept {
  if (threads > 0) return threads;
  const unsigned hc = std::thread::hardware_concurrency();
  return hc == 0 ? 1 : static_cast<int>(hc);
}

/// The static partition of n_chunks chunks over threads: `requested` (<= 0: every hardware thread),
/// capped at the chunks and at max_threads(); thread t runs chunks [begin(t), end(t)). Contiguous
/// and fixed by the counts alone, so a drone's result never depends on which thread ran it.
struct ThreadPlan {
  std::int64_t n_chunks;
  int threads;
  ThreadPlan(std::int64_t chunks, int requested) noexcept
      : n_chunks(chunks),
        threads(static_cast<int>(
            std::max<std::int64_t>(1, std::min<std::int64_t>({resolve_threads(requested), chunks, max_threads()})))) {}
  std::int64_t begin(int t) const noexcept { return n_chunks * t / threads; }
  std::int64_t end(int t) const noexcept { return n_chunks * (t + 1) / threads; }
};

/// Row i of a parameter table (kParamCount columns in for_each_param order) as Params.
inline Params<double> params_row(const double* table, std::int64_t i) noexcept {
  const double* r = table + static_cast<std::int64_t>(kParamCount) * i;
  Params<double> p;
  std::size_t j = 0;  // one pass over the field list (param_at per column would walk it once per field)
  for_each_param([&](const ParamInfo&, double& v) { v = r[j++]; }, p);
  return p;
}

/// The lanes' parameters of a chunk: lane l holds params_of(span.drone(l)), rounded to T.
template <class T, int W, class ParamsOf>
Params<Lanes<T, W>> lane_params(const ChunkSpan& span, ParamsOf&& params_of) {
  Params<Lanes<T, W>> pl;
  for (int l = 0; l < W; ++l)  // the field list packs them
    for_each_param([l](const ParamInfo&, const double& v, Lanes<T, W>& dst) { dst[l] = static_cast<T>(v); },
                   params_of(span.drone(l)), pl);
  return pl;
}

/// True when every component of lane l is finite.
template <class State>
QUADCOPTER_LANE_INLINE bool lane_finite(const State& x, int l) noexcept {
  bool finite = true;
  for (int j = 0; j < State::RowsAtCompileTime; ++j) finite = finite && std::isfinite(x[j][l]);
  return finite;
}

}  // namespace detail
}  // namespace QUADCOPTER_BATCH_ISA_NS
}  // namespace quadcopter::batch
