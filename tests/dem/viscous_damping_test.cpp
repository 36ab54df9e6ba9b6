// The viscous_damping effect (dem_node/solver/effects/viscous_damping.cpp), which settles beds: a
// free bead's velocity and spin decay as the explicit step of dv/dt = -c v says, (1 - c h)^n after
// n steps, which tends to exp(-c t); a rate the explicit step cannot carry is refused.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_node/solver/dem_solver.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

using V = Eigen::Vector3d;

TEST(ViscousDamping, FreeBeadDecaysAsTheExplicitStepOfMinusCv) {
  const double c = 50.0, h = 1e-5;
  const auto s = test::bead_scene({V(0.01, 0.01, 0.01)}, {V(0.1, -0.05, 0.02)},
                                  {"dem.effects=[\"viscous_damping\"]", "viscous_damping.rate=50",
                                   "contacts.model=linear_spring_dashpot", "contacts.stiffness=200",
                                   "coupling.interval=1e-4", "dem.substeps=10"});
  DemSolver solver(s, grid_from_scene(s));
  solver.mutable_particles().wz[0] = 10.0;
  const int intervals = 200;  // 2,000 steps, 0.02 s: c t = 1
  for (int k = 0; k < intervals; ++k) solver.advance(1e-4);
  const double decay = std::pow(1.0 - c * h, 10 * intervals);
  const auto& p = solver.particles();
  EXPECT_NEAR(p.vx[0], 0.1 * decay, 1e-12);
  EXPECT_NEAR(p.vy[0], -0.05 * decay, 1e-12);
  EXPECT_NEAR(p.wz[0], 10.0 * decay, 1e-10);
  EXPECT_NEAR(decay, std::exp(-1.0), 1e-3 * std::exp(-1.0));  // the step's error, c h / 2
}

TEST(ViscousDamping, RateAboveTheExplicitLimitIsRefused) {
  try {
    const auto s = test::bead_scene({V(0.01, 0.01, 0.01)}, {V(0, 0, 0)},
                                    {"dem.effects=[\"viscous_damping\"]",
                                     "viscous_damping.rate=20000", "coupling.interval=1e-4"});
    DemSolver solver(s, grid_from_scene(s));
    ADD_FAILURE() << "accepted c h = 0.2";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("viscous_damping.rate"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("c h = 0.2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coflux::dem
