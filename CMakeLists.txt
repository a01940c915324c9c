cmake_minimum_required(VERSION 3.16)
project(quadcopter VERSION 0.1.0 DESCRIPTION "Header-only quadrotor dynamics engine" LANGUAGES CXX)

# Warnings, tests, benchmarks and install rules only when this is the top-level project,
# so that add_subdirectory() users get just the target.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(QUADCOPTER_IS_TOP_LEVEL ON)
else()
  set(QUADCOPTER_IS_TOP_LEVEL OFF)
endif()

option(QUADCOPTER_BUILD_TESTS "Build the C++ tests" ${QUADCOPTER_IS_TOP_LEVEL})
option(QUADCOPTER_BUILD_BENCHMARKS "Build the C++ microbenchmarks" OFF)
option(QUADCOPTER_BUILD_PYTHON "Build the pybind11 extension module" OFF)
# The test-only model of the bindings' registry (src/bindings/registry_probe.hpp), for the tests.
option(QUADCOPTER_REGISTRY_PROBE "Bind the test-only RegistryProbe model in the extension module" OFF)
option(QUADCOPTER_INSTALL "Generate install rules" ${QUADCOPTER_IS_TOP_LEVEL})
option(QUADCOPTER_WITH_CVODE "Offer the SUNDIALS CVODE integrators (target quadcopter::cvode) when SUNDIALS is found" ON)

include(GNUInstallDirs)
# Eigen and SUNDIALS: the system's, else (pip builds) PyPI's; defines quadcopter::cvode when CVODE is found.
include(${CMAKE_CURRENT_LIST_DIR}/cmake/dependencies.cmake)

add_library(quadcopter INTERFACE)
add_library(quadcopter::quadcopter ALIAS quadcopter)
target_include_directories(quadcopter INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(quadcopter INTERFACE Eigen3::Eigen)
target_compile_features(quadcopter INTERFACE cxx_std_17)

# Compiler flags of the batch engine's wide x86-64 levels (include/quadcopter/batch/isa.hpp), for the
# Python extension's per-level kernels and the per-level C++ tests; the library target sets none.
# -ffp-contract=off: no a * b + c fused into an FMA (GCC's default for GNU C++ is to fuse), so every
# level computes the very operations of the baseline and gives the same bits (measured: the fusion
# did not make the kernels measurably faster; benchmarks/README.md).
set(QUADCOPTER_ISA_LEVELS "")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(QUADCOPTER_ISA_LEVELS avx2 avx512)
  set(QUADCOPTER_ISA_FLAGS_avx2 -mavx2 -mfma -ffp-contract=off)
  set(QUADCOPTER_ISA_FLAGS_avx512 -mavx2 -mfma -mavx512f -mavx512dq -mavx512vl -mprefer-vector-width=512
      -ffp-contract=off)
  # The optimised kernels of the wide levels (the extension's _batch_<level>.so, the per-level
  # benchmarks) compile their hot functions flattened (QUADCOPTER_BATCH_FLATTEN, batch/isa.hpp): at
  # AVX2 the model's pieces (EulerTrig, the right-hand side, Eigen's assignments) otherwise stay
  # out-of-line calls passing whole lane states through memory (measured 1.2-1.7x; benchmarks/README.md).
  # That replaced raised inliner limits for the whole unit, as fast and a third of the compile time.
  # Not at baseline, where more inlining measured slower.
  # -mstringop-strategy=vector_loop: the step's 12 x 32-byte state copy (Eigen's move assignment, a
  # memcpy) as vector moves instead of `rep movsq`, whose 8-byte stores the next step's 32-byte loads
  # cannot forward from (measured 5-10 % at AVX2).
  set(QUADCOPTER_ISA_KERNEL_FLAGS -DQUADCOPTER_BATCH_FLATTEN)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND QUADCOPTER_ISA_KERNEL_FLAGS -mstringop-strategy=vector_loop)
  endif()
endif()

# Project-internal warning flags (never propagated to users of the target).
add_library(quadcopter_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(quadcopter_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion)
endif()

if(QUADCOPTER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
if(QUADCOPTER_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(QUADCOPTER_BUILD_PYTHON)
  add_subdirectory(src/bindings)
endif()

if(QUADCOPTER_INSTALL)
  include(CMakePackageConfigHelpers)
  set(QUADCOPTER_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/quadcopter)
  install(TARGETS quadcopter EXPORT quadcopterTargets)
  install(DIRECTORY include/quadcopter DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT quadcopterTargets NAMESPACE quadcopter:: DESTINATION ${QUADCOPTER_CMAKE_DIR})
  if(QUADCOPTER_HAS_CVODE AND NOT QUADCOPTER_SUNDIALS_FROM_WHEEL)  # a separate export set: loaded only where SUNDIALS is found again
    install(TARGETS quadcopter_cvode EXPORT quadcopterCvodeTargets)
    install(EXPORT quadcopterCvodeTargets NAMESPACE quadcopter:: DESTINATION ${QUADCOPTER_CMAKE_DIR})
  endif()
  configure_package_config_file(cmake/quadcopterConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/quadcopterConfig.cmake INSTALL_DESTINATION ${QUADCOPTER_CMAKE_DIR})
  # Header-only: the package fits any architecture.
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/quadcopterConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/quadcopterConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/quadcopterConfigVersion.cmake
          DESTINATION ${QUADCOPTER_CMAKE_DIR})
endif()
