// The batched kernels at the level this unit is compiled for (batch_kernels.hpp): into the module
// without ISA flags (baseline), and into _batch_<level>.so with that level's flags
// (src/bindings/CMakeLists.txt). The same source, the same headers: the physics is not forked.
#include "batch_kernels.hpp"

#include <algorithm>

#ifndef QUADCOPTER_KERNEL_ENTRY
#define QUADCOPTER_KERNEL_ENTRY quadcopter_batch_kernels_baseline
#endif
#if defined(__GNUC__) || defined(__clang__)
#define QUADCOPTER_KERNEL_EXPORT __attribute__((visibility("default")))
#else
#define QUADCOPTER_KERNEL_EXPORT
#endif

namespace {

namespace qb = quadcopter::batch;

// qb::rollout_model of the single-drone model type M (a BatchModelTypes entry).
template <class M, class T>
qb::RolloutReport rollout_kernel(const qb::RolloutProblem<T>& pb, const qb::RolloutOptions& opt, T* x_final,
                                 T* recorded) {
  return qb::rollout_model<M, T>(pb, opt, x_final, recorded);
}

template <class... M>
void fill_rollouts(qcb::BatchKernels& k, qcb::TypeList<M...>) noexcept {
  std::size_t i = 0;
  ((k.rollout_float[i] = &rollout_kernel<M, float>, k.rollout_double[i] = &rollout_kernel<M, double>, ++i), ...);
}

template <class T>
void env_step_kernel(const qb::EnvSpec& spec, const qb::EnvArrays<T>& env, const double* actions,
                     const std::uint8_t* hold, const qb::EnvOutputs& out) {
  qb::env_step<T>(spec, env, actions, hold, out);
}

template <class T>
void sincos_kernel(const T* x, T* s, T* c, std::int64_t n) noexcept {
  constexpr int W = qb::kDefaultWidth<T>;
  for (std::int64_t i = 0; i < n; i += W) {
    const int m = static_cast<int>(std::min<std::int64_t>(W, n - i));
    alignas(64) T xl[W] = {}, sl[W], cl[W];
    std::copy(x + i, x + i + m, xl);
    qb::sincos_lanes<T, W>(xl, sl, cl);
    std::copy(sl, sl + m, s + i);
    std::copy(cl, cl + m, c + i);
  }
}

}  // namespace

#define QUADCOPTER_KERNEL_CAT2(a, b) a##b
#define QUADCOPTER_KERNEL_CAT(a, b) QUADCOPTER_KERNEL_CAT2(a, b)

/// sum over the W double lanes l of 2 sin(x + l) cos(x + l): lane arithmetic of this level, for the
/// test that runs it under an emulated CPU without that level (tests/python/test_batch_isa.py).
extern "C" QUADCOPTER_KERNEL_EXPORT double QUADCOPTER_KERNEL_CAT(QUADCOPTER_KERNEL_ENTRY, _probe)(double x) noexcept {
  using L = qb::Lanes<double, qb::kDefaultWidth<double>>;
  L a, s, c;
  for (int l = 0; l < L::width; ++l) a[l] = x + l;
  sin_cos(a, s, c);
  const L p = 2.0 * s * c;
  double sum = 0;
  for (int l = 0; l < L::width; ++l) sum += p[l];
  return sum;
}

extern "C" QUADCOPTER_KERNEL_EXPORT const qcb::BatchKernels* QUADCOPTER_KERNEL_ENTRY() noexcept {
  static const qcb::BatchKernels table = [] {
    qcb::BatchKernels k{};
    k.layout = qcb::interface_layout();
    k.isa = qb::kCompiledIsa;
    k.lanes_float = qb::kDefaultWidth<float>;
    k.lanes_double = qb::kDefaultWidth<double>;
    fill_rollouts(k, qcb::BatchModelTypes{});
    k.env_step_float = &env_step_kernel<float>;
    k.env_step_double = &env_step_kernel<double>;
    k.sincos_float = &sincos_kernel<float>;
    k.sincos_double = &sincos_kernel<double>;
    return k;
  }();
  return &table;
}
