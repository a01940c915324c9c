#pragma once
// The batch engine's threads: a static partition of the work into shares, share 0 on the calling
// thread, the others on threads of their own, with the calling thread polling (progress, Ctrl-C)
// while it waits. Kept apart from batch/rollout.hpp, which only says what a share does.
//
// Robustness: every buffer is reserved before the first thread starts; a thread that cannot be
// created (std::system_error: thread or memory limits) does not abort the process: its share runs
// on the calling thread after its own, which gives the same results because shares never
// interact. An exception from the calling thread's share or from `poll` cancels the others
// (through `cancel`) and is rethrown once every thread has joined.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "isa.hpp"

namespace quadcopter::batch {
inline namespace QUADCOPTER_BATCH_ISA_NS {  // per-level symbols (batch/isa.hpp)

/// Starts a thread: std::thread's own constructor. A test passes one that throws instead.
struct SpawnThread {
  template <class Fn>
  std::thread operator()(Fn&& fn) const {
    return std::thread(std::forward<Fn>(fn));
  }
};

/// The most threads a batch uses: 4 per hardware thread (1 when unknown). More only add stacks
/// and scheduling, and a request of thousands would otherwise start them all.
inline int max_threads() noexcept {
  const unsigned hc = std::thread::hardware_concurrency();
  return 4 * (hc == 0 ? 1 : static_cast<int>(hc < 1024 ? hc : 1024));
}

/// Runs work(share, on_caller) for share = 0 .. n_shares - 1 and returns how many threads ran
/// them (the calling thread included). `poll()` is called every 2 ms once the calling thread has
/// done its shares, until the others finish; the calling thread wakes as soon as the last one
/// finishes (a condition variable, not a sleep: short batches stepped often, as an RL environment
/// does, would otherwise wait up to 2 ms a call). `cancel()` must make the other shares stop soon.
/// work on the other threads must not throw. `spawn(fn)` starts a thread running fn.
template <class Work, class Poll, class Cancel, class Spawn = SpawnThread>
int run_shares(int n_shares, Work&& work, Poll&& poll, Cancel&& cancel, Spawn&& spawn = Spawn{}) {
  std::vector<std::thread> pool;
  std::vector<int> orphaned;  // shares whose thread could not be started
  pool.reserve(static_cast<std::size_t>(n_shares > 1 ? n_shares - 1 : 0));      // may throw: nothing runs yet
  orphaned.reserve(static_cast<std::size_t>(n_shares > 1 ? n_shares - 1 : 0));
  std::mutex mutex;
  std::condition_variable done;
  int finished = 0;  // guarded by mutex
  for (int s = 1; s < n_shares; ++s) {
    try {
      pool.push_back(spawn([&work, &finished, &mutex, &done, s] {
        work(s, false);
        {
          const std::lock_guard<std::mutex> lock(mutex);
          ++finished;
        }
        done.notify_one();
      }));  // reserved: only spawn can throw, and then nothing was added
    } catch (...) {
      orphaned.push_back(s);  // reserved: cannot throw
    }
  }
  std::exception_ptr error;
  try {
    work(0, true);
    for (int s : orphaned) work(s, true);
    const int others = static_cast<int>(pool.size());
    std::unique_lock<std::mutex> lock(mutex);
    while (!done.wait_for(lock, std::chrono::milliseconds(2), [&] { return finished >= others; })) {
      lock.unlock();  // poll without the lock: it may take the GIL or throw
      poll();
      lock.lock();
    }
  } catch (...) {
    cancel();
    error = std::current_exception();
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return static_cast<int>(pool.size()) + 1;
}

}  // namespace QUADCOPTER_BATCH_ISA_NS
}  // namespace quadcopter::batch
