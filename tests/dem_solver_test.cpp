// The DEM library alone, no DDS: the paper's drag law against its formula, the cell sums equal
// and opposite to the particle forces, and a bead that settles to the law's terminal velocity.
#include "dem_node/solver/dem_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/solver/drag_law.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::dem {
namespace {

scene::Scene settling(std::vector<std::string> sets = {}) {
  return scene::Scene::load_file(test::source("launch/scenes/settling_sphere.toml"), sets);
}

TEST(PaperDrag, MatchesItsFormulaAtFivePoints) {
  const double mn = 3.0;
  const auto s = settling({"drag.mn=3.0"});
  const auto law = DragLawRegistry::instance().make("paper", s);
  const double d = 2e-3, rho = 1000, mu = 1e-3;
  // (Re, eps) spanning Stokes, transition, and above the Re = 1000 switch.
  for (auto [re, eps] :
       {std::pair{0.1, 0.4}, {5.0, 0.6}, {50.0, 0.8}, {500.0, 0.95}, {3000.0, 0.99}}) {
    const double slip = re * mu / (eps * rho * d);
    const double cd = re < 1000 ? 24.0 / re * (1 + 0.15 * std::pow(re, 0.687)) : 0.44;
    const double force =
        cd * std::numbers::pi * rho * d * d * slip * slip / 8.0 * std::pow(eps, -mn);
    const double got = law->coefficient({d, slip, eps, rho, mu}) * slip;
    EXPECT_NEAR(got, force, 1e-12 * force) << "Re " << re << " eps " << eps;
  }
}

TEST(PaperDrag, UnknownLawListsTheKnownOnes) {
  const auto s = settling();
  try {
    DragLawRegistry::instance().make("stokes_please", s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    // Every registered law, in the registry's order (a law added later is listed too).
    const auto& laws = DragLawRegistry::instance();
    ASSERT_TRUE(laws.has("paper") && laws.has("di_felice"));
    EXPECT_NE(std::string(e.what()).find("known: " + laws.names_joined() + ")"), std::string::npos)
        << e.what();
  }
}

TEST(DemSolver, CellSumsAreEqualAndOppositeToParticleForces) {
  // Many beads in flowing water, at random places: sum over cells of F_pf = -sum of particle
  // forces.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(0.001, 0.099), uz(0.05, 0.95);
  std::ostringstream pos;
  pos.precision(17);
  pos << "particles.positions=[";
  for (int i = 0; i < 200; ++i)
    pos << (i ? "," : "") << "[" << ux(rng) << "," << ux(rng) << "," << uz(rng) << "]";
  pos << "]";
  const auto s = settling({pos.str()});
  const Grid g = grid_from_scene(s);
  DemSolver solver(s, g);
  std::vector<double> u(3 * g.cells()), gp(3 * g.cells());
  for (size_t c = 0; c < g.cells(); ++c) {
    u[3 * c] = 0.01 * std::sin(double(c));
    u[3 * c + 2] = 0.05;
    gp[3 * c + 2] = -9810.0;
  }
  const CellSums& sums = solver.couple({u.data(), gp.data(), 1000.0, 1e-3});
  Eigen::Vector3d on_fluid = Eigen::Vector3d::Zero();
  for (size_t c = 0; c < g.cells(); ++c)
    on_fluid += Eigen::Vector3d(sums.force_on_fluid[3 * c], sums.force_on_fluid[3 * c + 1],
                                sums.force_on_fluid[3 * c + 2]);
  EXPECT_LE((on_fluid + sums.force_on_particles).norm(), 1e-14 * sums.force_on_particles.norm());
  // Solid volume: the particles' volume, to round-off.
  const double vp = 200 * std::numbers::pi * 8e-9 / 6.0;
  EXPECT_NEAR(sums.solid_volume, vp, 1e-14 * vp);
  double solid_from_eps = 0;
  for (double e : sums.porosity) solid_from_eps += (1.0 - e) * g.cell_volume();
  EXPECT_NEAR(solid_from_eps, vp, 1e-12 * vp);
}

TEST(DemSolver, TheExchangeReadsTheFluidOnlyInTheCellsItSaysItReads) {
  // The DEM asks the fluid for fluid_cells_read() only (FieldRequest) and gets NaN elsewhere: a
  // read outside that span would turn a force into NaN. Kernel weights reach the neighbours.
  std::ostringstream pos;
  pos << "particles.positions=[";
  for (int i = 0; i < 40; ++i)
    pos << (i ? "," : "") << "[" << 0.03 + 0.001 * i << ",0.05," << 0.3 + 0.002 * i << "]";
  pos << "]";
  for (const char* model : {"kernel", "centre", "divided"}) {
    const auto s = settling({pos.str(), std::string("dem.porosity_model=\"") + model + "\""});
    const Grid g = grid_from_scene(s);
    DemSolver solver(s, g);
    const auto read = solver.fluid_cells_read();
    ASSERT_TRUE(read.has_value()) << model;
    const uint32_t lo = read->first, hi = read->first + read->second;
    EXPECT_LT(read->second, g.cells() / 4) << model;  // the bead column, not the tank
    std::vector<double> u(3 * g.cells(), std::numeric_limits<double>::quiet_NaN()), gp = u;
    for (size_t c = lo; c < hi; ++c)
      for (int a = 0; a < 3; ++a)
        u[3 * c + a] = a == 2 ? 0.05 : 0.0, gp[3 * c + a] = a == 2 ? -9810.0 : 0.0;
    const CellSums& sums = solver.couple({u.data(), gp.data(), 1000.0, 1e-3});
    EXPECT_TRUE(std::isfinite(sums.force_on_particles.norm())) << model;
    EXPECT_GT(sums.force_on_particles.z(), 0.0) << model;  // the upflow drags the beads up
  }
  // The Saffman lift's vorticity differentiates the fluid across neighbours and periodic sides:
  // that one reads every cell.
  DemSolver lifted(settling({pos.str(), "dem.effects=[\"gravity\", \"drag\", \"saffman_lift\"]"}),
                   grid_from_scene(settling()));
  EXPECT_FALSE(lifted.fluid_cells_read().has_value());
}

TEST(DemSolver, BeadSettlesToTheTerminalVelocityOfItsDragLaw) {
  const auto s = settling();
  const Grid g = grid_from_scene(s);
  DemSolver solver(s, g);
  std::vector<double> u(3 * g.cells(), 0.0), gp(3 * g.cells(), 0.0);
  for (size_t c = 0; c < g.cells(); ++c) gp[3 * c + 2] = -1000.0 * 9.81;
  for (int k = 0; k < 1000; ++k) {
    solver.couple({u.data(), gp.data(), 1000.0, 1e-3});
    solver.advance(1e-3);
  }
  const double eps = 1.0 - std::numbers::pi * 8e-9 / 6.0 / g.cell_volume();
  const double vt = test::paper_terminal_velocity(2e-3, 2442, 1000, 1e-3, 9.81, eps, 4.7);
  EXPECT_NEAR(-solver.particles().vz[0], vt, 1e-3 * vt);
  EXPECT_NEAR(solver.particles().vx[0], 0.0, 1e-15);
}

TEST(DemSolver, EffectsNotInTheSceneAreNotBuiltAndDoNoWork) {
  const auto s = settling({"dem.effects=[\"gravity\"]"});
  const Grid g = grid_from_scene(s);
  DemSolver solver(s, g);
  std::vector<double> u(3 * g.cells(), 0.0), gp(3 * g.cells(), 0.0);
  solver.couple({u.data(), gp.data(), 1000.0, 1e-3});
  solver.advance(1e-3);
  const auto r = solver.report();
  EXPECT_EQ(r["effects"].size(), 1u);
  EXPECT_FALSE(r["effects"].contains("drag"));
  EXPECT_EQ(r["effects"]["gravity"]["calls"].get<int>(), 10);
  // Free fall only: v = g t exactly for symplectic Euler in velocity.
  EXPECT_NEAR(solver.particles().vz[0], -9.81e-3, 1e-15);
}

}  // namespace
}  // namespace coflux::dem
