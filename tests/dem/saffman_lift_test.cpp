// The Saffman lift effect (dem.effects = ["saffman_lift"]) through the real DemSolver, against
// Saffman's formula written in his own form, F = 6.46 mu a^2 |u_f - v| sqrt(G / nu), across the
// flow towards the faster fluid for a bead that lags it. The fluid is a linear shear u_x = G z on
// the coupling grid, for which the cell vorticity (central differences) is exact, and the bead sits
// at a cell centre with the centre porosity model, so the comparison is to round-off. The fluid
// takes the opposite force (Newton's third law through the cell sums).
#include <gtest/gtest.h>

#include <cmath>

#include "dem_node/solver/dem_solver.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

using test::bead_scene;
using test::kDiameter;
using V = Eigen::Vector3d;

constexpr double kShear = 10.0, kMu = 1e-3, kRho = 1000.0;

struct Lifted {
  V on_particle, on_fluid;
};

// A bead at the centre of cell (1, 1, 1) of a 4 x 4 x 4 grid over 20 mm, moving at v, in u_x = G z.
Lifted lift_at(const V& v) {
  const auto s =
      bead_scene({V(0.0075, 0.0075, 0.0075)}, {v},
                 {"domain.cells=[4, 4, 4]", "dem.effects=[\"saffman_lift\"]",
                  "dem.porosity_model=\"centre\"", "fluid.viscosity=1e-3", "fluid.density=1000.0"});
  const Grid g = grid_from_scene(s);
  DemSolver solver(s, g);
  std::vector<double> u(3 * g.cells(), 0.0), grad_p(3 * g.cells(), 0.0);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) u[3 * g.index(i, j, k)] = kShear * g.centre(i, j, k).z();
  const CellSums& sums = solver.couple({u.data(), grad_p.data(), kRho, kMu});
  Lifted out{sums.force_on_particles, V::Zero()};
  for (size_t c = 0; c < g.cells(); ++c)
    out.on_fluid += V(sums.force_on_fluid[3 * c], sums.force_on_fluid[3 * c + 1],
                      sums.force_on_fluid[3 * c + 2]);
  return out;
}

double saffman(double slip) {
  const double a = 0.5 * kDiameter, nu = kMu / kRho;
  return 6.46 * kMu * a * a * slip * std::sqrt(kShear / nu);
}

TEST(SaffmanLift, ABeadLaggingAShearFlowRisesTowardsTheFasterFluidAsSaffmanSays) {
  const double u_here = kShear * 0.0075;  // 0.075 m/s at the bead's height
  const Lifted at_rest = lift_at(V::Zero());
  EXPECT_NEAR(at_rest.on_particle.z(), saffman(u_here), 1e-12 * saffman(u_here));
  EXPECT_NEAR(at_rest.on_particle.x(), 0.0, 1e-20);
  EXPECT_NEAR(at_rest.on_particle.y(), 0.0, 1e-20);
  EXPECT_NEAR((at_rest.on_fluid + at_rest.on_particle).norm(), 0.0, 1e-12 * saffman(u_here));

  // Leading the fluid by as much: pushed the other way; moving with it: no lift.
  const Lifted leading = lift_at(V(2 * u_here, 0, 0));
  EXPECT_NEAR(leading.on_particle.z(), -saffman(u_here), 1e-12 * saffman(u_here));
  EXPECT_NEAR(lift_at(V(u_here, 0, 0)).on_particle.norm(), 0.0, 1e-20);
}

}  // namespace
}  // namespace coflux::dem
