// isa_launcher <level> <program> [args...]: runs <program> if this CPU supports the x86-64 level
// (batch/isa.hpp), else prints why and exits 77, which ctest reports as skipped. Built for the
// baseline, so it runs anywhere; the per-level test executables are only ever started through it.
#include <cstdio>

#include <unistd.h>

#include <quadcopter/batch/isa.hpp>

int main(int argc, char** argv) {
  namespace qb = quadcopter::batch;
  qb::Isa isa;
  if (argc < 3 || !qb::parse_isa(argv[1], isa)) {
    std::fprintf(stderr, "usage: isa_launcher baseline|avx2|avx512 program [args...]\n");
    return 2;
  }
  if (!qb::cpu_supports(isa)) {
    std::printf("skipped: this CPU does not run %s (best: %s)\n", argv[1], qb::isa_name(qb::best_cpu_isa()));
    return 77;
  }
  execv(argv[2], argv + 2);
  std::perror("isa_launcher: execv");
  return 2;
}
