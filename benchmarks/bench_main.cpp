// Catch2 v2 main for the microbenchmarks; the benchmarks themselves are in bench_core.cpp.
#define CATCH_CONFIG_MAIN
#define CATCH_CONFIG_ENABLE_BENCHMARKING
#include <catch2/catch.hpp>
