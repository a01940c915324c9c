find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Build time (see "Build and install time" in the README): the engine's umbrella header is
# precompiled once for the whole executable (test_support.hpp); lqr() and the simulations of the
# scenario registry are compiled once, in compiled_once.cpp and compiled_once_more.cpp (compiled_once.hpp);
# the other sources in unity groups (below).
# Catch2's main is compiled once for both executables. The sources compiled alone are listed slowest first,
# so that ninja starts them first.

# Sanitizer builds: the tests, never the library target, every finding fatal. `make test` builds its
# tests once, under ASan+UBSan at -O1 with UBSan trapping (QUADCOPTER_SANITIZE_TRAP: a trap instruction
# per check instead of a call with its report; ASan prints the trap's stack, ASAN_OPTIONS=handle_sigill=1).
# Measured on test_lqr.cpp: plain -O1 104 s, ASan + trapping UBSan 170 s, ASan + reporting UBSan 250 s;
# at -O0 the compile is cheaper but the tests ran 50x slower (9 min, a 1e6-step test 224 s), and an
# object at another level does not help (the linker keeps one copy of each template, from any object).
# `make sanitize` builds them again with UBSan's reports, in its own directories. With "thread" only
# the sources that start threads are built (ThreadSanitizer slows the rest 5-15x and finds nothing in
# single-threaded code). -UNDEBUG: Eigen's own index and size assertions on, whatever the build type.
set(QUADCOPTER_SANITIZE "" CACHE STRING
    "Build the C++ tests with -fsanitize=<value>, e.g. address,undefined or thread (empty: off)")
set(QUADCOPTER_SANITIZE_OPT "-O1" CACHE STRING "Optimisation of the sanitized tests")
option(QUADCOPTER_SANITIZE_TRAP "UBSan traps instead of reporting (a third less compile time)" OFF)
add_library(quadcopter_test_sanitize INTERFACE)
if(QUADCOPTER_SANITIZE)
  target_compile_options(quadcopter_test_sanitize INTERFACE -fsanitize=${QUADCOPTER_SANITIZE}
                         -fno-sanitize-recover=all -fno-omit-frame-pointer -g1 -UNDEBUG
                         $<$<BOOL:${QUADCOPTER_SANITIZE_TRAP}>:-fsanitize-undefined-trap-on-error>)
  target_link_options(quadcopter_test_sanitize INTERFACE -fsanitize=${QUADCOPTER_SANITIZE})
  message(STATUS "quadcopter: C++ tests built with -fsanitize=${QUADCOPTER_SANITIZE} ${QUADCOPTER_SANITIZE_OPT}"
                 " (UBSan traps: ${QUADCOPTER_SANITIZE_TRAP})")
endif()
# The per-level batch tests (below) are not sanitized in the quick build (make test): ASan+UBSan triple
# their compile time, and test_batch.cpp checks the same batch engine's memory and undefined
# behaviour there; make sanitize builds them sanitized. Catch2's main is never instrumented.
add_library(quadcopter_test_sanitize_isa INTERFACE)
if(QUADCOPTER_SANITIZE AND NOT QUADCOPTER_SANITIZE_TRAP)
  target_link_libraries(quadcopter_test_sanitize_isa INTERFACE quadcopter_test_sanitize)
endif()

# The tests' own sources at -O1 without debug information in the optimised build types: they check
# numbers, not speed (benchmarks/ does), and -O2 -g cost about twice the compile time (the
# AutoDiff and simulate() templates) for runs that take seconds either way; sanitized, at
# QUADCOPTER_SANITIZE_OPT. The per-level batch tests are always optimised (quadcopter_test_opt_isa):
# they check that no level's code contracts a * b + c into an FMA, and GCC contracts only when it
# optimises.
add_library(quadcopter_test_opt INTERFACE)
add_library(quadcopter_test_opt_isa INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  if(QUADCOPTER_SANITIZE)
    target_compile_options(quadcopter_test_opt INTERFACE ${QUADCOPTER_SANITIZE_OPT})
    if(QUADCOPTER_SANITIZE_TRAP)  # not sanitized then (quadcopter_test_sanitize_isa)
      target_compile_options(quadcopter_test_opt_isa INTERFACE -O1 -g0)
    else()
      target_compile_options(quadcopter_test_opt_isa INTERFACE -O1)
    endif()
  elseif(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
    target_compile_options(quadcopter_test_opt INTERFACE -O1 -g0)
    target_compile_options(quadcopter_test_opt_isa INTERFACE -O1 -g0)
  endif()
endif()

add_library(quadcopter_test_main OBJECT main.cpp)
target_link_libraries(quadcopter_test_main PUBLIC Catch2::Catch2)
# No try/catch around each CHECK / REQUIRE (~12% of test_rk45.cpp's compile time): an unexpected
# exception still fails the test case, it is only reported at the test case instead of at the
# assertion. Must be the same in every source of an executable, hence PUBLIC.
target_compile_definitions(quadcopter_test_main PUBLIC CATCH_CONFIG_FAST_COMPILE)
# Catch2's runner needs neither optimisation nor debug information: 28 s -> 11 s.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(quadcopter_test_main PRIVATE -O0 -g0)
endif()

# Unity groups (QUADCOPTER_TEST_UNITY): the sources of a group are compiled as one unit, so each template
# they share (a model's derivative in double and in its autodiff scalar, Params' validation, Eigen's small
# solvers) is instantiated and compiled once per group instead of once per source: about half of the test
# objects' code was such copies. test_concept.cpp is in both executables (a source's group is a property
# of the file), so it stays a unit of its own. qct_unity_groups(target name source... name source...): a name is a word
# without ".cpp". The sources of a group must not define the same names in their anonymous namespaces.
option(QUADCOPTER_TEST_UNITY "Compile the C++ tests in unity groups (fewer, larger units: less total work)" ON)
# GROUP mode and TARGET_DIRECTORY need CMake 3.18 (older: each source alone).
set(qct_unity OFF)
if(QUADCOPTER_TEST_UNITY AND NOT CMAKE_VERSION VERSION_LESS 3.18)
  set(qct_unity ON)
endif()
function(qct_unity_groups target)
  if(NOT qct_unity)
    return()
  endif()
  get_target_property(sources ${target} SOURCES)
  set(group "")
  foreach(arg IN LISTS ARGN)
    if(NOT arg MATCHES "\\.cpp$")
      set(group ${arg})
    elseif(arg IN_LIST sources)
      set_source_files_properties(${arg} TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP ${group})
    endif()
  endforeach()
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
endfunction()

set(QCT_SOURCES
  compiled_once.cpp
  compiled_once_more.cpp
  test_quaternion.cpp
  test_aerodynamics.cpp
  test_control.cpp
  test_batch.cpp
  test_lqr.cpp
  test_rk45.cpp
  test_models.cpp
  test_scenarios.cpp
  test_instantiation.cpp
  test_linearize.cpp
  test_dual.cpp
  test_simulate.cpp
  test_integrate.cpp
  test_newton_euler.cpp
  test_motors.cpp
  test_se3.cpp
  test_alloc.cpp
  test_rotation.cpp
  test_rotors.cpp
  test_params.cpp
  test_concept.cpp
  test_wind.cpp
  test_sensors.cpp
  test_ground.cpp
  test_recorder.cpp)
if(QUADCOPTER_SANITIZE MATCHES "thread")
  set(QCT_SOURCES compiled_once.cpp test_batch.cpp test_alloc.cpp)  # the threads; what test_batch links to
  # (compiled_once.cpp: the first group of compiled_once.hpp, what test_batch.cpp runs)
endif()
add_executable(quadcopter_tests ${QCT_SOURCES})
target_link_libraries(quadcopter_tests PRIVATE quadcopter_test_main quadcopter::quadcopter quadcopter_warnings
                      Catch2::Catch2 quadcopter_test_sanitize quadcopter_test_opt)
target_precompile_headers(quadcopter_tests PRIVATE test_support.hpp)
qct_unity_groups(quadcopter_tests
  autodiff test_dual.cpp test_instantiation.cpp
  control test_control.cpp test_lqr.cpp test_scenarios.cpp test_se3.cpp test_sensors.cpp
  models test_models.cpp test_motors.cpp test_aerodynamics.cpp test_ground.cpp test_linearize.cpp test_recorder.cpp
  integrate test_rk45.cpp test_simulate.cpp test_quaternion.cpp test_integrate.cpp test_newton_euler.cpp test_wind.cpp
            test_params.cpp test_rotation.cpp test_rotors.cpp)
# Alone: compiled_once*.cpp (each defines its group before including compiled_once.hpp), test_batch.cpp and
# test_alloc.cpp (the ThreadSanitizer build's), test_concept.cpp (in both executables). Never in a unity unit,
# even under a global CMAKE_UNITY_BUILD.
set_source_files_properties(compiled_once.cpp compiled_once_more.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
if(qct_unity)  # every group sees compiled_once.hpp's extern declarations first, whichever of its sources includes it
  set_target_properties(quadcopter_tests PROPERTIES
                        UNITY_BUILD_CODE_BEFORE_INCLUDE "#include \"${CMAKE_CURRENT_SOURCE_DIR}/compiled_once.hpp\"")
endif()
catch_discover_tests(quadcopter_tests)

# The recorder's test alone, for quick iteration on include/quadcopter/export/ (cmake --build B --target
# quadcopter_recorder_tests): not built by default and not registered with ctest, where the same
# source runs inside quadcopter_tests.
add_executable(quadcopter_recorder_tests EXCLUDE_FROM_ALL test_recorder.cpp)
target_link_libraries(quadcopter_recorder_tests PRIVATE quadcopter_test_main quadcopter::quadcopter quadcopter_warnings
                      Catch2::Catch2 quadcopter_test_sanitize quadcopter_test_opt)

# SUNDIALS CVODE integrators: a separate executable, only when the optional target exists (the one
# above stays Eigen-only and checks that the CVODE methods then fail with a clear error).
if(TARGET quadcopter::cvode AND NOT QUADCOPTER_SANITIZE MATCHES "thread")
  add_executable(quadcopter_cvode_tests test_cvode.cpp test_closed_loop.cpp test_concept.cpp test_quaternion_cvode.cpp
                 test_with_wind.cpp test_erased_model.cpp)
  # test_erased_model.cpp: the Python bindings' erased model view, a header of their own
  target_include_directories(quadcopter_cvode_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/bindings)
  target_link_libraries(quadcopter_cvode_tests PRIVATE quadcopter_test_main quadcopter::cvode quadcopter_warnings
                        Catch2::Catch2 quadcopter_test_sanitize quadcopter_test_opt)
  qct_unity_groups(quadcopter_cvode_tests
    closed_loop test_closed_loop.cpp test_erased_model.cpp
    cvode test_cvode.cpp test_with_wind.cpp test_quaternion_cvode.cpp)
  catch_discover_tests(quadcopter_cvode_tests)
endif()

# The batch engine at each x86-64 level (test_batch_isa.cpp): one executable per level, every source
# of it (Catch2's main included) compiled with that level's flags, started through isa_launcher
# (baseline code), which skips it with exit code 77 where the CPU lacks the level. Plain add_test,
# not catch_discover_tests: discovery would run a wide executable at build time. The baseline run
# writes its results to QCT_BATCH_ISA_DIR for the wider ones to compare (fixture batch_isa_baseline).
# Not in the ThreadSanitizer build (it only builds the threaded sources).
if(NOT QUADCOPTER_SANITIZE MATCHES "thread")
  find_package(Threads REQUIRED)
  add_executable(quadcopter_isa_launcher isa_launcher.cpp)
  target_link_libraries(quadcopter_isa_launcher PRIVATE quadcopter::quadcopter quadcopter_warnings)
  set(qct_isa_dir ${CMAKE_CURRENT_BINARY_DIR}/batch_isa)
  file(MAKE_DIRECTORY ${qct_isa_dir})
  foreach(level baseline ${QUADCOPTER_ISA_LEVELS})
    add_library(qct_isa_main_${level} OBJECT main.cpp)
    target_link_libraries(qct_isa_main_${level} PUBLIC Catch2::Catch2)
    target_compile_definitions(qct_isa_main_${level} PUBLIC CATCH_CONFIG_FAST_COMPILE)
    target_compile_options(qct_isa_main_${level} PUBLIC ${QUADCOPTER_ISA_FLAGS_${level}})
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
      target_compile_options(qct_isa_main_${level} PRIVATE -O0 -g0)
    endif()
    add_executable(quadcopter_batch_isa_${level} test_batch_isa.cpp)
    target_link_libraries(quadcopter_batch_isa_${level} PRIVATE qct_isa_main_${level} quadcopter::quadcopter
                          quadcopter_warnings Threads::Threads quadcopter_test_sanitize_isa quadcopter_test_opt_isa)
    list(APPEND qct_whole_executable_tests batch_isa_${level})
    add_test(NAME batch_isa_${level}
             COMMAND quadcopter_isa_launcher ${level} $<TARGET_FILE:quadcopter_batch_isa_${level}>)
    set_tests_properties(batch_isa_${level} PROPERTIES SKIP_RETURN_CODE 77
                         ENVIRONMENT "QCT_BATCH_ISA_DIR=${qct_isa_dir};QCT_EXPECTED_ISA=${level}")
    if(level STREQUAL "baseline")
      set_tests_properties(batch_isa_${level} PROPERTIES FIXTURES_SETUP batch_isa_baseline)
    else()
      set_tests_properties(batch_isa_${level} PROPERTIES FIXTURES_REQUIRED batch_isa_baseline)
    endif()
  endforeach()
endif()

# Misuse that must not compile and must say why: a static_assert's one line, not a page of template
# errors (issue 32). Each source of compile_fail/ is an object never built with the rest; its test builds
# it with the tests' own flags and passes when the build fails with the expected message.
foreach(case motors_outside_wind)
  add_library(qct_compile_fail_${case} OBJECT EXCLUDE_FROM_ALL compile_fail/${case}.cpp)
  target_link_libraries(qct_compile_fail_${case} PRIVATE quadcopter::quadcopter)
  add_test(NAME compile_fail_${case}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target qct_compile_fail_${case})
  list(APPEND qct_whole_executable_tests compile_fail_${case})
endforeach()
set_tests_properties(compile_fail_motors_outside_wind PROPERTIES
                     PASS_REGULAR_EXPRESSION "wrong order: wrap the motors first and the wind outside")

# The README's C++ blocks compile, link and run (issue 32): readme_blocks.cmake turns them into one
# main() (the README's convention: the blocks continue one another). Umbrella header only, no scenario
# registry, so the source costs what its own simulate() calls cost: 60 s of g++ CPU under make test's
# ASan+UBSan at -O1 (73 s wall, -j1, the 2-core machine shared); it runs in 1 s. An exception or a
# sanitizer finding fails the test; the program checks nothing else (the other tests check the numbers).
if(NOT QUADCOPTER_SANITIZE MATCHES "thread")
  include(${CMAKE_CURRENT_SOURCE_DIR}/readme_blocks.cmake)
  qct_readme_cpp_blocks(${PROJECT_SOURCE_DIR}/README.md ${CMAKE_CURRENT_BINARY_DIR}/readme_cpp_blocks.cpp)
  add_executable(quadcopter_readme_cpp ${CMAKE_CURRENT_BINARY_DIR}/readme_cpp_blocks.cpp)
  target_link_libraries(quadcopter_readme_cpp PRIVATE quadcopter::quadcopter quadcopter_warnings
                        quadcopter_test_sanitize quadcopter_test_opt)
  # Documentation code names results it does not use again (xdot, cmd, ...): not worth a warning.
  target_compile_options(quadcopter_readme_cpp PRIVATE -Wno-unused-variable -Wno-unused-but-set-variable)
  add_test(NAME readme_cpp_blocks COMMAND quadcopter_readme_cpp)
  list(APPEND qct_whole_executable_tests readme_cpp_blocks)
endif()

# ctest must run every test case exactly once (a ';' in a name splits it into tests that run nothing).
set(catch_executables "$<TARGET_FILE:quadcopter_tests>")
if(TARGET quadcopter_cvode_tests)
  string(APPEND catch_executables "|$<TARGET_FILE:quadcopter_cvode_tests>")
endif()
# Tests that run a whole executable (the per-level batch tests) are not test cases of the list.
string(REPLACE ";" "|" qct_whole_executable_tests_bar "${qct_whole_executable_tests}")
add_test(NAME catch_discovery_complete
         COMMAND ${CMAKE_COMMAND} -DCTEST=${CMAKE_CTEST_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 "-DEXECUTABLES=${catch_executables}" -DSELF=catch_discovery_complete
                 "-DWHOLE=${qct_whole_executable_tests_bar}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_discovery.cmake)

