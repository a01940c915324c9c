# The compiled module quadcopter._core. pybind11 must be >= 2.12 (NumPy 2 support); it comes from
# PyPI through scikit-build-core's build requirements, never from Debian's 2.10.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.12 CONFIG REQUIRED)

# No link-time optimisation: pybind11 adds -flto to Release builds unless this is set, and the LTO
# link of the whole module re-optimises every translation unit in one serial job (minutes on a
# 2-core machine) for no gain here: each hot loop (batch kernels, simulate) sits in one unit.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
# The batched kernels once more per wide x86-64 level (include/quadcopter/batch/isa.hpp), each in a
# shared object of its own that batch/bind_batch.cpp opens at import only on a CPU that runs it
# (batch_kernels.hpp). The module itself stays baseline x86-64 (its copy of batch_kernels.cpp
# included). The ODR: a wide object is linked on its own, compiled with hidden visibility, and
# exports only its kernel table (batch_kernels.map), so none of its inline functions can replace the
# module's (tests/python/test_batch_isa.py checks the symbols, the disassembly and a run under qemu).
# EIGEN_MAX_ALIGN_BYTES=16 keeps Eigen's alignment, hence the interface types' layout, the baseline's.
# Defined before _core: ninja then starts these long compiles first, not last.
find_package(Threads REQUIRED)
# Which wide levels get kernels: `all` (a wheel for any machine: make python, make wheel) or `host`,
# those this machine's CPU runs (pyproject.toml's default for `pip install .`: a source build for
# this machine; on an AVX2-only CPU it skips the AVX-512 kernels, about 50 s of CPU, and runs as
# fast, the dispatch never choosing a level the CPU lacks). The baseline is always in the module.
set(QUADCOPTER_KERNEL_LEVELS all CACHE STRING "Wide x86-64 levels of the batched kernels: all or host")
set_property(CACHE QUADCOPTER_KERNEL_LEVELS PROPERTY STRINGS all host)
set(qcb_kernel_levels ${QUADCOPTER_ISA_LEVELS})
set(qcb_baseline_kernels ON)
if(QUADCOPTER_KERNEL_LEVELS STREQUAL "host" AND QUADCOPTER_ISA_LEVELS)
  try_run(qcb_levels_run qcb_levels_compiled ${CMAKE_CURRENT_BINARY_DIR}/cpu_levels
          ${PROJECT_SOURCE_DIR}/cmake/cpu_levels.cpp
          CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${PROJECT_SOURCE_DIR}/include" CXX_STANDARD 17
          RUN_OUTPUT_VARIABLE qcb_host_levels)
  if(qcb_levels_compiled AND qcb_levels_run EQUAL 0)
    set(qcb_kernel_levels ${qcb_host_levels})
    if(qcb_host_levels)
      # A CPU with a wider level never picks the baseline kernels (the widest it runs gives the same
      # bits), so a build for it skips them too: set_batch_isa("baseline") names why it is absent.
      set(qcb_baseline_kernels OFF)
      message(STATUS "quadcopter: batched kernels for ${qcb_host_levels} (QUADCOPTER_KERNEL_LEVELS=host)")
    else()
      message(STATUS "quadcopter: batched kernels for baseline (QUADCOPTER_KERNEL_LEVELS=host)")
    endif()
  else()
    message(STATUS "quadcopter: could not ask the CPU for its levels; building every level's kernels")
  endif()
elseif(NOT QUADCOPTER_KERNEL_LEVELS STREQUAL "all")
  message(FATAL_ERROR "QUADCOPTER_KERNEL_LEVELS must be all or host, got '${QUADCOPTER_KERNEL_LEVELS}'")
endif()
if(qcb_kernel_levels)
  foreach(level ${qcb_kernel_levels})
    add_library(_batch_${level} MODULE batch/batch_kernels.cpp)
    target_link_libraries(_batch_${level} PRIVATE quadcopter::quadcopter quadcopter_warnings Threads::Threads)
    target_include_directories(_batch_${level} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(_batch_${level} PRIVATE QUADCOPTER_KERNEL_ENTRY=quadcopter_batch_kernels_${level}
                               EIGEN_MAX_ALIGN_BYTES=16)
    target_compile_options(_batch_${level} PRIVATE ${QUADCOPTER_ISA_FLAGS_${level}})
    if(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
      target_compile_options(_batch_${level} PRIVATE -O3 ${QUADCOPTER_ISA_KERNEL_FLAGS})
    endif()
    set_target_properties(_batch_${level} PROPERTIES PREFIX "" SUFFIX ".so" CXX_VISIBILITY_PRESET hidden
                          VISIBILITY_INLINES_HIDDEN ON)
    target_link_options(_batch_${level} PRIVATE
                        "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/batch/batch_kernels.map" -Wl,--no-undefined)
    install(TARGETS _batch_${level} LIBRARY DESTINATION quadcopter)
  endforeach()
endif()

# The module in two object libraries, linked in this order: _core_hot, what runs per step of a run
# (simulate(), the models' derivatives and Jacobians, the controllers' compute(), the sensors'
# controller, the winds) at -O2, and _core_glue, the registration glue (arguments, classes,
# docstrings) at -O1, about a fifth less compile time. Where a glue unit and a hot unit both compile
# an inline function (a controller's compute(), a wind's value), the linker keeps the first copy, the
# hot one: the closed loops run as fast (README "Build and install time": the glue at -O1 with the
# controllers in it made them 25-45 % slower). The slowest sources first: ninja starts them in this
# order, so the long ones do not end up alone at the end of a 2-core build.
add_library(_core_hot OBJECT
  sim/bind_simulate_1.cpp
  sim/bind_simulate_0.cpp
  models/bind_models.cpp
  models/model_jacobians.cpp
  control/bind_control.cpp
  control/bind_controller.cpp
  control/bind_lqr.cpp
  control/bind_se3.cpp
  sensors/bind_sensors.cpp
  disturbance/bind_wind.cpp
  analysis/bind_analysis.cpp)
if(qcb_baseline_kernels)
  target_sources(_core_hot PRIVATE batch/batch_kernels.cpp)
endif()
add_library(_core_glue OBJECT
  sim/bind_sim.cpp
  control/bind_jounce.cpp
  models/bind_wind_field.cpp
  sim/bind_scenarios.cpp
  batch/bind_batch.cpp
  batch/bind_rollout.cpp
  batch/bind_envs.cpp
  models/bind_with_wind.cpp
  integrate/bind_integrate.cpp
  bind_params.cpp
  sim/bind_results.cpp
  export/bind_export.cpp
  module.cpp)
pybind11_add_module(_core $<TARGET_OBJECTS:_core_hot> $<TARGET_OBJECTS:_core_glue>)
# What every binding unit is compiled with: pybind11's module flags, and the same definitions
# everywhere (one ODR).
foreach(qcb_target _core_hot _core_glue)
  target_link_libraries(${qcb_target} PRIVATE pybind11::module)
  set_target_properties(${qcb_target} PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
  # The bind files sit in the folders of include/quadcopter/ they bind; the shared helpers at the top.
  target_include_directories(${qcb_target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${qcb_target} PRIVATE quadcopter::quadcopter quadcopter_warnings)
  target_compile_definitions(${qcb_target} PRIVATE QUADCOPTER_VERSION_INFO="${PROJECT_VERSION}")
  if(NOT qcb_baseline_kernels)
    target_compile_definitions(${qcb_target} PRIVATE QUADCOPTER_NO_BASELINE_KERNELS=1)
  endif()
  if(QUADCOPTER_ISA_LEVELS)
    target_compile_definitions(${qcb_target} PRIVATE QUADCOPTER_BATCH_DISPATCH=1)
  endif()
  # Every unit that reads the model list sees the same one (the wide kernels' tables included).
  if(QUADCOPTER_REGISTRY_PROBE)
    target_compile_definitions(${qcb_target} PRIVATE QUADCOPTER_REGISTRY_PROBE=1)
  endif()
endforeach()
# The registration sources compiled as unity units (one per library): alone each spends most of its time
# parsing the same headers (pybind11, Eigen, the engine) and instantiating the same casters and inline
# functions. The heavy sources (the simulate parts, the Jacobians, the models, the analysis and kernels
# with their own -O) stay units of their own.
if(NOT CMAKE_VERSION VERSION_LESS 3.18)
  set_target_properties(_core_hot PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set_source_files_properties(control/bind_control.cpp control/bind_controller.cpp control/bind_lqr.cpp
                              control/bind_se3.cpp sensors/bind_sensors.cpp disturbance/bind_wind.cpp
                              PROPERTIES UNITY_GROUP registration)
  set_target_properties(_core_glue PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
endif()
# No precompiled header: measured alone on the 2-core machine, precompiling common.hpp, bound_models.hpp
# and sim/bind_simulate.hpp saved about 3 s of a 70 s unity unit and nothing of a simulate part, and
# took 17 s to build itself (README "Build and install time").
# Optimisation by what each source holds, for a fast install: -O2 for the module (the simulate()
# loops lose nothing measurable to -O3: README "Build and install time"), -O3 kept for the batched
# kernels, -O1 for the linear analysis (12 x 12 decompositions, run once per design; their Eigen
# templates are a third of the module's compile time at -O3). Only where the build type optimises.
# The registration glue at -O1: _core_glue above.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
  target_compile_options(_core_hot PRIVATE -O2)
  target_compile_options(_core_glue PRIVATE -O1)
  set_source_files_properties(batch/batch_kernels.cpp PROPERTIES COMPILE_OPTIONS -O3)
  set_source_files_properties(analysis/bind_analysis.cpp PROPERTIES COMPILE_OPTIONS -O1)
endif()
target_link_libraries(_core PRIVATE quadcopter::quadcopter ${CMAKE_DL_LIBS})
foreach(level ${qcb_kernel_levels})
  add_dependencies(_core _batch_${level})
endforeach()
# SUNDIALS CVODE when the build found it: quadcopter::cvode defines QUADCOPTER_HAS_CVODE for every
# source of the module, so all of them see the same simulate(). Without it, quadcopter.HAS_CVODE is
# False and the cvode methods raise ValueError.
if(TARGET quadcopter::cvode)
  target_link_libraries(_core PRIVATE quadcopter::cvode)
  # The object libraries compile with its definitions and SUNDIALS' headers, not its source (the
  # sundials4py wheel's hooks, cmake/dependencies.cmake), which _core compiles and links once.
  foreach(qcb_target _core_hot _core_glue)
    target_compile_definitions(${qcb_target} PRIVATE $<TARGET_PROPERTY:quadcopter_cvode,INTERFACE_COMPILE_DEFINITIONS>)
    target_link_libraries(${qcb_target} PRIVATE ${_qc_sundials_libs})
  endforeach()
endif()
if(QUADCOPTER_REGISTRY_PROBE)
  foreach(level ${qcb_kernel_levels})
    target_compile_definitions(_batch_${level} PRIVATE QUADCOPTER_REGISTRY_PROBE=1)
  endforeach()
endif()
install(TARGETS _core LIBRARY DESTINATION quadcopter)
# The engine's headers inside the package (quadcopter/include): quadcopter.fmu compiles the very model the
# extension was built from into an FMU (python/quadcopter/fmu), on the user's machine. A component of its own
# so that `cmake --install ... --component python_headers` checks the rule without building anything.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/quadcopter DESTINATION quadcopter/include COMPONENT python_headers)
# One compile per core: Ninja's default runs cores + 2 at once (3 on a 2-core machine), and these
# units are long and memory-hungry; one per core built the module about 20 s sooner there (README
# "Build and install time"). A job pool of the extension's own targets, so it also caps a larger -j.
if(CMAKE_GENERATOR MATCHES "Ninja")
  cmake_host_system_information(RESULT qcb_cores QUERY NUMBER_OF_LOGICAL_CORES)
  if(qcb_cores GREATER 0)
    set_property(GLOBAL APPEND PROPERTY JOB_POOLS quadcopter_compile=${qcb_cores})
    set_property(TARGET _core _core_hot _core_glue PROPERTY JOB_POOL_COMPILE quadcopter_compile)
    foreach(level ${qcb_kernel_levels})
      set_property(TARGET _batch_${level} PROPERTY JOB_POOL_COMPILE quadcopter_compile)
    endforeach()
  endif()
endif()
