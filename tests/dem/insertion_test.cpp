// Beads added while the run goes (dem_node/solver/insertion.hpp), through the DEM library: they
// arrive at the scene's rate from its start, each where it overlaps no bead and lies whole in the
// domain and the column; sizes and regions are dealt in their shares; a region with no room holds
// beads back until the ones before them have fallen away; a run stopped mid-insertion resumes bit
// for bit; and the scene errors name the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <numeric>
#include <set>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "common/state_block.hpp"
#include "dem_node/solver/contacts.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "dem_node/solver/scene_check.hpp"
#include "tests/dem/dem_test_scene.hpp"
#include "tests/scene_test_helpers.hpp"

namespace coflux::dem {
namespace {

using V = Eigen::Vector3d;

using scene_test_helpers::error_of;

// The 20 mm box with no bead at the start, no force unless `sets` adds one, 1 ms intervals, and
// an [insertion] of `insertion` (TOML lines).
scene::Scene empty_box(const std::string& insertion, std::vector<std::string> sets = {}) {
  const std::string text = std::string(test::kSmallBox) + test::kWaterAndGlassBeads +
                           "init = \"none\"\n[dem]\nsubsteps = 1\neffects = []\n[insertion]\n" +
                           insertion;
  sets.insert(sets.begin(), "coupling.interval=1.0e-3");
  return scene::Scene::load_text(text, "insertion.toml", sets);
}

// Every pair of beads apart by at least the sum of their radii (to rounding).
void expect_no_overlap(const Particles& p) {
  size_t overlaps = 0;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) {
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
      const double reach = 0.5 * (p.diameter[i] + p.diameter[j]);
      overlaps += std::sqrt(dx * dx + dy * dy + dz * dz) < reach * (1 - 1e-12);
    }
  EXPECT_EQ(overlaps, 0u);
}

TEST(Insertion, BeadsArriveAtTheRateFromTheStartEachWithTheNextId) {
  const auto s = empty_box(R"(region_lo = [[0.001, 0.001, 0.001]]
region_hi = [[0.019, 0.019, 0.019]]
count = 50
rate = 1000.0
start = 0.0105
velocity = [0.0, 0.0, 0.01]
)");
  const Grid g = grid_from_scene(s);
  DemSolver solver(s, g);
  ASSERT_NE(solver.insertion(), nullptr);
  const double dt = 1e-3;
  for (int k = 0; k <= 70; ++k) {
    solver.prepare_coupling();
    // Due by t_k: the beads 1000/s would have brought since 10.5 ms, whole ones, at most 50.
    const double t = k * dt;
    const size_t due = t < 0.0105 ? 0 : std::min<size_t>(50, size_t((t - 0.0105) * 1000.0 + 1e-9));
    ASSERT_EQ(solver.particles().size(), due) << "t = " << t;
    solver.advance(dt);
  }
  const Particles& p = solver.particles();
  std::vector<uint32_t> ids(p.id.begin(), p.id.end()), expected(50);
  std::iota(expected.begin(), expected.end(), 0u);
  EXPECT_EQ(ids, expected);
  // No force acts: each bead moved at the insertion's velocity since it came.
  for (size_t i = 0; i < p.size(); ++i) ASSERT_EQ(p.vz[i], 0.01) << i;
  EXPECT_EQ(solver.report()["counters"]["insertion"]["inserted"], 50);
  EXPECT_EQ(solver.report()["counters"]["particles"], 50);
}

TEST(Insertion, BeadsOfTwoSizesFillAColumnOverABedWithoutOverlapOrLeavingIt) {
  // A lattice bed in the 20 mm box's column, and 200 beads added at once in a box wider than the
  // column that takes in the bed's top layer: each must miss the bed, the others and the wall.
  const std::string text = std::string(test::kSmallBox) + test::kWaterAndGlassBeads +
                           R"(diameters = [0.001, 0.002]
init = "lattice"
lattice_lo = [0.0, 0.0, 0.0]
lattice_hi = [0.02, 0.02, 0.006]
[dem]
effects = []
[contacts]
model = "hertz_mindlin"
youngs_modulus = 1.0e8
[walls]
planes = ["z_lo", "z_hi"]
cylinder_axis = [0.01, 0.01]
cylinder_radius = 0.009
[insertion]
region_lo = [[-0.01, -0.01, 0.004]]
region_hi = [[0.03, 0.03, 0.02]]
count = 200
diameters = [0.001, 0.002]
fractions = [0.25, 0.75]
)";
  const auto s = scene::Scene::load_text(text, "insertion.toml");
  const Grid g = grid_from_scene(s);
  DemSolver solver(s, g);
  const size_t bed = solver.particles().size();
  ASSERT_GT(bed, 20u);
  solver.prepare_coupling();
  const Particles& p = solver.particles();
  ASSERT_EQ(p.size(), bed + 200);
  expect_no_overlap(p);
  size_t small = 0;
  for (size_t i = bed; i < p.size(); ++i) {
    const double r = 0.5 * p.diameter[i];
    EXPECT_LE(std::hypot(p.x[i] - 0.01, p.y[i] - 0.01), 0.009 - r + 1e-15) << i;
    EXPECT_GE(p.z[i], std::max(0.004, r)) << i;
    EXPECT_LE(p.z[i], 0.02 - r) << i;
    EXPECT_EQ(p.id[i], i);
    small += p.diameter[i] == 0.001;
  }
  // The shares dealt exactly: a quarter of 200 small.
  EXPECT_EQ(small, 50u);
  EXPECT_EQ(solver.report()["counters"]["insertion"]["waited"], 0);
}

TEST(Insertion, RegionsTakeTheirShareOfTheBeadsByVolume) {
  const auto s = empty_box(R"(region_lo = [[0.001, 0.001, 0.001], [0.001, 0.001, 0.008]]
region_hi = [[0.019, 0.019, 0.004], [0.019, 0.019, 0.019]]
count = 100
)");
  DemSolver solver(s, grid_from_scene(s));
  solver.prepare_coupling();
  const Particles& p = solver.particles();
  ASSERT_EQ(p.size(), 100u);
  // Each box's volume where a bead's centre keeps it whole in the domain (1 mm from each face):
  // 18 x 18 x 3 mm and 18 x 18 x 11 mm, so 300/14 = 21.4 beads go low and 78.6 high, the one
  // the rounding leaves to the larger remainder.
  size_t low = 0;
  for (size_t i = 0; i < p.size(); ++i) low += p.z[i] <= 0.004;
  EXPECT_EQ(low, 21u);
  expect_no_overlap(p);
}

TEST(Insertion, AFullRegionHoldsBeadsBackUntilTheOnesBeforeThemHaveFallenAway) {
  // A region one bead wide: one bead at a time fits; gravity clears it in about 20 ms (2 mm).
  const auto s = empty_box(R"(region_lo = [[0.01, 0.01, 0.018]]
region_hi = [[0.01, 0.01, 0.018]]
count = 4
)",
                           {"dem.effects=[\"gravity\"]"});
  DemSolver solver(s, grid_from_scene(s));
  solver.prepare_coupling();
  EXPECT_EQ(solver.particles().size(), 1u);
  EXPECT_EQ(solver.report()["counters"]["insertion"]["waiting_last"], 3);
  int k = 0;
  for (; k < 200 && solver.particles().size() < 4; ++k) {
    solver.advance(1e-3);
    solver.prepare_coupling();
  }
  ASSERT_EQ(solver.particles().size(), 4u) << "after " << k << " intervals";
  // Each came once the one before had fallen a diameter: sqrt(2 d / g) = 20 ms apart.
  EXPECT_GE(k, 3 * 20);
  EXPECT_LE(k, 3 * 21 + 3);
  expect_no_overlap(solver.particles());
  EXPECT_GT(solver.report()["counters"]["insertion"]["waited"].get<uint64_t>(), 50u);
  EXPECT_EQ(solver.report()["counters"]["insertion"]["waiting_last"], 0);
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](double x, double y) {
           return std::memcmp(&x, &y, sizeof x) == 0;
         });
}

TEST(Insertion, ARunStoppedWhileBeadsArriveResumesBitForBit) {
  // The shipped pour (launch/scenes/pour_column.toml): beads arrive every interval from the start,
  // the first reach the floor after about 0.15 s, so at 0.2 s they collide and keep arriving.
  const auto s = scene::Scene::load_file(COFLUX_SOURCE_DIR "/launch/scenes/pour_column.toml");
  const Grid g = grid_from_scene(s);
  const double dt = s.get_double("coupling.interval");
  std::vector<double> u(3 * g.cells(), 0.0), gp(3 * g.cells(), 0.0);
  for (size_t c = 0; c < g.cells(); ++c) gp[3 * c + 2] = -9.81 * 1000.0;
  const FluidView water{u.data(), gp.data(), 1000.0, 1e-3};
  DemSolver whole(s, g), first(s, g), second(s, g);
  constexpr int kBefore = 200, kAfter = 30;
  for (int k = 0; k < kBefore + kAfter; ++k) {
    whole.couple(water);
    whole.advance(dt);
  }
  for (int k = 0; k < kBefore; ++k) {
    first.couple(water);
    first.advance(dt);
  }
  ASSERT_GT(first.contacts()->touching_pairs() + first.contacts()->touching_walls(), 0u);
  ASSERT_LT(first.insertion()->inserted(), first.insertion()->total());
  StateBlock st;
  first.save_state(st);
  second.load_state(st);
  for (int k = 0; k < kAfter; ++k) {
    second.couple(water);
    second.advance(dt);
  }
  const Particles& a = whole.particles();
  const Particles& b = second.particles();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_GT(a.size(), first.particles().size());
  EXPECT_TRUE(same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z));
  EXPECT_TRUE(same_bits(a.vx, b.vx) && same_bits(a.wz, b.wz) && same_bits(a.diameter, b.diameter));
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(whole.report()["counters"]["insertion"], second.report()["counters"]["insertion"]);
}

TEST(Insertion, SceneErrorsNameTheKey) {
  const std::string region =
      "region_lo = [[0.001, 0.001, 0.001]]\nregion_hi = [[0.019, 0.019, "
      "0.019]]\n";
  // A region beside the domain holds no bead.
  EXPECT_NE(error_of([] {
              const auto s = empty_box(
                  "region_lo = [[0.03, 0.0, 0.0]]\nregion_hi = [[0.04, 0.01, 0.01]]\ncount = 3\n");
              check_scene_names(s);
            }).find("insertion.region_lo"),
            std::string::npos);
  EXPECT_NE(
      error_of([] {
        const auto s = empty_box(
            "region_lo = [[0.01, 0.0, 0.0]]\nregion_hi = [[0.0, 0.01, 0.01]]\ncount = 3\n");
        check_scene_names(s);
      }).find("insertion.region_hi: the region's upper corner is below its lower one along x"),
      std::string::npos);
  EXPECT_NE(error_of([] {
              const auto s = empty_box(
                  "region_lo = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.01]]\nregion_hi = [[0.01, 0.01, "
                  "0.01]]\ncount = 3\n");
              check_scene_names(s);
            }).find("insertion.region_hi: gives 1 corners for the 2 of insertion.region_lo"),
            std::string::npos);
  // A size the scene does not have: its time step and walls are not checked for it.
  EXPECT_NE(error_of([&] {
              const auto s = empty_box(region + "count = 3\ndiameters = [0.0015]\n");
              check_scene_names(s);
            }).find("insertion.diameters: 0.0015 m is not one of the scene's sizes"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              const auto s = empty_box(region + "count = 3\n", {"dem.fixed=true"});
              check_scene_names(s);
            }).find("insertion.count: a held bed"),
            std::string::npos);
  // No bead at the start and none added.
  EXPECT_NE(error_of([&] {
              const auto s = empty_box(region + "count = 0\n");
              DemSolver solver(s, grid_from_scene(s));
            }).find("particles.init: \"none\" starts without beads"),
            std::string::npos);
}

}  // namespace
}  // namespace coflux::dem
