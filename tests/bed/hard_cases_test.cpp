// Hard cases that must stay numerically stable, on the default scene's two-way bed (real
// launcher, coupler, vans fluid_node and dem_node over DDS): each run must finish with status ok
// (no NaN or Inf reached a sample: validation would have refused it), keep every bead inside the
// closed box, conserve the exchanged momentum to round-off, and keep the kinetic energy bounded
// by what gravity and the flow can supply.
#include <gtest/gtest.h>

#include <numbers>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

const std::string kBed = COFLUX_SOURCE_DIR "/launch/scenes/fluidized_bed_small.toml";

// Particles larger than a fluid cell (1.67 mm cells, 2 mm beads): the kernel porosity model
// spreads each bead over the cells its kernel covers, so eps stays within (min_porosity, 1]
// without a single clamp, and the fluid's continuity still holds to the solver tolerance.
TEST(HardCases, ParticlesLargerThanCellsKeepPorosityInBounds) {
  const auto r = run({kBed, "--set", "domain.cells=[12, 12, 72]", "--set", "scene.duration=0.01",
                      "--set", "output.record_every=0"},
                     fresh_dir("hard-large-particles"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto& c = r.summary["counters"];
  EXPECT_EQ(c["dem"]["porosity_clamps"].get<uint64_t>(), 0u);
  EXPECT_LT(c["fluid"]["max_relative_divergence"].get<double>(), 1e-7);
  EXPECT_EQ(c["fluid"]["unconverged_pressure_solves"].get<uint64_t>(), 0u);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
}

// Eight beads thrown at 1 m/s (the scene's contacts.max_impact_speed) against the four side walls,
// the floor and the closed top of the water-filled box: every bead stays inside (a bead leaving
// the grid stops the run), and the kinetic energy at the end is below what they started with
// (restitution 0.9 and the drag of the water only take energy away; gravity over the box height
// adds at most m g H).
TEST(HardCases, BeadsThrownAtWallsStayInsideAndLoseEnergy) {
  const auto r = run(
      {kBed, "--set", "particles.init=\"list\"", "--set",
       "particles.positions=[[0.003, 0.01, 0.06], [0.017, 0.01, 0.06], [0.01, 0.003, 0.06], "
       "[0.01, 0.017, 0.06], [0.01, 0.01, 0.004], [0.01, 0.01, 0.116], [0.005, 0.005, 0.03], "
       "[0.015, 0.015, 0.09]]",
       "--set",
       "particles.velocities=[[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 1.0, "
       "0.0], [0.0, 0.0, -1.0], [0.0, 0.0, 1.0], [-0.577, -0.577, -0.577], [0.577, 0.577, 0.577]]",
       "--set", "scene.duration=0.05", "--set", "output.record_every=0", "--set",
       "output.metrics=[\"particle_count\", \"kinetic_energy\"]"},
      fresh_dir("hard-thrown"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto& m = r.summary["metrics"];
  EXPECT_EQ(m["particle_count"].get<int>(), 8);
  const double d = 2e-3, mass = 2442 * std::numbers::pi * d * d * d / 6;
  const double start = 8 * 0.5 * mass * 1.0, gravity_bound = 8 * mass * 9.81 * 0.12;
  EXPECT_LT(m["kinetic_energy"].get<double>(), start + gravity_bound);
  EXPECT_LT(m["kinetic_energy"].get<double>(), start);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
}

}  // namespace
}  // namespace coflux::test
