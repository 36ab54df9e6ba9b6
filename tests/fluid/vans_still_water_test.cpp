// Still water under gravity: with the hydrostatic pressure carried analytically the fluid must
// stay exactly at rest and report grad p = rho g at every cell centre, in clear water and in a
// porous bed whose particles transmit the buoyancy reaction (1 - eps) rho g V to the fluid.
#include <gtest/gtest.h>

#include <cmath>

#include "fluid_node/solver/models/vans/vans_solver.hpp"
#include "tests/fluid/vans_scene.hpp"

namespace coflux::fluid::vans {
namespace {

test::VansScene closed_box() {
  test::VansScene sc;
  sc.hi = "[0.06, 0.05, 0.07]";
  sc.cells = "[6, 5, 7]";
  sc.interval = 1e-2;
  sc.gravity = "[0.3, -0.2, -9.81]";  // tilted, so every axis carries a hydrostatic gradient
  return sc;
}

void expect_at_rest_with_hydrostatic_gradient(const VansSolver& solver, double u_tol,
                                              double gp_tol) {
  std::vector<double> u, gp;
  solver.fields(u, gp);
  const Eigen::Vector3d rho_g = 1000.0 * Eigen::Vector3d(0.3, -0.2, -9.81);
  for (size_t c = 0; c < u.size() / 3; ++c)
    for (int a = 0; a < 3; ++a) {
      ASSERT_LE(std::abs(u[3 * c + a]), u_tol) << "cell " << c << " axis " << a;
      ASSERT_LE(std::abs(gp[3 * c + a] - rho_g[a]), gp_tol * rho_g.norm())
          << "cell " << c << " axis " << a;
    }
}

TEST(VansStillWater, ClearWaterStaysExactlyAtRest) {
  auto sc = closed_box();
  VansSolver solver(sc.build());
  for (int i = 0; i < 20; ++i) solver.advance(sc.interval, {}, Eigen::Vector3d::Zero());
  // Exactly: every term is zero in floating point, not merely small.
  expect_at_rest_with_hydrostatic_gradient(solver, 0.0, 0.0);
}

TEST(VansStillWater, PorousBedWithBuoyancyReactionStaysAtRestToRoundOff) {
  auto sc = closed_box();
  VansSolver solver(sc.build());
  const Grid g = [] {
    Grid x;
    x.hi = Eigen::Vector3d(0.06, 0.05, 0.07);
    x.n = {6, 5, 7};
    return x;
  }();
  const size_t n = g.cells();
  std::vector<double> eps(n), us(3 * n, 0.0), force(3 * n), beta(n, 0.0);
  const Eigen::Vector3d gv(0.3, -0.2, -9.81);
  for (size_t c = 0; c < n; ++c) {
    eps[c] = 0.4 + 0.5 * double(c % 7) / 6.0;  // non-uniform, 0.4 .. 0.9
    for (int a = 0; a < 3; ++a)
      force[3 * c + a] = (1.0 - eps[c]) * 1000.0 * gv[a] * g.cell_volume();
  }
  const ParticleView view{eps.data(), us.data(), force.data(), beta.data()};
  for (int i = 0; i < 20; ++i) solver.advance(sc.interval, view, Eigen::Vector3d::Zero());
  // Round-off: the force densities cancel to ~1e-16 rho g, which the projection turns into a
  // pressure; 1e-12 m/s and 1e-12 rho g leave three decades above that.
  expect_at_rest_with_hydrostatic_gradient(solver, 1e-12, 1e-12);
}

// The paper's 42.3 mm column on 9 x 9 cells across, coupled (so the porosity carries each cut
// cell's open share, from 0.52 to 1): with no particles in it and the inlet closed, the water
// must stay at rest. A share that the hydrostatic balance or the projection took differently
// from the middle cells would drive a circulation up the cut cells.
TEST(VansStillWater, ColumnWithOpenSharesStaysAtRest) {
  test::VansScene sc;
  sc.hi = "[0.0423, 0.0423, 0.05]";
  sc.cells = "[9, 9, 10]";
  sc.interval = 2e-4;
  sc.fluid = {"effects = [\"advection\", \"viscosity\", \"gravity\", \"particle_coupling\"]",
              "boundary_z_lo = \"inlet\"",
              "boundary_z_hi = \"outlet\"",
              "inlet_velocity = 0.0",
              "pressure_tolerance = 1e-12",
              "[walls]\ncylinder_axis = [0.02115, 0.02115]\ncylinder_radius = 0.02115"};
  VansSolver solver(sc.build("column_still"));
  const size_t n = 9 * 9 * 10;
  std::vector<double> eps(n, 1.0), us(3 * n, 0.0), force(3 * n, 0.0), beta(n, 0.0);
  const ParticleView view{eps.data(), us.data(), force.data(), beta.data()};
  for (int i = 0; i < 200; ++i) solver.advance(sc.interval, view, Eigen::Vector3d::Zero());
  std::vector<double> u, gp;
  solver.fields(u, gp);
  double worst = 0.0;
  for (double v : u) worst = std::max(worst, std::abs(v));
  // The pressure solve's 1e-12 relative residual on a 1e3 Pa/m gradient leaves ~1e-12 m/s.
  EXPECT_LT(worst, 1e-9) << "spurious current in the still column";
}

}  // namespace
}  // namespace coflux::fluid::vans
