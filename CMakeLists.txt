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
option(QUADCOPTER_INSTALL "Generate install rules" ${QUADCOPTER_IS_TOP_LEVEL})

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(quadcopter INTERFACE)
add_library(quadcopter::quadcopter ALIAS quadcopter)
target_include_directories(quadcopter INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(quadcopter INTERFACE Eigen3::Eigen)
target_compile_features(quadcopter INTERFACE cxx_std_17)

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
  configure_package_config_file(cmake/quadcopterConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/quadcopterConfig.cmake INSTALL_DESTINATION ${QUADCOPTER_CMAKE_DIR})
  # Header-only: the package fits any architecture.
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/quadcopterConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/quadcopterConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/quadcopterConfigVersion.cmake
          DESTINATION ${QUADCOPTER_CMAKE_DIR})
endif()
