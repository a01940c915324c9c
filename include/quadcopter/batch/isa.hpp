#pragma once
// x86-64 instruction-set levels of the batched kernels (batch/lanes.hpp, batch/rollout.hpp).
//
// The batch engine is header-only and compiled for whatever the including translation unit targets:
// `kCompiledIsa` says which level that is (from the compiler's predefined macros), and the lane type
// then holds one register of that level (kDefaultWidth). A C++ program gets the wide kernels by
// compiling its batch code with its own flags (-mavx2 -mfma, -march=native, ...); the library sets no
// -march. The Python extension compiles the same kernels once per level into shared objects of their
// own and picks one at import (src/bindings/batch/bind_batch.cpp): cpu_supports() asks CPUID (and the OS,
// through XGETBV) which levels this machine can run, select_isa() applies QUADCOPTER_BATCH_ISA.
//
//   baseline  x86-64 (SSE2): every x86-64 CPU; the only level elsewhere (ARM, ...)
//   avx2      AVX2 + FMA (Haswell, Zen and later)
//   avx512    AVX-512 F, DQ and VL, with AVX2 + FMA (Skylake-SP, Ice Lake, Zen 4 and later)
#include <cstring>
#include <string>

namespace quadcopter::batch {

enum class Isa : int { baseline = 0, avx2 = 1, avx512 = 2 };

inline constexpr Isa kIsaLevels[] = {Isa::baseline, Isa::avx2, Isa::avx512};

/// Environment variable that lowers the level the Python extension picks (tests, reproducibility).
inline constexpr const char* kIsaEnvVar = "QUADCOPTER_BATCH_ISA";

constexpr const char* isa_name(Isa isa) noexcept {
  switch (isa) {
    case Isa::baseline: return "baseline";
    case Isa::avx2: return "avx2";
    case Isa::avx512: return "avx512";
  }
  return "?";
}

/// The level named `name` ("baseline", "avx2", "avx512"); false if there is none.
inline bool parse_isa(const char* name, Isa& out) noexcept {
  if (!name) return false;
  for (Isa isa : kIsaLevels)
    if (std::strcmp(name, isa_name(isa)) == 0) {
      out = isa;
      return true;
    }
  return false;
}

/// The level this translation unit is compiled for, and the inline namespace of the batch engine's
/// kernels at that level (batch/lanes.hpp, rollout.hpp, parallel.hpp): isa_baseline, isa_avx2 or
/// isa_avx512, so that units compiled for different levels never share a kernel symbol.
#if defined(__AVX512F__) && defined(__AVX512DQ__) && defined(__AVX512VL__) && defined(__AVX2__) && defined(__FMA__)
inline constexpr Isa kCompiledIsa = Isa::avx512;
#define QUADCOPTER_BATCH_ISA_NS isa_avx512
#elif defined(__AVX2__) && defined(__FMA__)
inline constexpr Isa kCompiledIsa = Isa::avx2;
#define QUADCOPTER_BATCH_ISA_NS isa_avx2
#else
inline constexpr Isa kCompiledIsa = Isa::baseline;
#define QUADCOPTER_BATCH_ISA_NS isa_baseline
#endif

/// QUADCOPTER_BATCH_HOT marks the hot functions of the batch kernels (one fixed step of a chunk,
/// rollout.hpp; an action's physics steps, env.hpp): with QUADCOPTER_BATCH_FLATTEN defined (the wide
/// levels' kernels, QUADCOPTER_ISA_KERNEL_FLAGS) each is one out-of-line function with every call
/// inside it inlined, the model's pieces and Eigen's assignments included, so that no lane state
/// passes through memory between calls. Only there: raising the inliner's limits for the whole unit
/// did the same and tripled its compile time on cold code (validation, packing).
#if defined(QUADCOPTER_BATCH_FLATTEN) && (defined(__GNUC__) || defined(__clang__))
#define QUADCOPTER_BATCH_HOT __attribute__((flatten, noinline))
#else
#define QUADCOPTER_BATCH_HOT
#endif

/// Bytes of one SIMD register at `isa` (16 for baseline SSE2).
constexpr int register_bytes(Isa isa) noexcept { return isa == Isa::avx512 ? 64 : isa == Isa::avx2 ? 32 : 16; }

/// True if this CPU (and the OS: the register state is enabled in XCR0) can run code built for `isa`.
inline bool cpu_supports(Isa isa) noexcept {
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  switch (isa) {
    case Isa::baseline: return true;
    case Isa::avx2: return avx2;
    case Isa::avx512:
      return avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl");
  }
  return false;
#else
  return isa == Isa::baseline;
#endif
}

/// The widest level this CPU runs.
inline Isa best_cpu_isa() noexcept {
  Isa best = Isa::baseline;
  for (Isa isa : kIsaLevels)
    if (cpu_supports(isa)) best = isa;
  return best;
}

/// The level to run at when only some levels' kernels exist (available[level]): `want` if it is
/// there, else the next lower one that is, else the next higher one (a build without the baseline
/// kernels: the bindings' QUADCOPTER_KERNEL_LEVELS=host on a CPU with wider levels); `want` itself
/// when none is (the caller reports that).
inline Isa nearest_available(Isa want, const bool (&available)[3]) noexcept {
  for (int i = static_cast<int>(want); i >= 0; --i)
    if (available[i]) return static_cast<Isa>(i);
  for (int i = static_cast<int>(want) + 1; i < 3; ++i)
    if (available[i]) return static_cast<Isa>(i);
  return want;
}

/// The level to use given the best one available and the value of QUADCOPTER_BATCH_ISA (null: not
/// set). The variable can only lower the level: a wider one than `best` gives `best`, so the engine
/// never runs instructions the CPU lacks. An unknown value is ignored and explained in `*warning`.
inline Isa select_isa(Isa best, const char* requested, std::string* warning = nullptr) {
  if (!requested || !*requested) return best;
  Isa want;
  if (!parse_isa(requested, want)) {
    if (warning)
      *warning = std::string(kIsaEnvVar) + "='" + requested + "' is not one of baseline, avx2, avx512: ignored (using " +
                 isa_name(best) + ")";
    return best;
  }
  if (static_cast<int>(want) > static_cast<int>(best)) {
    if (warning)
      *warning = std::string(kIsaEnvVar) + "='" + requested + "': this machine runs at most " + isa_name(best) +
                 ", which is used";
    return best;
  }
  return want;
}

}  // namespace quadcopter::batch
