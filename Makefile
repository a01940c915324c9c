# quadcopter: the two commands a newcomer needs are `make demo` and `make test`.
# Every target installs what is missing first (Debian packages, a local .venv) and is incremental.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
BUILD := build
OUT ?= out
JOBS ?= 2
CMAKE_FLAGS ?=

.PHONY: all demo test test-cpp test-python test-install test-sb3 python wheel check-wheel bench stubs deps core-deps \
        system-deps configure clean sanitize sanitize-asan sanitize-tsan fuzz

all: test

## demo: run the papers' scenarios, write CSVs and figures under $(OUT)/, print the claims table
demo: python
	$(PY) -m quadcopter demo --out $(OUT)

## test: every C++ test (ctest), the install test (examples/ against the installed package), every Python test
test: test-cpp test-install test-python

deps: core-deps $(VENV)/.deps-stamp

core-deps:
	@tools/install-system-deps.sh core

system-deps:
	@tools/install-system-deps.sh test

$(VENV)/.deps-stamp: requirements-dev.txt | core-deps
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -r requirements-dev.txt
	@touch $@

# make test builds the C++ tests once, under AddressSanitizer + UndefinedBehaviorSanitizer at -O1 with
# UBSan trapping (tests/cpp/CMakeLists.txt: about 1.6 plain builds, where a plain build and a separate
# reporting one cost 3.4); TEST_SANITIZE= builds them plain.
TEST_SANITIZE ?= address,undefined,float-cast-overflow
# Configure every time (a no-op when nothing changed) so that CMAKE_FLAGS are never silently ignored.
configure: system-deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DQUADCOPTER_SANITIZE=$(TEST_SANITIZE) \
	  -DQUADCOPTER_SANITIZE_OPT=-O1 -DQUADCOPTER_SANITIZE_TRAP=ON $(CMAKE_FLAGS) > /dev/null

test-cpp: configure
	cmake --build $(BUILD) -j$(JOBS)
	$(SANITIZE_ENV) ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

## test-install: install the headers and CMake package, then build and run examples/cpp against it
test-install: configure
	cmake --install $(BUILD) --prefix $(BUILD)/install > /dev/null
	cmake -S examples/cpp -B $(BUILD)/example -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_PREFIX_PATH=$(abspath $(BUILD)/install) > /dev/null
	cmake --build $(BUILD)/example -j$(JOBS)
	$(BUILD)/example/hover_example
	$(BUILD)/example/flight_example
	$(BUILD)/example/sensed_wind_example

# The extension's CVODE: on x86-64 the sundials4py wheel's static CVODES (SUNDIALS 7), which the
# release wheel carries, so that make test tests the very wheel make wheel writes (the C++ tests
# build against Debian's SUNDIALS 6: both versions are tested); elsewhere the system's SUNDIALS.
SUNDIALS ?= $(if $(filter x86_64,$(shell uname -m)),wheel,auto)
# The registry's test-only model (src/bindings/registry_probe.hpp), which tests/python/test_registry.py
# flies through every layer; the module then carries the private class _core.RegistryProbe.
REGISTRY_PROBE ?= ON
WHEEL_RAW := build/wheel-raw
# The CMake that builds the extension: the system's (core-deps installs it), not PyPI's cmake that fmpy pulls
# into .venv (requirements-dev.txt), which scikit-build-core would otherwise prefer (and reconfigure with).
WHEEL_CMAKE ?= $(firstword $(wildcard /usr/bin/cmake /usr/local/bin/cmake) cmake)

## python: build the extension as a wheel and install it into .venv (incremental: build/python-*)
python: deps
	@rm -rf $(WHEEL_RAW)
	CMAKE_EXECUTABLE=$(WHEEL_CMAKE) $(PY) -m pip wheel -q --no-build-isolation --no-deps -w $(WHEEL_RAW) . \
	  -Ccmake.define.QUADCOPTER_SUNDIALS=$(SUNDIALS) -Ccmake.define.QUADCOPTER_REGISTRY_PROBE=$(REGISTRY_PROBE) \
	  -Ccmake.define.QUADCOPTER_KERNEL_LEVELS=all
	$(PY) -m pip install -q --no-deps --force-reinstall $(WHEEL_RAW)/quadcopter-*.whl

## wheel: the binary wheel in dist/, repaired by auditwheel to a manylinux tag (CVODE inside, static)
wheel: python
	@rm -rf dist
	PATH="$(abspath $(VENV))/bin:$$PATH" $(PY) -m auditwheel repair -w dist $(WHEEL_RAW)/quadcopter-*.whl
	@ls dist/

## check-wheel: dist/'s wheel in a fresh venv, with no compiler and no Debian Eigen/SUNDIALS (tools/check-wheel.sh)
check-wheel: wheel
	PYTHON=$(PYTHON) tools/check-wheel.sh

test-python: python
	$(PY) -m pytest -q -rs tests/python  # -rs: every skip with its reason

## test-sb3: the Stable-Baselines3 adapter's tests (tests/python/test_envs_sb3.py) with SB3 and torch installed
## into .venv. Not part of make test: PyPI's Linux torch pulls 3-4 GB of CUDA runtime wheels (3 min 40 s to
## install here), which CI's time budget does not hold; there the tests skip with that reason.
test-sb3: python
	$(PY) -m pip install -q -r requirements-sb3.txt
	$(PY) -m pytest -q -rs tests/python/test_envs_sb3.py

## sanitize: the C++ tests again under AddressSanitizer + UndefinedBehaviorSanitizer with UBSan's reports
## (build-asan/; make test's build traps instead) and the threaded ones under ThreadSanitizer (build-tsan/);
## any finding fails (tests/cpp/CMakeLists.txt). CI runs make test and sanitize-tsan.
SANITIZE_ENV := ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:strict_init_order=1:detect_stack_use_after_return=1:handle_sigill=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
sanitize: sanitize-asan sanitize-tsan

sanitize-asan: SANITIZER := address,undefined,float-cast-overflow
sanitize-tsan: SANITIZER := thread
sanitize-asan sanitize-tsan: sanitize-%: system-deps
	@cmake -S . -B build-$* -G Ninja -DCMAKE_BUILD_TYPE= -DQUADCOPTER_SANITIZE=$(SANITIZER) \
	  -DQUADCOPTER_INSTALL=OFF $(CMAKE_FLAGS) > /dev/null
	cmake --build build-$* -j$(JOBS)
	$(SANITIZE_ENV) ctest --test-dir build-$* --output-on-failure -j$(JOBS)

## fuzz: the atheris harness over the Python entry points (tests/fuzz), FUZZ_SECONDS long, from the
## committed seed corpus; fails on a crash, a hang (FUZZ_TIMEOUT s per input) or an undocumented exception
FUZZ_SECONDS ?= 120
FUZZ_TIMEOUT ?= 30
fuzz: python
	@mkdir -p $(BUILD)/fuzz-corpus
	$(PY) tests/fuzz/fuzz_entry_points.py -max_total_time=$(FUZZ_SECONDS) -timeout=$(FUZZ_TIMEOUT) \
	  -rss_limit_mb=4096 -artifact_prefix=$(BUILD)/fuzz- $(BUILD)/fuzz-corpus tests/fuzz/corpus

## bench: Release microbenchmarks (C++), the integrators on section 3 and the comparison with SciPy
## (benchmarks/python/compare_ivp.py needs the package in .venv), the batched engine against NumPy,
## numba, SciPy and RotorPy (benchmarks/python/compare.py, requirements-bench.txt); see benchmarks/README.md
bench: system-deps python
	$(PY) -m pip install -q -r requirements-bench.txt
	benchmarks/run.sh

## stubs: regenerate python/quadcopter/_core.pyi from the compiled module
stubs: python
	$(VENV)/bin/pybind11-stubgen quadcopter._core -o $(BUILD)/stubs
	cp $(BUILD)/stubs/quadcopter/_core.pyi python/quadcopter/_core.pyi

clean:
	rm -rf $(BUILD) build-release build-asan build-tsan $(OUT) dist
