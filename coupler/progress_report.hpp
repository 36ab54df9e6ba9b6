#pragma once
// The run's progress as the steps go: machine-readable lines on stdout for the launcher
// (--progress), or log lines with the time left.
#include <chrono>
#include <cstdint>

namespace coflux::coupler {

class ProgressReport {
 public:
  explicit ProgressReport(bool machine_readable) : machine_readable_(machine_readable) {}

  // The loop starts at step `first_step` at `start`, the handshake done: the launcher is told
  // ("started"), since from now on the coupler itself notices a node that dies.
  void begin(uint64_t first_step, std::chrono::steady_clock::time_point start);
  // Steps up to k of n are done, at simulated time t; `last`: always reported, else now and then.
  void step(uint64_t k, uint64_t n, double t, bool last);

 private:
  bool machine_readable_;
  uint64_t first_step_ = 0;
  std::chrono::steady_clock::time_point start_{}, last_{};
};

}  // namespace coflux::coupler
