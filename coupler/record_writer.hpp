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
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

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

  explicit RecordWriter(std::unique_ptr<Recorder> recorder);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;

  // Queues a step; waits while kDepth steps are queued. Throws what the thread failed with.
  void push(Step step);
  // Returns once every queued step is in the file; throws what the thread failed with. The
  // Recorder is then the caller's until the next push.
  Recorder& drain();
  const Recorder& recorder() const { return *recorder_; }

  // Wall time the caller spent waiting in push() and drain(); the thread's own busy time.
  double waited_s() const { return waited_s_; }
  double busy_s() const;

 private:
  void work();
  void rethrow_failure();

  std::unique_ptr<Recorder> recorder_;
  mutable std::mutex m_;
  std::condition_variable changed_;
  std::deque<Step> queue_;
  bool writing_ = false, stopping_ = false;
  std::exception_ptr failure_;
  double waited_s_ = 0, busy_s_ = 0;
  std::thread thread_;
};

}  // namespace coflux::coupler
