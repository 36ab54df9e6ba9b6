// The DEM's result does not depend on its thread count, to the bit. The pair pass adds each contact
// force to its two particles as it goes; on more threads, the pairs that cross from one thread's
// particles to the next are computed first and added in their place in the order
// (dem_node/solver/contacts.cpp); with rolling friction each particle gathers its stored pairs
// instead. A bed of 6,000 beads on an fcc lattice (36,000 listed pairs: above the size at which the
// pass forks) falls onto the floor and against the column's wall for 20 ms, with friction, so that
// contacts are made, held, slid and broken. Positions, velocities and spins must agree exactly;
// under NSCD too, whose sweeps of a bed this large go in two parts at once.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>
#include <string>
#include <vector>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "tests/dem/pour_column_scene.hpp"

namespace coflux::dem {
namespace {

const std::string kColumn =
    test::column_scene("thread_count", 0.02, 0.12, "[4, 4, 12]", 1e-3, R"(count = 6000
init = "lattice"
lattice_kind = "fcc"
lattice_lo = [0.0, 0.0, 0.0]
lattice_hi = [0.0423, 0.0423, 0.12]
[dem]
substeps = 50
effects = ["gravity"]
)" + std::string(test::kPaperContacts),
                       "planes = [\"z_lo\"]\n");

Particles run(int threads, const std::vector<std::string>& sets) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  const auto s = scene::Scene::load_text(kColumn, "thread_count.toml", sets);
  DemSolver solver(s, grid_from_scene(s));
  for (int k = 0; k < 20; ++k) solver.advance(1e-3);
  omp_set_num_threads(before);
  const auto report = solver.report();
  const auto& effects = report["effects"];
  const bool hard = effects.contains("nscd");
  const auto c = hard ? effects["nscd"] : effects["contacts"];
  EXPECT_GT(c["listed_pairs"].get<uint64_t>(), 16384u);
  // NSCD sweeps its contacts in two parts at once above 8,192 of them (Nscd::split_contacts).
  EXPECT_GT(c["contacts"].get<uint64_t>(), hard ? 8192u : 1000u);
  std::printf("%d thread(s): %llu touching pairs and %llu wall contacts at the end\n", threads,
              (unsigned long long)c["contacts"].get<uint64_t>(),
              (unsigned long long)c.value("wall_contacts", uint64_t(0)));
  return solver.particles();
}

void expect_same_bits(const std::vector<std::string>& sets, const Particles& one, int threads) {
  const Particles two = run(threads, sets);
  ASSERT_EQ(two.size(), one.size());
  size_t moved = 0;
  for (size_t i = 0; i < one.size(); ++i) {
    SCOPED_TRACE(std::to_string(threads) + " threads, bead " + std::to_string(i));
    ASSERT_EQ(one.x[i], two.x[i]);
    ASSERT_EQ(one.y[i], two.y[i]);
    ASSERT_EQ(one.z[i], two.z[i]);
    ASSERT_EQ(one.vx[i], two.vx[i]);
    ASSERT_EQ(one.vy[i], two.vy[i]);
    ASSERT_EQ(one.vz[i], two.vz[i]);
    ASSERT_EQ(one.wx[i], two.wx[i]);
    ASSERT_EQ(one.wy[i], two.wy[i]);
    ASSERT_EQ(one.wz[i], two.wz[i]);
    moved += one.wx[i] != 0.0 || one.wy[i] != 0.0;
  }
  // Friction acted: most beads spin (the test would pass trivially on a bed that never touched).
  EXPECT_GT(moved, one.size() / 2);
}

// Two threads (the machine's cores) and three (more ranges than cores, so a range boundary falls
// where the two-thread run has none).
void expect_same_bits(const std::vector<std::string>& sets) {
  const Particles one = run(1, sets);
  ASSERT_EQ(one.size(), 6000u);
  expect_same_bits(sets, one, 2);
  expect_same_bits(sets, one, 3);
}

TEST(ThreadCount, HertzMindlinGivesTheSameBitsOnOneTwoAndThreeThreads) {
  expect_same_bits({"contacts.model=\"hertz_mindlin\"", "contacts.youngs_modulus=5e6",
                    "contacts.poisson_ratio=0.25"});
}

TEST(ThreadCount, LinearSpringDashpotGivesTheSameBitsOnOneTwoAndThreeThreads) {
  expect_same_bits({"contacts.model=\"linear_spring_dashpot\"", "contacts.stiffness=1000"});
}

// NSCD splits a large bed's contacts at their median height into two parts that share no bead,
// swept at once, and the contacts across, swept after (dem_node/solver/nscd.hpp): the same order
// on any thread count, so the same bits. At its larger step (0.2 ms, five a millisecond).
TEST(ThreadCount, NscdGivesTheSameBitsOnOneTwoAndThreeThreads) {
  expect_same_bits({"contacts.model=\"nscd\"", "dem.substeps=5", "contacts.max_impact_speed=0.5",
                    "contacts.nscd_tolerance=1e-3"});
}

// Rolling friction keeps the per-pair results on one thread too: still the same bits.
TEST(ThreadCount, RollingFrictionGivesTheSameBitsOnOneTwoAndThreeThreads) {
  expect_same_bits({"contacts.model=\"linear_spring_dashpot\"", "contacts.stiffness=1000",
                    "contacts.rolling_friction=0.02", "contacts.wall_rolling_friction=0.02"});
}

}  // namespace
}  // namespace coflux::dem
