# Eigen and SUNDIALS for the quadcopter targets. The system's come first (Debian's libeigen3-dev and
# libsundials-dev: what `make test` builds against); a pip build on a machine without them takes both
# from PyPI instead, so that `pip install .` needs only Python and a C++ compiler:
#   Eigen     the cmeel-eigen wheel (a build requirement in pyproject.toml): its headers and
#             Eigen3Config.cmake under <site-packages>/cmeel.prefix;
#   SUNDIALS  the official sundials4py wheel's static, position-independent CVODES libraries, headers
#             and SUNDIALSConfig.cmake, downloaded once at its pinned SHA-256 (its wheels are CPython
#             3.12+ only, so pip could not install it as a requirement on 3.11; CMake only unpacks it).
# QUADCOPTER_SUNDIALS chooses: auto (the system's, else the wheel's for the Python extension), system,
# wheel (a release wheel: no system library may be linked) or off.

# ---- Eigen
find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT Eigen3_FOUND)
  # cmeel.prefix next to any prefix CMake was given (scikit-build-core passes the build environment's
  # site-packages) or on the Python interpreter's sys.path (pip's isolated build environments).
  set(_qc_cmeel_hints "")
  set(_qc_prefixes ${CMAKE_PREFIX_PATH})
  if(DEFINED ENV{CMAKE_PREFIX_PATH})
    string(REPLACE ":" ";" _qc_env_prefixes "$ENV{CMAKE_PREFIX_PATH}")
    list(APPEND _qc_prefixes ${_qc_env_prefixes})
  endif()
  foreach(_qc_prefix IN LISTS _qc_prefixes)
    if(EXISTS "${_qc_prefix}/cmeel.prefix")
      list(APPEND _qc_cmeel_hints "${_qc_prefix}/cmeel.prefix")
    endif()
  endforeach()
  if(NOT Python_EXECUTABLE)
    find_package(Python 3.9 QUIET COMPONENTS Interpreter)
  endif()
  if(Python_EXECUTABLE)
    execute_process(
      COMMAND "${Python_EXECUTABLE}" -c
              "import os, sys; print(';'.join(os.path.join(p, 'cmeel.prefix') for p in sys.path if os.path.isdir(os.path.join(p, 'cmeel.prefix'))))"
      OUTPUT_VARIABLE _qc_py_hints OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    list(APPEND _qc_cmeel_hints ${_qc_py_hints})
  endif()
  find_package(Eigen3 3.3 NO_MODULE HINTS ${_qc_cmeel_hints})
  if(NOT Eigen3_FOUND)
    message(FATAL_ERROR "quadcopter: Eigen 3.3+ not found. Install Debian's libeigen3-dev, or `pip install "
                        "cmeel-eigen` into the Python that builds this (pip install . does it), or pass "
                        "-DEigen3_DIR=<folder of Eigen3Config.cmake>.")
  endif()
  message(STATUS "quadcopter: Eigen ${Eigen3_VERSION} from ${Eigen3_DIR}")
endif()

# ---- SUNDIALS (CVODE, or CVODES, whose forward API is CVODE's)
set(QUADCOPTER_SUNDIALS "auto" CACHE STRING
    "Where CVODE comes from: auto (the system's SUNDIALS >= 6, else the sundials4py wheel's for the Python extension), system, wheel, off")
set_property(CACHE QUADCOPTER_SUNDIALS PROPERTY STRINGS auto system wheel off)
set(QUADCOPTER_SUNDIALS_WHEEL "" CACHE FILEPATH
    "A local sundials4py 7.9.0 manylinux x86_64 wheel (for offline builds); empty: downloaded from PyPI")
if(NOT QUADCOPTER_WITH_CVODE)
  set(QUADCOPTER_SUNDIALS off)
endif()

set(QUADCOPTER_HAS_CVODE OFF)
set(QUADCOPTER_SUNDIALS_FROM_WHEEL OFF)
set(_qc_sundials_cvode_components cvode nvecserial sunmatrixdense sunlinsoldense)
set(_qc_wheel_dir "${CMAKE_BINARY_DIR}/_deps/sundials4py-7.9.0")
if(QUADCOPTER_SUNDIALS MATCHES "^(auto|system)$")
  if(SUNDIALS_DIR MATCHES "/_deps/sundials4py-")  # a build directory switched from the wheel's copy
    unset(SUNDIALS_DIR CACHE)
  endif()
  find_package(SUNDIALS CONFIG QUIET COMPONENTS ${_qc_sundials_cvode_components})
  if(SUNDIALS_FOUND AND SUNDIALS_VERSION VERSION_GREATER_EQUAL 6)
    set(QUADCOPTER_HAS_CVODE ON)
    set(_qc_sundials_libs SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
  elseif(QUADCOPTER_SUNDIALS STREQUAL "system")
    message(FATAL_ERROR "quadcopter: QUADCOPTER_SUNDIALS=system but SUNDIALS >= 6 with CVODE was not found "
                        "(install libsundials-dev)")
  endif()
endif()

# The wheel: for the Python extension in auto mode (its libraries need src/sundials/sundials4py_hooks.cpp).
if(NOT QUADCOPTER_HAS_CVODE AND (QUADCOPTER_SUNDIALS STREQUAL "wheel" OR
                                 (QUADCOPTER_SUNDIALS STREQUAL "auto" AND QUADCOPTER_BUILD_PYTHON)))
  set(_qc_wheel_name "sundials4py-7.9.0-cp312-abi3-manylinux_2_27_x86_64.manylinux_2_28_x86_64.whl")
  set(_qc_wheel_url "https://files.pythonhosted.org/packages/70/ac/60d33638dde7d22aa80e62199db5e555727f2fd0115b1729901d5064dae9/${_qc_wheel_name}")
  set(_qc_wheel_sha256 "695cb4f356b451c65175ce67dff41240e79bc50d93a996896f5010c51bfa3a0d")
  if(NOT (CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$"))
    set(_qc_wheel_problem "sundials4py ships static libraries for Linux x86-64 only")
  elseif(CMAKE_VERSION VERSION_LESS 3.18)
    set(_qc_wheel_problem "unpacking the wheel needs CMake >= 3.18")
  else()
    set(_qc_wheel_problem "")
    if(NOT EXISTS "${_qc_wheel_dir}/lib64/cmake/sundials/SUNDIALSConfig.cmake")
      set(_qc_wheel "${QUADCOPTER_SUNDIALS_WHEEL}")
      if(NOT _qc_wheel)
        set(_qc_wheel "${CMAKE_BINARY_DIR}/_deps/${_qc_wheel_name}")
        if(NOT EXISTS "${_qc_wheel}")
          message(STATUS "quadcopter: downloading ${_qc_wheel_name} (SUNDIALS' CVODES, 15 MB) from PyPI")
          file(DOWNLOAD "${_qc_wheel_url}" "${_qc_wheel}.part" EXPECTED_HASH SHA256=${_qc_wheel_sha256}
               TLS_VERIFY ON STATUS _qc_status)
          list(GET _qc_status 0 _qc_code)
          if(_qc_code EQUAL 0)
            file(RENAME "${_qc_wheel}.part" "${_qc_wheel}")
          else()
            file(REMOVE "${_qc_wheel}.part")
            set(_qc_wheel_problem "downloading ${_qc_wheel_url} failed: ${_qc_status}")
          endif()
        endif()
      else()
        file(SHA256 "${_qc_wheel}" _qc_have)
        if(NOT _qc_have STREQUAL _qc_wheel_sha256)
          set(_qc_wheel_problem "${_qc_wheel} is not ${_qc_wheel_name} (SHA-256 ${_qc_have})")
        endif()
      endif()
      if(NOT _qc_wheel_problem)
        file(ARCHIVE_EXTRACT INPUT "${_qc_wheel}" DESTINATION "${_qc_wheel_dir}" PATTERNS "include/*" "lib64/*")
      endif()
    endif()
  endif()
  if(NOT _qc_wheel_problem)
    # The wheel's copy, whatever a system SUNDIALS_DIR the cache may hold from another configuration.
    set(SUNDIALS_DIR "${_qc_wheel_dir}/lib64/cmake/sundials" CACHE PATH "SUNDIALS' CMake package" FORCE)
    find_package(SUNDIALS 7 CONFIG COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense
                 PATHS "${_qc_wheel_dir}/lib64/cmake/sundials" NO_DEFAULT_PATH)
    if(SUNDIALS_FOUND)
      set(QUADCOPTER_HAS_CVODE ON)
      set(QUADCOPTER_SUNDIALS_FROM_WHEEL ON)
      set(_qc_sundials_libs SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
    else()
      set(_qc_wheel_problem "its SUNDIALSConfig.cmake did not load")
    endif()
  endif()
  if(_qc_wheel_problem AND QUADCOPTER_SUNDIALS STREQUAL "wheel")
    message(FATAL_ERROR "quadcopter: QUADCOPTER_SUNDIALS=wheel: ${_qc_wheel_problem}")
  elseif(_qc_wheel_problem)
    message(WARNING "quadcopter: no system SUNDIALS and the sundials4py wheel cannot serve: ${_qc_wheel_problem}")
  endif()
endif()

if(QUADCOPTER_HAS_CVODE)
  add_library(quadcopter_cvode INTERFACE)
  add_library(quadcopter::cvode ALIAS quadcopter_cvode)
  set_target_properties(quadcopter_cvode PROPERTIES EXPORT_NAME cvode)
  target_link_libraries(quadcopter_cvode INTERFACE quadcopter ${_qc_sundials_libs})
  target_compile_definitions(quadcopter_cvode INTERFACE QUADCOPTER_HAS_CVODE=1)
  if(QUADCOPTER_SUNDIALS_FROM_WHEEL)
    # CVODES: the same forward API as CVODE, under <cvodes/cvodes.h> (integrate/cvode.hpp).
    target_compile_definitions(quadcopter_cvode INTERFACE QUADCOPTER_CVODES=1)
    target_sources(quadcopter_cvode INTERFACE "${CMAKE_CURRENT_LIST_DIR}/../src/sundials/sundials4py_hooks.cpp")
    # Static SUNDIALS stays private to the module that links it (no symbol of it exported).
    target_link_options(quadcopter_cvode INTERFACE "-Wl,--exclude-libs,ALL")
    message(STATUS "quadcopter: SUNDIALS ${SUNDIALS_VERSION} (CVODES, static) from the sundials4py wheel: "
                   "CVODE integrators enabled")
  else()
    message(STATUS "quadcopter: SUNDIALS ${SUNDIALS_VERSION} found: CVODE integrators enabled (target quadcopter::cvode)")
  endif()
elseif(QUADCOPTER_SUNDIALS STREQUAL "off")
  message(STATUS "quadcopter: QUADCOPTER_SUNDIALS=off: building without the CVODE integrators")
else()
  message(STATUS "quadcopter: SUNDIALS >= 6 (CVODE) not found: building WITHOUT the CVODE integrators; "
                 "methods cvode-bdf / cvode-adams will raise an error (install libsundials-dev to enable them)")
endif()
