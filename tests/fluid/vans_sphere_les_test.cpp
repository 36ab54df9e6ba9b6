// The immersed sphere (Brinkman penalisation) and the Smagorinsky eddy viscosity.
//  1. Mirror planes: a sphere centred on the corner of two slip faces is a quarter of the sphere in
//     the full box; the effect counts its force four times. On the same cells the quarter box and
//     the full box are the same discrete problem (a slip face is the MAC grid's mirror: zero
//     normal velocity, the tangential ghost equal to the inner value, zero flux), so the drag must
//     agree to the pressure solver's tolerance.
//  2. C_D at Re 20 on a cheap mesh (4 cells per diameter, a box 4 d wide, 8 d/U from the free
//     stream) against the standard drag curve (docs/reference.md), inner mask.
//  3. Smagorinsky in a uniform shear u_x = g z: |S| = g exactly on the MAC stencil (linear fields
//     are differentiated exactly, the wall ghosts are exact for them), so nu_t = (C_s Delta)^2 g;
//     and div(nu_t grad u) = 0, so the flow does not change.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fluid_node/solver/models/vans/vans_solver.hpp"
#include "tests/fluid/vans_scene.hpp"

namespace coflux::fluid::vans {
namespace {

double drag_after(const test::VansScene& sc, double t, double* re = nullptr) {
  VansSolver solver(sc.build("sphere"));
  for (double s = 0; s < t * (1 - 1e-9); s += 1e-3)
    solver.advance(1e-3, {}, Eigen::Vector3d::Zero());
  const auto m = solver.report()["metrics"];
  if (re) *re = m["reynolds"].get<double>();
  return m["drag_coefficient"].get<double>();
}

TEST(VansImmersedSphere, QuarterBoxWithMirrorPlanesEqualsTheFullBox) {
  // 4 cells per diameter, 1 d/U into the start-up (the comparison needs no steady state).
  const double quarter = drag_after(test::sphere_box(20, 4, 1.5, 1.5, 3, true), 0.05);
  const double full = drag_after(test::sphere_box(20, 4, 1.5, 1.5, 3, false), 0.05);
  std::printf("C_D after 1 d/U: quarter box %.9f, full box %.9f\n", quarter, full);
  EXPECT_GT(quarter, 1.0);
  // Two different linear systems, each solved to 1e-10 relative residual: 1e-6 is wide.
  EXPECT_NEAR(quarter, full, 1e-6 * full);
}

TEST(VansImmersedSphere, DragCoefficientAtRe20OnACheapMesh) {
  double re = 0;
  const double cd = drag_after(test::sphere_box(20, 4, 2, 2, 4, true), 0.4, &re);
  const double standard = 24.0 / re * (1 + 0.1935 * std::pow(re, 0.6305));  // 20 <= Re <= 260
  std::printf("Re %.3g: C_D %.4f, standard curve %.4f, error %+.1f%%\n", re, cd, standard,
              100 * (cd / standard - 1));
  EXPECT_NEAR(re, 20.0, 1e-9);
  // Measured (docs/sphere-drag.md), two errors of opposite sign: at 4 cells per diameter the
  // inner mask drags 6.7% less than the standard curve (2.551 in a box 8 d wide), and this box,
  // 4 d wide with slip sides that mirror the sphere every 4 d, adds 10.9% of confinement drag
  // (2.8285 / 2.551); the net is +3.4%. The band of 10% is three times that net and fails for a
  // change that moves C_D up by 6.6% or down by 13% (a mask as smooth as `centred`, +14% at this
  // mesh, or a leaking sphere), and for a wrong mirror factor (x2, x4) or reference area.
  EXPECT_NEAR(cd, standard, 0.10 * standard);
}

TEST(VansSmagorinsky, EddyViscosityOfAUniformShearIsCsDeltaSquaredTimesTheShearRate) {
  test::VansScene sc;
  sc.hi = "[0.004, 0.002, 0.004]";
  sc.cells = "[4, 2, 8]";
  sc.gravity = "[0.0, 0.0, 0.0]";
  const double g = 5.0;  // 1/s
  sc.fluid = {"effects = [\"smagorinsky\"]",  "boundary_x_lo = \"periodic\"",
              "boundary_x_hi = \"periodic\"", "boundary_y_lo = \"periodic\"",
              "boundary_y_hi = \"periodic\"", "wall_velocity_z_hi = [0.02, 0.0, 0.0]",
              "smagorinsky_constant = 0.17"};
  VansSolver solver(sc.build("les"));
  solver.set_velocity([&](const Eigen::Vector3d& x) { return Eigen::Vector3d(g * x.z(), 0, 0); });
  const auto before = solver.state().u[0];
  solver.step(1e-3);
  const double delta = std::cbrt(1e-3 * 1e-3 * 0.5e-3);
  const double want = 0.17 * 0.17 * delta * delta * g;
  const double got = solver.report()["effects"]["smagorinsky"]["max_eddy_viscosity"].get<double>();
  EXPECT_NEAR(got, want, 1e-12 * want);
  const auto& after = solver.state().u[0];
  for (size_t f = 0; f < after.size(); ++f) EXPECT_NEAR(after[f], before[f], 1e-12);
}

}  // namespace
}  // namespace coflux::fluid::vans
