#pragma once
// The coupler's record, written on a thread of its own so that compressing and writing step k
// overlaps the nodes' step k + 1 instead of lying between two releases. A bounded queue keeps it
// honest: when the record falls `kDepth` steps behind, the coupler waits for it, and that wait is
// the record's cost in the run's timing. (At the lowest priority the thread would take only the
// time the solvers leave idle, but another run on the same cores then starves it; it runs at the
// coupler's priority.)
//
// Only this thread touches the HDF5 file between start and drain(): HDF5's serial build is not
// thread-safe, so everything else that needs the Recorder (a checkpoint, the XDMF file) drains
// first.
#include <memory>
#include <optional>

#include "common/bounded_worker.hpp"
#include "coupler/recorder.hpp"

namespace coflux::coupler {

class RecordWriter {
 public:
  // One recorded step: its exchanged samples (absent on steps the record skips) and its balance.
  struct Step {
    std::optional<msgs::FluidFields> fluid;
    std::optional<msgs::ParticleFields> particles;
    std::optional<msgs::ParticleSnapshot> snapshot;
    msgs::Balance balance;
  };
  static constexpr size_t kDepth = 8;

  explicit RecordWriter(std::unique_ptr<Recorder> recorder)
      : recorder_(std::move(recorder)), worker_(kDepth, [this](Step& s) { write(s); }) {}

  // Queues a step; waits while kDepth steps are queued. Throws what the thread failed with.
  void push(Step step) { worker_.push(std::move(step)); }
  // Returns once every queued step is in the file; throws what the thread failed with. The
  // Recorder is then the caller's until the next push.
  Recorder& drain() {
    worker_.drain();
    return *recorder_;
  }
  const Recorder& recorder() const { return *recorder_; }

  // The thread's own busy time (the coupler times its waits for the record itself).
  double busy_s() const { return worker_.busy_s(); }

 private:
  void write(const Step& s) {
    if (s.fluid && s.particles)
      recorder_->add_fields(*s.fluid, *s.particles, s.snapshot ? &*s.snapshot : nullptr);
    recorder_->add_balance(s.balance);
  }

  std::unique_ptr<Recorder> recorder_;
  BoundedWorker<Step> worker_;  // after recorder_: it writes through it until destroyed
};

}  // namespace coflux::coupler
