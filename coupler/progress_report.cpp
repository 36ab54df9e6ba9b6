// Progress lines of the coupled loop (progress_report.hpp).
#include "coupler/progress_report.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>

namespace coflux::coupler {

using namespace std::chrono;

void ProgressReport::begin(uint64_t first_step, steady_clock::time_point start) {
  first_step_ = first_step;
  start_ = start;
  if (machine_readable_) {
    std::printf("started step %llu\n", (unsigned long long)first_step);
    std::fflush(stdout);
  }
}

void ProgressReport::step(uint64_t k, uint64_t n, double t, bool last) {
  const auto now = steady_clock::now();
  if (!last && now - last_ < milliseconds(500)) return;
  last_ = now;
  const double wall = duration<double>(now - start_).count();
  // From the steps this process has run: a resumed run's earlier steps took none of its wall.
  const uint64_t done = k > first_step_ ? k - first_step_ : 0;
  const double eta = done > 0 ? wall / double(done) * double(n - k) : 0.0;
  if (machine_readable_) {
    std::printf("progress step %llu/%llu t=%.6g s wall=%.1f s eta=%.1f s\n", (unsigned long long)k,
                (unsigned long long)n, t, wall, eta);
    std::fflush(stdout);
  } else {
    spdlog::info("step {}/{}  t = {:.4g} s  ETA {:.1f} s", k, n, t, eta);
  }
}

}  // namespace coflux::coupler
