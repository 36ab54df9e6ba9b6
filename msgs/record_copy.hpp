#pragma once
// A side's copy of its recorded field samples for the coupler (Channel::record), sent from a
// thread of its own. The sample the peer waits for goes out first, on the caller's thread; the
// copy's transmission (a second ~0.5 MB send per field over loopback) then overlaps the solver's
// next work instead of lying on the exchange's critical path. (At the lowest priority it would
// only take idle time, but another run on the same cores then starves it: measured, the default
// scene beside a running bed took 81 s against 22.5 s.) post()
// copies the sample into a recycled slot (no allocation once warm) and returns; it waits only
// when kDepth copies are still unsent. (Holding the copies back to the DEM's slack at the end of
// its step was measured slower on 2 cores: bench/coupling_overhead's loop 6.3 s against 6.0 s.)
// flush() returns once every posted copy is written: a node calls it before it reports done, so
// the coupler's record is complete.
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "msgs/bus.hpp"

namespace coflux::msgs {

template <class T>
class RecordCopy {
 public:
  static constexpr size_t kDepth = 4;

  explicit RecordCopy(Bus& bus) : pub_(bus, Channel::record), thread_([this] { work(); }) {}
  ~RecordCopy() {
    {
      std::lock_guard lock(m_);
      stopping_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }
  RecordCopy(const RecordCopy&) = delete;
  RecordCopy& operator=(const RecordCopy&) = delete;

  uint32_t matched_readers() const { return pub_.matched_readers(); }

  void post(const T& msg) {
    std::unique_lock lock(m_);
    changed_.wait(lock, [&] { return queue_.size() < kDepth || failure_; });
    if (failure_) std::rethrow_exception(failure_);
    T slot;
    if (!free_.empty()) {
      slot = std::move(free_.back());
      free_.pop_back();
    }
    lock.unlock();
    slot = msg;  // into the recycled slot's buffers
    lock.lock();
    queue_.push_back(std::move(slot));
    lock.unlock();
    changed_.notify_all();
  }

  void flush() {
    std::unique_lock lock(m_);
    changed_.wait(lock, [&] { return (queue_.empty() && !sending_) || failure_; });
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  void work() {
    std::unique_lock lock(m_);
    for (;;) {
      changed_.wait(lock, [&] { return !queue_.empty() || stopping_; });
      if (queue_.empty()) return;  // stopping, nothing left
      T msg = std::move(queue_.front());
      queue_.pop_front();
      sending_ = true;
      lock.unlock();
      std::exception_ptr failed;
      try {
        pub_.write(msg);
      } catch (...) {
        failed = std::current_exception();
      }
      lock.lock();
      sending_ = false;
      if (failed) failure_ = failed;
      free_.push_back(std::move(msg));
      changed_.notify_all();
    }
  }

  Publisher<T> pub_;
  std::mutex m_;
  std::condition_variable changed_;
  std::deque<T> queue_;
  std::vector<T> free_;
  bool sending_ = false, stopping_ = false;
  std::exception_ptr failure_;
  std::thread thread_;
};

}  // namespace coflux::msgs
