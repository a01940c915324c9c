// Prints the batch engine's x86-64 levels this CPU runs (batch/isa.hpp's own cpu_supports, the check
// the extension's dispatch makes at import), ';'-separated: src/bindings/CMakeLists.txt compiles
// only those kernel objects for QUADCOPTER_KERNEL_LEVELS=host.
#include <cstdio>

#include <quadcopter/batch/isa.hpp>

int main() {
  const char* sep = "";
  for (quadcopter::batch::Isa isa : quadcopter::batch::kIsaLevels)
    if (isa != quadcopter::batch::Isa::baseline && quadcopter::batch::cpu_supports(isa)) {
      std::printf("%s%s", sep, quadcopter::batch::isa_name(isa));
      sep = ";";
    }
  return 0;
}
