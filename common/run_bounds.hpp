#pragma once
// What a scene may ask of the machine, checked when it is loaded, so that a run that cannot be
// run is refused at once naming its key, rather than failing deep inside a solver or the record
// (docs/reliability.md "Bounds checked at start").
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "common/scene.hpp"

namespace coflux {

// More coupling steps than any run could take (a billion steps at the fastest loop measured,
// bench-results/coupling_overhead.txt, are days): a scene asking for more has a typing slip in
// scene.duration or coupling.interval.
inline constexpr double kMaxCouplingSteps = 1e9;

// Memory the three processes of one run hold per grid cell together, measured on the vans fluid
// with recording (bench/memory_per_cell.sh, bench-results/memory_per_cell.txt).
inline constexpr double kRunBytesPerCell = 1800.0;

// scene.duration / coupling.interval, rounded: refused past kMaxCouplingSteps.
inline uint64_t bounded_coupling_steps(const scene::Scene& s) {
  const double n = s.get_double("scene.duration") / s.get_double("coupling.interval");
  if (!(n <= kMaxCouplingSteps)) {
    char why[200];
    std::snprintf(why, sizeof why,
                  "gives %.3g coupling steps over scene.duration = %.6g s; a run takes at most "
                  "%.0e (is the interval or the duration mistyped?)",
                  n, s.get_double("scene.duration"), kMaxCouplingSteps);
    s.fail("coupling.interval", why);
  }
  return uint64_t(std::llround(n));
}

// The host's physical memory, bytes.
inline double physical_memory_bytes() {
  return double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGESIZE));
}

// A grid of `cells` cells: refused when its arrays cannot cross the wire (DDS sequences have
// 32-bit lengths, and the velocity has 3 values a cell) or the run would not fit in this host's
// memory.
inline void check_grid_fits(const scene::Scene& s, double cells) {
  char why[240];
  if (3.0 * cells > 4294967295.0) {
    std::snprintf(why, sizeof why,
                  "is %.4g cells; a field of 3 values a cell crosses the bus as one DDS sequence, "
                  "of at most 2^32 - 1 values (%.4g cells)",
                  cells, 4294967295.0 / 3);
    s.fail("domain.cells", why);
  }
  const double need = cells * kRunBytesPerCell, have = physical_memory_bytes();
  if (need > have) {
    std::snprintf(why, sizeof why,
                  "is %.4g cells; a run holds about %.0f bytes a cell (%.1f GiB), more than this "
                  "host's %.1f GiB of memory",
                  cells, kRunBytesPerCell, need / 1073741824.0, have / 1073741824.0);
    s.fail("domain.cells", why);
  }
}

}  // namespace coflux
