// The interpolated wall of the immersed sphere (fluid.sphere_mask = "interpolated"): the fluid
// faces beside the stopped ones are held at the parabola through the true surface, so the flow
// sees the true sphere rather than the staircase of stopped faces inside it.
//
// The paper's box, 24 d wide (a quarter: 12 d by 12 d, 24 d along the flow, the sphere in its
// middle, slip sides), stretched: 8 cells per d in a core 0.75 d around the sphere's quarter and
// 1.5 d along the flow, 18 x 18 x 36 cells in all. Re 20 from the free stream, 10 d/U of flow.
// The standard drag curve (docs/reference.md) gives C_D = 2.735; the staircase (inner) mask on this
// grid settles at 2.557 (-6.5%), the interpolated wall at 2.795 (+2.2%; sphere_drag_bench, and
// 2.788 on the finer far field of 23 x 23 x 46 cells).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fluid_node/solver/models/vans/vans_solver.hpp"
#include "tests/fluid/vans_scene.hpp"

namespace coflux::fluid::vans {
namespace {

constexpr double kStandardCurveRe20 = 2.735;  // docs/reference.md's standard drag curve

TEST(InterpolatedSphereWall, TheDragAt8CellsPerDiameterIsWithin3PercentOfTheStandardCurve) {
  test::VansScene sc = test::sphere_box(20, 8, 12, 12, 12, true);
  sc.cells = "[18, 18, 36]";
  sc.domain = {"core_lo = [0.0, 0.0, 0.01125]", "core_hi = [0.00075, 0.00075, 0.01275]",
               "core_cells = [6, 6, 12]"};
  test::set_fluid_key(sc, "sphere_mask", "\"interpolated\"");
  VansSolver solver(sc.build("sphere_interpolated"));
  for (int s = 0; s < 500; ++s) solver.advance(1e-3, {}, Eigen::Vector3d::Zero());
  const auto rep = solver.report();
  const double cd = rep["metrics"]["drag_coefficient"].get<double>();
  const long forcing = rep["effects"]["immersed_sphere"]["forcing_faces"].get<long>();
  std::printf("C_D %.4f (%+.2f%% from the standard curve), %ld forcing faces\n", cd,
              100 * (cd / kStandardCurveRe20 - 1), forcing);
  EXPECT_GT(forcing, 0);
  // Every cell's divergence stays reachable with the forcing layer held.
  EXPECT_LT(solver.max_relative_divergence(), 1e-9);
  // Measured +2.3% at 10 d/U; the staircase's -6.5% would fail by more than twice the margin.
  EXPECT_NEAR(cd, kStandardCurveRe20, 0.03 * kStandardCurveRe20);
}

}  // namespace
}  // namespace coflux::fluid::vans
