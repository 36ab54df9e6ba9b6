// A stretched grid for resolved flows (domain.core_lo, domain.core_hi, domain.core_cells;
// common/graded_axis.hpp): uniform cells in a core, geometric growth outside it.
//  1. The axis itself: it spans the domain to the last bit, the core's cells are equal, each side
//     grows by one ratio within the limit, and the steeper grading a too small count would need is
//     refused with the ratio it would take.
//  2. Where it does not apply: a scene with particles or a column is refused, naming the key.
//  3. The sphere at Re 20: the flow around it on a grid with the fine cells only near the sphere
//     and growing toward the box's faces against the uniform grid of the same fine cells
//     everywhere. The projection keeps every cell divergence-free on the stretched cells, the
//     inflow leaves through the outlet, and C_D agrees with the uniform grid's (the drag is made
//     within a diameter of the surface) at a third of the cells.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "common/graded_axis.hpp"
#include "common/scene_grid.hpp"
#include "fluid_node/solver/models/vans/vans_solver.hpp"
#include "tests/fluid/vans_scene.hpp"

namespace coflux::fluid::vans {
namespace {

TEST(GradedAxis, SpansTheDomainWithAUniformCoreAndOneGrowthPerSide) {
  const GradedAxis g = graded_axis(0.0, 1.0, 0.25, 0.5, 10, 24);
  ASSERT_EQ(g.faces.size(), 25u);
  EXPECT_EQ(g.faces.front(), 0.0);
  EXPECT_EQ(g.faces.back(), 1.0);
  for (size_t i = 1; i < g.faces.size(); ++i) EXPECT_GT(g.faces[i], g.faces[i - 1]);
  // The core's 10 cells of 0.025 m sit together somewhere in the axis; find them.
  size_t first = 0;
  while (first < 24 && std::abs(g.faces[first] - 0.25) > 1e-12) ++first;
  ASSERT_LT(first, 24u);
  for (size_t i = first; i < first + 10; ++i)
    EXPECT_NEAR(g.faces[i + 1] - g.faces[i], 0.025, 1e-12);
  EXPECT_NEAR(g.faces[first + 10], 0.5, 1e-12);
  // Outside, each cell is its inner neighbour times the side's ratio.
  for (size_t i = first; i > 1; --i) {
    const double inner = g.faces[i] - g.faces[i - 1], outer = g.faces[i - 1] - g.faces[i - 2];
    EXPECT_NEAR(outer / inner, g.growth_lo, 1e-9);
  }
  for (size_t i = first + 11; i + 1 < g.faces.size(); ++i) {
    const double inner = g.faces[i] - g.faces[i - 1], outer = g.faces[i + 1] - g.faces[i];
    EXPECT_NEAR(outer / inner, g.growth_hi, 1e-9);
  }
  EXPECT_GT(g.growth_hi, 1.0);
  EXPECT_LE(g.growth_hi, kMaxGrowth);
  EXPECT_LE(g.growth_lo, kMaxGrowth);
  try {
    graded_axis(0.0, 1.0, 0.25, 0.5, 10, 14);
    FAIL() << "4 cells cannot fill 0.75 m at a growth within the limit";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("change size by a factor"), std::string::npos) << e.what();
  }
}

// The cheap drag test's box (vans_sphere_les_test) at Re 20 and 8 cells per diameter: a quarter
// box 2 d wide, 2 d upstream and 4 d downstream; stretched, the same 8 per d in a core 0.75 d
// around the sphere's quarter and 1.5 d along the flow, growing outside it.
test::VansScene sphere_box(bool stretched) {
  test::VansScene sc = test::sphere_box(20, 8, 2, 2, 4, true);
  if (stretched) {
    sc.cells = "[12, 12, 29]";
    sc.domain = {"core_lo = [0.0, 0.0, 0.00125]", "core_hi = [0.00075, 0.00075, 0.00275]",
                 "core_cells = [6, 6, 12]"};
  }
  return sc;
}

struct SphereRun {
  double cd = 0.0, divergence = 0.0, in = 0.0, out = 0.0;
  size_t cells = 0;
};

SphereRun run_sphere(bool stretched, double t) {
  VansSolver solver(sphere_box(stretched).build("sphere"));
  for (double s = 0; s < t * (1 - 1e-9); s += 1e-3)
    solver.advance(1e-3, {}, Eigen::Vector3d::Zero());
  const auto rep = solver.report();
  SphereRun r;
  r.cd = rep["metrics"]["drag_coefficient"].get<double>();
  r.divergence = solver.max_relative_divergence();
  r.in = solver.inlet_volume();
  r.out = solver.outflow_volume();
  r.cells = solver.state().mac.cells();
  return r;
}

TEST(StretchedGrid, SphereDragMatchesTheUniformGridOfItsFineCellsAtAThirdOfTheCells) {
  const SphereRun fine = run_sphere(false, 0.3), graded = run_sphere(true, 0.3);
  std::printf("C_D at 6 d/U: uniform %.4f (%zu cells), stretched %.4f (%zu cells): %+.2f%%\n",
              fine.cd, fine.cells, graded.cd, graded.cells, 100 * (graded.cd / fine.cd - 1));
  EXPECT_LT(graded.divergence, 1e-9);
  // outflow_volume is the net volume out of every boundary face: what comes in leaves.
  EXPECT_GT(graded.in, 0.0);
  EXPECT_LT(std::abs(graded.out), 1e-9 * graded.in);
  EXPECT_LT(double(graded.cells), 0.4 * double(fine.cells));
  // Measured +0.20%. The far field's coarse cells must cost less than half of what halving the
  // fine cells costs: 4 cells per diameter in this box give C_D 2.8285 (vans_sphere_les_test),
  // 1.7% below these 8.
  EXPECT_NEAR(graded.cd, fine.cd, 0.0085 * fine.cd);
}

TEST(StretchedGrid, IsRefusedWithParticlesOrAColumn) {
  test::VansScene sc;
  sc.hi = "[0.01, 0.01, 0.02]";
  sc.cells = "[8, 8, 16]";
  sc.domain = {"core_lo = [0.0, 0.0, 0.005]", "core_hi = [0.01, 0.01, 0.015]",
               "core_cells = [8, 8, 10]"};
  sc.fluid = {"effects = [\"gravity\", \"particle_coupling\"]", "boundary_z_lo = \"inlet\"",
              "boundary_z_hi = \"outlet\""};
  try {
    VansSolver solver(sc.build("stretched_bed"));
    FAIL() << "a stretched grid with particle coupling must be refused";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("domain.core_cells"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("particle_coupling"), std::string::npos) << e.what();
  }
  sc.domain.pop_back();  // core_cells left out: the three keys go together
  try {
    grid_from_scene(sc.build("half_core"));
    FAIL() << "domain.core_lo without domain.core_cells must be refused";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("domain.core_cells"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coflux::fluid::vans
