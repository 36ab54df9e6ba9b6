// Hard discs (contacts.model = "nscd" with particles.shape = "disc", the paper's own 2-D DEM): in
// the plane, a collision is one impulse as in 3-D, so the rigid-body results hold to the
// Gauss-Seidel tolerance (1e-9 here): head-on restitution between discs and against a wall at
// three speeds, a sliding impact on the floor, and a resting column of discs whose contacts
// satisfy the unilateral law at any restitution, every centre staying on its plane.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_node/solver/dem_solver.hpp"
#include "dem_node/solver/nscd.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

using test::bead_scene;
using V = Eigen::Vector3d;
constexpr double kR = 0.5 * test::kDiameter, kPlane = 0.001;  // the plane y = 1 mm

// The 2-D box of 20 mm by 20 mm in x and z, one bead thick across y, and NSCD.
std::vector<std::string> hard_disc_sets(std::vector<std::string> more) {
  std::vector<std::string> s{
      "particles.shape=\"disc\"", "domain.hi=[0.02, 0.002, 0.02]", "domain.cells=[2, 1, 2]",
      "contacts.model=nscd",      "contacts.nscd_tolerance=1e-9",  "coupling.interval=1e-4",
      "dem.substeps=10",          "contacts.max_impact_speed=4.0"};
  s.insert(s.end(), more.begin(), more.end());
  return s;
}

TEST(NscdDiscs, HeadOnRestitutionIsTheScenesToTheSweepTolerance) {
  for (double v : {0.1, 0.5, 2.0}) {
    const double gap = 3e-5;
    const auto pp =
        bead_scene({V(0.01 - kR - gap / 2, kPlane, 0.01), V(0.01 + kR + gap / 2, kPlane, 0.01)},
                   {V(v / 2, 0, 0), V(-v / 2, 0, 0)}, hard_disc_sets({}));
    DemSolver a(pp, grid_from_scene(pp));
    for (int k = 0; k < 20; ++k) a.advance(1e-4);
    const auto& p = a.particles();
    EXPECT_NEAR((p.vx[1] - p.vx[0]) / v, 0.9, 1e-6) << v;
    EXPECT_NEAR(p.vx[0] + p.vx[1], 0.0, 1e-12 * v) << v;  // momentum
    EXPECT_GE(p.x[1] - p.x[0], 2 * kR - 1e-12);
    EXPECT_EQ(p.y[0], kPlane);
    EXPECT_EQ(p.y[1], kPlane);

    const auto pw =
        bead_scene({V(0.01, kPlane, kR + gap)}, {V(0, 0, -v)},
                   hard_disc_sets({"walls.planes=[\"z_lo\"]", "contacts.wall_restitution=0.8"}));
    DemSolver b(pw, grid_from_scene(pw));
    for (int k = 0; k < 20; ++k) b.advance(1e-4);
    EXPECT_NEAR(b.particles().vz[0] / v, 0.8, 1e-6) << v;
    EXPECT_GE(b.particles().z[0], kR - 1e-12);
  }
}

// Sliding on the floor in the plane: v_t' = v_t - mu (1 + e) v_n, and the spin about the plane's
// normal w' r = 5/2 mu (1 + e) v_n (the disc has the bead's inertia, 2/5 m r^2).
TEST(NscdDiscs, ASlidingImpactOnTheFloorIsTheRigidBodyResult) {
  const double mu = 0.3, e = 0.9, vn = 0.5, vt = 3.0 * 3.5 * mu * (1 + e) * vn;
  const auto s =
      bead_scene({V(0.01, kPlane, kR + 1e-5)}, {V(vt, 0, -vn)},
                 hard_disc_sets({"walls.planes=[\"z_lo\"]", "contacts.wall_restitution=0.9",
                                 "contacts.wall_friction=0.3"}));
  DemSolver solver(s, grid_from_scene(s));
  for (int k = 0; k < 5; ++k) solver.advance(1e-4);
  const auto& p = solver.particles();
  const double jt = mu * (1 + e) * vn;
  EXPECT_NEAR(p.vx[0], vt - jt, 1e-6 * vt);
  EXPECT_NEAR(p.wy[0] * kR, 2.5 * jt, 1e-6 * vt);
  EXPECT_NEAR(p.vz[0], e * vn, 1e-6 * vn);
  EXPECT_EQ(p.wx[0], 0.0);  // no spin but about the normal
  EXPECT_EQ(p.wz[0], 0.0);
}

// Five discs stacked on the floor under gravity, at a step 100 times the soft model's limit: after
// 0.1 s at rest without overlaps at any restitution (the default bounce speed, 2 |g| h, holds shut
// the contacts gravity recloses: Nscd.RestingStack...), every step's sweeps converged.
TEST(NscdDiscs, ARestingColumnOfDiscsSatisfiesTheContactLawsAtAnyRestitution) {
  std::vector<V> pos;
  for (int k = 0; k < 5; ++k) pos.emplace_back(0.01, kPlane, kR + k * (2 * kR + 1e-5) + 1e-5);
  for (double e : {0.0, 0.9}) {
    const auto s = bead_scene(
        pos, std::vector<V>(5, V::Zero()),
        hard_disc_sets({"walls.planes=[\"z_lo\"]", "dem.effects=[\"gravity\"]",
                        "coupling.interval=1e-3", "contacts.restitution=" + std::to_string(e),
                        "contacts.wall_restitution=" + std::to_string(e), "dem.substeps=1",
                        "contacts.max_impact_speed=0.1"}));
    DemSolver solver(s, grid_from_scene(s));
    for (int k = 0; k < 100; ++k) solver.advance(1e-3);
    const auto& p = solver.particles();
    EXPECT_GE(p.z[0], kR - 1e-9) << e;
    for (int k = 1; k < 5; ++k) EXPECT_GE(p.z[k] - p.z[k - 1], 2 * kR - 1e-9) << k << " " << e;
    for (int k = 0; k < 5; ++k) {
      EXPECT_LT(std::abs(p.vz[k]), 1e-6) << k << " " << e;
      EXPECT_EQ(p.y[k], kPlane) << k;
    }
    const auto r = solver.report()["effects"]["nscd"];
    EXPECT_EQ(r["contacts"].get<uint64_t>(), 5u) << e;
    EXPECT_LE(r["residual"].get<double>(), 1e-9) << e;
    EXPECT_EQ(r["unconverged_steps"].get<uint64_t>(), 0u) << e;
  }
}

}  // namespace
}  // namespace coflux::dem
