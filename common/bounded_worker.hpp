#pragma once
// A thread of its own that handles items in the order they were pushed, at most `depth` of them
// waiting: the caller hands work off its critical path (the coupler's record, a side's record
// copies) and waits only when the worker is that far behind. A handler that throws stops the
// worker: what was queued is dropped (later items would leave a gap), and push() and drain()
// rethrow the failure. The destructor handles what is still queued, then joins.
//
// With `recycle`, up to `depth` handled items are kept for push_copy() to assign into, so that
// items holding large buffers (field samples) cost no allocation once the worker is warm.
//
// With Placement::off_callers_cpu the worker may run on any CPU it was started with (its
// creator's), except the one the caller pushes from. A solver that hands its samples off goes on
// computing; woken onto its CPU while the other cores are busy, the worker would take that CPU from
// it until its sends block. Measured on 2 cores (bench/coupling_overhead, 20,000 beads, recorded
// every step): the DEM's two hand-offs a step cost it 0.10-0.15 s of 300 steps, and 0.03-0.05 s
// kept off its CPU.
#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace coflux {

enum class Placement { any, off_callers_cpu };

template <class T>
class BoundedWorker {
 public:
  BoundedWorker(size_t depth, std::function<void(T&)> handle, bool recycle = false,
                Placement placement = Placement::any)
      : depth_(depth),
        recycle_(recycle),
        off_callers_cpu_(placement == Placement::off_callers_cpu),
        handle_(std::move(handle)),
        thread_([this] { work(); }) {}
  ~BoundedWorker() {
    {
      std::lock_guard lock(m_);
      stopping_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }
  BoundedWorker(const BoundedWorker&) = delete;
  BoundedWorker& operator=(const BoundedWorker&) = delete;

  void push(T item) {
    std::unique_lock lock = wait_for_room();
    queue_.push_back(std::move(item));
    lock.unlock();
    changed_.notify_all();
  }

  void push_copy(const T& item) {
    std::unique_lock lock = wait_for_room();
    T slot;
    if (!spare_.empty()) {
      slot = std::move(spare_.back());
      spare_.pop_back();
    }
    lock.unlock();
    slot = item;  // into the spare's buffers
    lock.lock();
    queue_.push_back(std::move(slot));
    lock.unlock();
    changed_.notify_all();
  }

  // As push_copy, without the copy when a handled item is spare: `item` goes to the queue and gets
  // the spare's buffers back, holding what that earlier item held. For a caller that overwrites
  // its item before every push (a side's record copies, megabytes a step for a large bed).
  void push_swap(T& item) {
    std::unique_lock lock = wait_for_room();
    if (spare_.empty()) {
      lock.unlock();
      push_copy(item);
      return;
    }
    T slot = std::move(spare_.back());
    spare_.pop_back();
    std::swap(slot, item);
    queue_.push_back(std::move(slot));
    lock.unlock();
    changed_.notify_all();
  }

  // Returns once every pushed item is handled.
  void drain() {
    std::unique_lock lock(m_);
    changed_.wait(lock, [&] { return (queue_.empty() && !busy_) || failure_; });
    if (failure_) std::rethrow_exception(failure_);
  }

  // The worker's time in the handler (the callers time their own waits).
  double busy_s() const {
    std::lock_guard lock(m_);
    return busy_s_;
  }

 private:
  static double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // Called by the pushing thread only; one system call when that thread changed CPU. The worker
  // keeps to the CPUs it started with (its creator's), less the pusher's.
  void keep_off_callers_cpu() {
    if (!off_callers_cpu_) return;
    const int cpu = sched_getcpu();
    if (cpu < 0 || cpu == avoided_cpu_) return;
    if (avoided_cpu_ == -1 &&
        pthread_getaffinity_np(thread_.native_handle(), sizeof(started_on_), &started_on_) != 0) {
      avoided_cpu_ = -2;  // cannot tell: left where the kernel puts it
      return;
    }
    if (avoided_cpu_ == -2) return;
    cpu_set_t others = started_on_;
    CPU_CLR(cpu, &others);
    if (CPU_COUNT(&others) == 0) return;
    if (pthread_setaffinity_np(thread_.native_handle(), sizeof(others), &others) == 0)
      avoided_cpu_ = cpu;
  }

  std::unique_lock<std::mutex> wait_for_room() {
    keep_off_callers_cpu();
    std::unique_lock lock(m_);
    changed_.wait(lock, [&] { return queue_.size() < depth_ || failure_; });
    if (failure_) std::rethrow_exception(failure_);
    return lock;
  }

  void work() {
    std::unique_lock lock(m_);
    for (;;) {
      changed_.wait(lock, [&] { return !queue_.empty() || stopping_; });
      if (queue_.empty()) return;  // stopping, nothing left
      T item = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
      lock.unlock();
      const auto t0 = std::chrono::steady_clock::now();
      std::exception_ptr failed;
      try {
        handle_(item);
      } catch (...) {
        failed = std::current_exception();
      }
      const double took = seconds_since(t0);
      lock.lock();
      busy_ = false;
      busy_s_ += took;
      if (failed) {
        failure_ = failed;
        queue_.clear();
      }
      if (recycle_ && spare_.size() < depth_) spare_.push_back(std::move(item));
      changed_.notify_all();
    }
  }

  const size_t depth_;
  const bool recycle_;
  const bool off_callers_cpu_;
  int avoided_cpu_ = -1;  // the pusher's CPU the worker is kept off (-1 none yet, -2 never)
  cpu_set_t started_on_{};
  std::function<void(T&)> handle_;
  mutable std::mutex m_;
  std::condition_variable changed_;
  std::deque<T> queue_;
  std::vector<T> spare_;
  bool busy_ = false, stopping_ = false;
  std::exception_ptr failure_;
  double busy_s_ = 0;
  std::thread thread_;  // last: it starts once everything above is constructed
};

}  // namespace coflux
