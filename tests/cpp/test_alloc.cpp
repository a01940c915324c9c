// Counts heap allocations to prove that the hot paths (derivative, steps) never allocate.
#include "counting_new.hpp"
#include "test_support.hpp"

using namespace qct;

TEST_CASE("derivative, euler_step and rk4_step do not allocate", "[alloc]") {
  const NewtonEuler<double> md;
  const NewtonEuler<float> mf(Params<double>{}.cast<float>());
  State x = generic_state();
  quadcopter::StateVector<float> xf = x.cast<float>();
  const Input u(630, 605, 612, 640);
  const quadcopter::RotorSpeeds<float> uf = u.cast<float>();
  const long before = qct_alloc::count.load();
  for (int i = 0; i < 100; ++i) {
    x = quadcopter::rk4_step(md, x, u, 1e-4);
    x = quadcopter::euler_step(md, x, u, 1e-4);
    x += 1e-9 * md.derivative(x, u);
    xf = quadcopter::rk4_step(mf, xf, uf, 1e-4f);
  }
  CHECK(qct_alloc::count.load() - before == 0);
  CHECK(x.allFinite());
}

/// The allocation counter for tests in other translation units (test_batch.cpp).
long qct_allocation_count() { return qct_alloc::count.load(); }
