# Microbenchmarks (Catch2 v2 BENCHMARK). Configure a Release build for meaningful numbers:
#   cmake -S . -B build-release -G Ninja -DCMAKE_BUILD_TYPE=Release \
#         -DQUADCOPTER_BUILD_BENCHMARKS=ON -DQUADCOPTER_BUILD_TESTS=OFF
# or simply run benchmarks/run.sh. No -march=native / -Ofast: the numbers are for the portable
# x86-64 baseline code generation the library ships with.
find_package(Catch2 2.13 REQUIRED)

add_executable(quadcopter_bench bench_main.cpp bench_core.cpp)
target_link_libraries(quadcopter_bench PRIVATE quadcopter::quadcopter quadcopter_warnings Catch2::Catch2)

# Variable-step integrators (rk45, and CVODE when SUNDIALS was found) on the section-3 scenario.
add_executable(quadcopter_bench_integrators bench_main.cpp bench_integrators.cpp)
if(TARGET quadcopter::cvode)
  target_link_libraries(quadcopter_bench_integrators PRIVATE quadcopter::cvode quadcopter_warnings Catch2::Catch2)
else()
  target_link_libraries(quadcopter_bench_integrators PRIVATE quadcopter::quadcopter quadcopter_warnings Catch2::Catch2)
endif()

# linearize() on Dual against Eigen's AutoDiffScalar (its reference lives with the tests).
add_executable(quadcopter_bench_jacobians bench_main.cpp bench_jacobians.cpp)
target_link_libraries(quadcopter_bench_jacobians PRIVATE quadcopter::quadcopter quadcopter_warnings Catch2::Catch2)
target_include_directories(quadcopter_bench_jacobians PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp)

if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  message(STATUS "quadcopter_bench: CMAKE_BUILD_TYPE is '${CMAKE_BUILD_TYPE}', not Release; "
                 "benchmark figures will not be representative")
endif()

# Batched rollouts (include/quadcopter/batch): RK4 per drone-step for N = 1 ... 65,536, float and
# double, 1 and all threads; the LQR design. Threads::Threads for std::thread.
find_package(Threads REQUIRED)
add_executable(quadcopter_bench_batch bench_main.cpp bench_batch.cpp)
target_link_libraries(quadcopter_bench_batch PRIVATE quadcopter::quadcopter quadcopter_warnings Catch2::Catch2
                      Threads::Threads)

# The same batch benchmark compiled for each wide x86-64 level (batch/isa.hpp): the kernels a C++ user
# gets from the headers with those flags. benchmarks/run.sh runs the levels this CPU has.
foreach(level ${QUADCOPTER_ISA_LEVELS})
  add_executable(quadcopter_bench_batch_${level} bench_main.cpp bench_batch.cpp)
  target_link_libraries(quadcopter_bench_batch_${level} PRIVATE quadcopter::quadcopter quadcopter_warnings
                        Catch2::Catch2 Threads::Threads)
  target_compile_options(quadcopter_bench_batch_${level} PRIVATE ${QUADCOPTER_ISA_FLAGS_${level}}
                         ${QUADCOPTER_ISA_KERNEL_FLAGS})
endforeach()
