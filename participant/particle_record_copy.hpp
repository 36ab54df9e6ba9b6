#pragma once
// The particle side's copies of a recorded step for the coupler (Channel::record): its
// ParticleFields and its particle snapshot, sent together from one thread of its own. One hand-off
// a step instead of one per sample: each hand-off wakes the sender, which on two busy cores can
// take the DEM's own core until it blocks (runtime/record_copy.hpp says why the copies leave the
// caller's thread).
#include "common/bounded_worker.hpp"
#include "msgs/bus.hpp"

namespace coflux::participant {

class ParticleRecordCopy {
 public:
  static constexpr size_t kDepth = 4;

  explicit ParticleRecordCopy(msgs::Bus& bus)
      : fields_(bus, msgs::Channel::record),
        snapshot_(bus, msgs::Channel::record),
        worker_(
            kDepth,
            [this](Step& s) {
              fields_.write(s.fields);
              if (s.with_snapshot) snapshot_.write(s.snapshot);
            },
            true, Placement::off_callers_cpu) {}

  bool matched() const {
    return fields_.matched_readers() >= 1 && snapshot_.matched_readers() >= 1;
  }
  // Trades the buffers of both with a recycled pair (no copy, no allocation once warm): they then
  // hold an earlier step's samples, which the caller rebuilds before their next use.
  // `with_snapshot` false: the step's fields only (its snapshot is not recorded).
  void post_swapping(msgs::ParticleFields& fields, msgs::ParticleSnapshot& snapshot,
                     bool with_snapshot = true) {
    pending_.with_snapshot = with_snapshot;
    std::swap(pending_.fields, fields);
    std::swap(pending_.snapshot, snapshot);
    worker_.push_swap(pending_);
    std::swap(pending_.fields, fields);
    std::swap(pending_.snapshot, snapshot);
  }
  // Returns once every posted step is written.
  void flush() { worker_.drain(); }

 private:
  struct Step {
    msgs::ParticleFields fields;
    msgs::ParticleSnapshot snapshot;
    bool with_snapshot = true;
  };
  msgs::Publisher<msgs::ParticleFields> fields_;
  msgs::Publisher<msgs::ParticleSnapshot> snapshot_;
  Step pending_;                // empty between calls: the hand-over's envelope
  BoundedWorker<Step> worker_;  // after the publishers: it writes through them until destroyed
};

}  // namespace coflux::participant
