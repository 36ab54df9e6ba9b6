#pragma once
// A Publisher whose writes go out from a thread of its own, in the order they were posted. The
// caller's thread pays for a copy into a recycled slot (no allocation once warm), or for a swap,
// instead of the serialization and the loopback sends, which run on another CPU than the
// caller's (common/bounded_worker.hpp says why). It waits only when kDepth samples are still
// unsent. A write that fails stops the thread; the next post() or flush() rethrows it. flush()
// returns once every posted sample is written.
#include "common/bounded_worker.hpp"
#include "msgs/bus.hpp"

namespace coflux::msgs {

template <class T>
class ThreadedPublisher {
 public:
  static constexpr size_t kDepth = 4;

  ThreadedPublisher(Bus& bus, Channel channel)
      : pub_(bus, channel),
        worker_(
            kDepth, [this](T& m) { pub_.write(m); }, true, Placement::off_callers_cpu) {}

  uint32_t matched_readers() const { return pub_.matched_readers(); }
  void post(const T& msg) { worker_.push_copy(msg); }
  // As post, trading buffers with a recycled slot instead of copying into it: `msg` then holds an
  // earlier posted sample, so the caller must write every part of it that changes before its next
  // use (the nodes rebuild their samples each step; run id, grid and sizes stay as they were).
  void post_swapping(T& msg) { worker_.push_swap(msg); }
  void flush() { worker_.drain(); }
  double busy_s() const { return worker_.busy_s(); }

 private:
  Publisher<T> pub_;
  BoundedWorker<T> worker_;  // after pub_: it writes through it until destroyed
};

}  // namespace coflux::msgs
