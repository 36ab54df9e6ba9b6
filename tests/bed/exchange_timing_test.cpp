// The exchange's timing in a two-way bed (docs/accuracy-vs-time.md, "The exchange's timing"): the
// default scene's fluidized bed (real launcher, coupler, vans fluid_node and dem_node over DDS on
// loopback) with the drag evaluated every substep (dem.drag_update = "substep"). The beads take,
// through the substeps, an impulse the exchange did not send; its reaction goes to the fluid with
// the next exchange, so the audit, which compares the impulse the DEM integrated with the one the
// fluid's equations took, must hold to its 1e-10 as with the drag held for the interval, with
// that impulse reported as deferred; and the drag must have been evaluated once per substep.
#include <gtest/gtest.h>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

TEST(ExchangeTiming, DragUpdatedEverySubstepKeepsTheTwoWayMomentumBalance) {
  const auto r =
      run({source("launch/scenes/fluidized_bed_small.toml"), "--set", "scene.duration=0.1", "--set",
           "dem.drag_update=\"substep\"", "--set", "output.record_every=0"},
          fresh_dir("exchange-substep"), std::chrono::seconds(300));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  const auto& b = r.summary["balance"];
  EXPECT_LT(b["max_rel_imbalance"].get<double>(), 1e-10) << b.dump(2);
  // The bed is falling onto its lattice's floor and lifted by the water: the beads' velocities
  // change within each interval, so the last interval left a reaction owed.
  double owed = 0;
  for (const auto& v : b["deferred_at_end"]) owed += std::abs(v.get<double>());
  EXPECT_GT(owed, 0.0) << b.dump(2);
  const auto& dem = r.summary["counters"]["dem"];
  const uint64_t n = dem["particles"], intervals = dem["intervals"], substeps = dem["substeps"];
  EXPECT_EQ(r.summary["effects"]["dem"]["drag"]["particle_evaluations"].get<uint64_t>(),
            n * substeps)
      << "once per substep, " << intervals << " intervals";
}

}  // namespace
}  // namespace coflux::test
