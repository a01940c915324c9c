// Counts heap allocations to prove that the hot paths (derivative, steps) never allocate.
#include <atomic>
#include <cstdlib>
#include <new>

#include <quadcopter/batch/rollout.hpp>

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

TEST_CASE("batch::rollout does not allocate once its threads run", "[alloc][batch]") {
  const int n = 40;
  std::vector<double> x0(12 * n, 0.1), omega(4 * n, 620.0), xf(12 * n), rec(12 * n * 11);
  quadcopter::batch::RolloutProblem<double> pb;
  pb.n = n;
  pb.x0 = x0.data();
  pb.omega = omega.data();
  for (int threads : {1, 2}) {
    quadcopter::batch::RolloutOptions opt;
    opt.steps = 200;
    opt.block_steps = 10;
    opt.record_every = 20;
    opt.threads = threads;
    long first = -1, last = -1;
    opt.progress = [&](std::int64_t, std::int64_t) {
      last = g_allocations.load();
      if (first < 0) first = last;
      return true;
    };
    CHECK(quadcopter::batch::rollout<double>(pb, opt, xf.data(), rec.data()).ok());
    CHECK(first >= 0);
    CHECK(last == first);
  }
}
