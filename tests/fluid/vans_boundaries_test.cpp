// Boundary keys of the vans solver: refused combinations name the file, line and key; an inlet
// ramp given as a (t, U) table delivers the volume its integral says.
#include <gtest/gtest.h>

#include <string>

#include "fluid_node/solver/models/vans/vans_solver.hpp"
#include "tests/fluid/vans_scene.hpp"

namespace coflux::fluid::vans {
namespace {

std::string error_of(const test::VansScene& sc) {
  try {
    VansSolver solver(sc.build("bad"));
  } catch (const scene::SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(VansBoundaries, PeriodicOnOneSideOnlyIsRefusedNamingTheKey) {
  test::VansScene sc;
  sc.fluid = {"boundary_x_lo = \"periodic\""};
  const std::string e = error_of(sc);
  EXPECT_NE(e.find("bad.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("fluid.boundary_x_hi"), std::string::npos) << e;
}

TEST(VansBoundaries, UnknownEffectIsRefusedListingTheKnownOnes) {
  test::VansScene sc;
  sc.fluid = {"effects = [\"advection\", \"k_epsilon\"]"};
  const std::string e = error_of(sc);
  EXPECT_NE(e.find("fluid.effects"), std::string::npos) << e;
  EXPECT_NE(
      e.find(
          "known: advection, gravity, immersed_sphere, particle_coupling, smagorinsky, viscosity"),
      std::string::npos)
      << e;
}

TEST(VansBoundaries, InletTableWithOddLengthIsRefused) {
  test::VansScene sc;
  sc.fluid = {"boundary_z_lo = \"inlet\"", "boundary_z_hi = \"outlet\"",
              "inlet_table = [0.0, 0.01, 0.5]"};
  EXPECT_NE(error_of(sc).find("fluid.inlet_table"), std::string::npos);
}

TEST(VansBoundaries, InletRampDeliversItsIntegral) {
  // U(t) = 0 -> 0.02 m/s linearly over 0.1 s, then held: over 0.2 s the inflow is
  // A (0.1 * 0.01 + 0.1 * 0.02), A = 0.02^2 m^2. The solver takes U at the end of each substep
  // (1 ms here), a right Riemann sum, which adds exactly A * 0.02 * 0.001 / 2 on the ramp.
  test::VansScene sc;
  sc.hi = "[0.02, 0.02, 0.04]";
  sc.cells = "[4, 4, 8]";
  sc.fluid = {"boundary_z_lo = \"inlet\"", "boundary_z_hi = \"outlet\"",
              "inlet_table = [0.0, 0.0, 0.1, 0.02]",
              "effects = [\"advection\", \"viscosity\", \"gravity\"]"};
  VansSolver solver(sc.build());
  for (int i = 0; i < 200; ++i) solver.advance(1e-3, {}, Eigen::Vector3d::Zero());
  ASSERT_EQ(solver.substeps(), 200u);
  const double area = 0.02 * 0.02,
               want = area * (0.1 * 0.01 + 0.1 * 0.02) + area * 0.02 * 0.001 / 2;
  EXPECT_NEAR(solver.inlet_volume(), want, 1e-9 * want);
  // Clear water is incompressible: what came in went out.
  EXPECT_NEAR(solver.outflow_volume(), 0.0, 1e-9 * want);
}

}  // namespace
}  // namespace coflux::fluid::vans
