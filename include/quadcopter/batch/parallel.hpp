#pragma once
// The batch engine's threads: a static partition of the work into shares, share 0 on the calling
// thread, the others on threads of their own, with the calling thread polling (progress, Ctrl-C)
// while it waits (run_shares: rollout.hpp); or, for short calls made often (env.hpp), on the
// process's persistent WorkerPool (run_shares_pooled). Kept apart from batch/rollout.hpp, which only
// says what a share does.
//
// Robustness: every buffer is reserved before the first thread starts; a thread that cannot be
// created (std::system_error: thread or memory limits) does not abort the process: its share runs
// on the calling thread after its own, which gives the same results because shares never
// interact. An exception from the calling thread's share or from `poll` cancels the others
// (through `cancel`) and is rethrown once every thread has joined.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>
#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#endif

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

/// Worker threads kept between calls, for work cut into many short calls (batch/env.hpp: one action
/// of N environments, a few hundred microseconds; starting and joining a thread per call cost 60-85 us
/// of it on the development machine). After its share a worker spins up to kSpinMicroseconds for the
/// next call before it sleeps (waking a sleeping thread took about as long as a share there). One pool per kernel level, started on first use and never
/// destroyed (its idle workers end with the process; a destructor at exit could wait on them). A
/// forked child, whose copy of the pool has no threads, starts its own. A call made while another
/// thread uses the pool runs on threads of its own (run_shares), so concurrent callers never wait on
/// each other's work.
class WorkerPool {
 public:
  /// The process's pool (a new one after a fork).
  static WorkerPool& instance() {
    static std::mutex guard;
    static WorkerPool* pool = nullptr;
    const std::lock_guard<std::mutex> lock(guard);
    if (!pool || pool->pid_ != current_pid()) pool = new WorkerPool();  // the old one: a fork's stale copy
    return *pool;
  }

  /// Runs work(share) for share = 0 .. n_shares - 1 on the calling thread and up to n_shares - 1
  /// workers (each share once, on whichever thread is free; shares never interact, so the results
  /// do not depend on which), and returns how many threads took part at most. An exception from a
  /// share is rethrown here once every share has finished. Returns 0 without running anything when
  /// another call holds the pool: the caller then runs the shares otherwise.
  template <class Work>
  int try_run(int n_shares, Work& work) {
    std::unique_lock<std::mutex> owner(owner_, std::try_to_lock);
    if (!owner.owns_lock()) return 0;
    grow(n_shares - 1);
    std::unique_lock<std::mutex> lock(mutex_);
    ctx_ = &work;
    call_ = [](void* w, int share) { (*static_cast<Work*>(w))(share); };
    next_ = 0;
    n_ = n_shares;
    remaining_.store(n_shares, std::memory_order_relaxed);
    error_ = nullptr;
    gen_.fetch_add(1, std::memory_order_release);
    const int helpers = std::min(static_cast<int>(workers_.size()), n_shares - 1);
    lock.unlock();
    if (helpers > 0) work_ready_.notify_all();
    lock.lock();
    take_shares(lock);
    lock.unlock();
    spin_until([this] { return remaining_.load(std::memory_order_acquire) == 0; });
    lock.lock();
    all_done_.wait(lock, [this] { return remaining_.load(std::memory_order_relaxed) == 0; });
    n_ = 0;
    ctx_ = nullptr;
    if (error_) std::rethrow_exception(error_);
    return helpers + 1;
  }

 private:
  WorkerPool() : pid_(current_pid()) {}

  static long current_pid() noexcept {
#if defined(__unix__) || defined(__APPLE__)
    return static_cast<long>(::getpid());
#else
    return 0;
#endif
  }

  // Starts workers up to `want` (at most max_threads() - 1); a thread the system refuses is not retried
  // this call, and its shares run on the threads that exist.
  void grow(int want) {
    want = std::min(want, max_threads() - 1);
    while (static_cast<int>(workers_.size()) < want) {
      try {
        workers_.emplace_back([this] { serve(); });
      } catch (...) {
        return;
      }
    }
  }

  // With mutex_ held: runs the shares left (each outside the lock) until none is.
  void take_shares(std::unique_lock<std::mutex>& lock) {
    while (next_ < n_) {
      const int share = next_++;
      void* ctx = ctx_;
      void (*call)(void*, int) = call_;
      lock.unlock();
      std::exception_ptr e;
      try {
        call(ctx, share);
      } catch (...) {
        e = std::current_exception();
      }
      lock.lock();
      if (e && !error_) error_ = e;
      if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) all_done_.notify_one();
    }
  }

  // Waits for ready() a little before the caller blocks on a condition variable: a call's shares are
  // tens of microseconds, as long as waking a blocked thread takes on a virtual machine.
  template <class Ready>
  static void spin_until(const Ready& ready) noexcept {
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(kSpinMicroseconds);
    while (!ready() && std::chrono::steady_clock::now() < until) std::this_thread::yield();
  }

  void serve() {
    unsigned seen = 0;
    for (;;) {
      spin_until([&] { return gen_.load(std::memory_order_acquire) != seen; });
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [&] { return gen_.load(std::memory_order_relaxed) != seen; });
      seen = gen_.load(std::memory_order_relaxed);
      take_shares(lock);
    }
  }

  static constexpr int kSpinMicroseconds = 200;

  const long pid_;
  std::mutex owner_;  // held by the call using the pool
  std::mutex mutex_;  // guards everything below
  std::condition_variable work_ready_, all_done_;
  std::vector<std::thread> workers_;  // only the owner adds to it
  void* ctx_ = nullptr;
  void (*call_)(void*, int) = nullptr;
  int next_ = 0, n_ = 0;
  std::atomic<int> remaining_{0};  // changed under mutex_; read without it while spinning
  std::atomic<unsigned> gen_{0};   // jobs posted (under mutex_)
  std::exception_ptr error_;
};

/// run_shares for short, frequent calls: the shares on the calling thread and the process's
/// WorkerPool (threads started once), or, while another call holds the pool, on threads of their
/// own. work(share) must not poll or cancel (the pooled calls have neither); returns the threads used.
template <class Work>
int run_shares_pooled(int n_shares, Work&& work) {
  if (n_shares <= 1) {
    if (n_shares == 1) work(0);
    return 1;
  }
  auto share = [&work](int s) { work(s); };
  if (const int used = WorkerPool::instance().try_run(n_shares, share)) return used;
  return run_shares(n_shares, [&work](int s, bool) { work(s); }, [] {}, [] {});
}

}  // namespace QUADCOPTER_BATCH_ISA_NS
}  // namespace quadcopter::batch
