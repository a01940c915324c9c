find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_executable(quadcopter_tests
  main.cpp
  test_params.cpp
  test_rotation.cpp
  test_rotors.cpp
  test_newton_euler.cpp
  test_integrate.cpp
  test_simulate.cpp
  test_instantiation.cpp
  test_alloc.cpp
  test_scenarios.cpp
  test_linearize.cpp
  test_models.cpp
  test_lqr.cpp
  test_rk45.cpp
  test_control.cpp
  test_batch.cpp
  test_concept.cpp)
target_link_libraries(quadcopter_tests PRIVATE quadcopter::quadcopter quadcopter_warnings Catch2::Catch2)
catch_discover_tests(quadcopter_tests)

# SUNDIALS CVODE integrators: a separate executable, only when the optional target exists (the one
# above stays Eigen-only and checks that the CVODE methods then fail with a clear error).
if(TARGET quadcopter::cvode)
  add_executable(quadcopter_cvode_tests main.cpp test_cvode.cpp test_concept.cpp)
  target_link_libraries(quadcopter_cvode_tests PRIVATE quadcopter::cvode quadcopter_warnings Catch2::Catch2)
  catch_discover_tests(quadcopter_cvode_tests)
endif()
