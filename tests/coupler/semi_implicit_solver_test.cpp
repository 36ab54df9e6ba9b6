// DemSolver's addition for the semi_implicit scheme (refresh_fluid_forces): after couple() with
// u_f(t_k), the forces are recomputed from u_f(t_k + dt) with the same weights, so the porosity
// the fluid already used stays as it was, the new forces and sums are exactly those a couple() at
// the new velocity gives, and the cell sums still balance the particle forces: the explicit force
// plus the drag -beta (u - u_s) the fluid takes (docs/protocol.md, "The interphase momentum").
#include <gtest/gtest.h>

#include <cmath>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/solver/dem_solver.hpp"

namespace coflux::dem {
namespace {

struct Fluid {
  std::vector<double> u, gp;
  FluidView view(const scene::Scene& s) const {
    return {u.data(), gp.data(), s.get_double("fluid.density"), s.get_double("fluid.viscosity")};
  }
};

Fluid uniform(const Grid& g, double uz, double rho) {
  Fluid f;
  f.u.assign(3 * g.cells(), 0.0);
  f.gp.assign(3 * g.cells(), 0.0);
  for (size_t c = 0; c < g.cells(); ++c) {
    f.u[3 * c + 2] = uz;
    f.gp[3 * c + 2] = -9.81 * rho;
  }
  return f;
}

Eigen::Vector3d cell_sum(const std::vector<double>& f) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (size_t c = 0; c < f.size() / 3; ++c)
    s += Eigen::Vector3d(f[3 * c], f[3 * c + 1], f[3 * c + 2]);
  return s;
}

TEST(SemiImplicitForces, RefreshUsesTheNewVelocityWithTheSameWeights) {
  // Three beads in different cells, falling at different speeds, so the drag differs per bead.
  const auto s = scene::Scene::load_file(
      COFLUX_SOURCE_DIR "/launch/scenes/settling_sphere.toml",
      {"particles.positions=[[0.05, 0.05, 0.9], [0.03, 0.07, 0.5], [0.09, 0.01, 0.2]]",
       "particles.velocities=[[0.0, 0.0, -0.1], [0.01, 0.0, -0.2], [0.0, 0.0, 0.0]]",
       "coupling.scheme=\"semi_implicit\""});
  const Grid g = grid_from_scene(s);
  const double rho = s.get_double("fluid.density");
  const Fluid before = uniform(g, 0.0, rho), after = uniform(g, 0.05, rho);

  DemSolver semi(s, g), fresh(s, g);
  const CellSums first = semi.couple(before.view(s));  // a copy: what the fluid was sent
  const CellSums& refreshed = semi.refresh_fluid_forces(after.view(s));
  const CellSums& direct = fresh.couple(after.view(s));

  EXPECT_EQ(refreshed.porosity, first.porosity);
  // Same state, same weights, same fluid: the same floating-point operations, so bit for bit.
  EXPECT_EQ(refreshed.force_on_fluid, direct.force_on_fluid);
  EXPECT_EQ(refreshed.beta, direct.beta);
  EXPECT_EQ(refreshed.solid_velocity, direct.solid_velocity);
  EXPECT_EQ(refreshed.force_on_particles, direct.force_on_particles);
  // The upward flow must change the drag on every falling bead (here by far more than round-off).
  EXPECT_GT((refreshed.force_on_particles - first.force_on_particles).norm(),
            1e-3 * first.force_on_particles.norm());
  // Scheme 3 still holds: what the fluid takes, the explicit force and the drag
  // -beta (u - u_s) at the uniform fluid velocity u, is minus the particle forces, to round-off.
  Eigen::Vector3d fluid_takes = cell_sum(refreshed.force_on_fluid);
  const Eigen::Vector3d u(0.0, 0.0, 0.05);
  double beta_total = 0.0;
  for (size_t c = 0; c < refreshed.beta.size(); ++c) {
    beta_total += refreshed.beta[c];
    for (int a = 0; a < 3; ++a)
      fluid_takes[a] -= refreshed.beta[c] * (u[a] - refreshed.solid_velocity[3 * c + a]);
  }
  EXPECT_GT(beta_total, 0.0);
  EXPECT_LE((fluid_takes + refreshed.force_on_particles).norm(),
            1e-13 * refreshed.force_on_particles.norm());
  // advance() delivers the refreshed forces' impulse.
  EXPECT_EQ(semi.advance(1e-3), refreshed.force_on_particles * 1e-3);
}

TEST(SemiImplicitForces, RefreshBeforeCoupleIsRefused) {
  const auto s = scene::Scene::load_file(COFLUX_SOURCE_DIR "/launch/scenes/settling_sphere.toml");
  const Grid g = grid_from_scene(s);
  DemSolver solver(s, g);
  const Fluid f = uniform(g, 0.0, 1000.0);
  EXPECT_THROW(solver.refresh_fluid_forces(f.view(s)), std::logic_error);
  solver.couple(f.view(s));
  solver.advance(1e-3);
  EXPECT_THROW(solver.refresh_fluid_forces(f.view(s)),
               std::logic_error);  // a new interval needs couple()
}

}  // namespace
}  // namespace coflux::dem
