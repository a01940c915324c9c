// Counts heap allocations to prove that the hot paths (derivative, steps) never allocate.
#include <atomic>
#include <cstdlib>
#include <new>

#include "test_support.hpp"

namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace qct;

TEST_CASE("derivative, euler_step and rk4_step do not allocate", "[alloc]") {
  const NewtonEuler<double> md;
  const NewtonEuler<float> mf(Params<double>{}.cast<float>());
  State x = generic_state();
  quadcopter::StateVector<float> xf = x.cast<float>();
  const Input u(630, 605, 612, 640);
  const quadcopter::RotorSpeeds<float> uf = u.cast<float>();
  const long before = g_allocations.load();
  for (int i = 0; i < 100; ++i) {
    x = quadcopter::rk4_step(md, x, u, 1e-4);
    x = quadcopter::euler_step(md, x, u, 1e-4);
    x += 1e-9 * md.derivative(x, u);
    xf = quadcopter::rk4_step(mf, xf, uf, 1e-4f);
  }
  CHECK(g_allocations.load() - before == 0);
  CHECK(x.allFinite());
}

/// The allocation counter for tests in other translation units (test_batch.cpp).
long qct_allocation_count() { return g_allocations.load(); }
