// Hard spheres by NSCD (contacts.model = "nscd"): with no stiffness, a collision is one impulse,
// so the rigid-body results hold exactly (to the Gauss-Seidel tolerance, 1e-9 here), whatever the
// step: head-on restitution, oblique impacts sliding and sticking, and a resting stack whose
// contacts satisfy the unilateral and friction laws to the tolerance.
#include "dem_node/solver/nscd.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "dem_node/solver/dem_solver.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

using test::bead_scene;
using V = Eigen::Vector3d;
constexpr double kR = 0.5 * test::kDiameter;

std::vector<std::string> nscd_sets(std::vector<std::string> more) {
  std::vector<std::string> s{"contacts.model=nscd", "contacts.nscd_tolerance=1e-9",
                             "coupling.interval=1e-4", "dem.substeps=10",
                             "contacts.max_impact_speed=4.0"};
  s.insert(s.end(), more.begin(), more.end());
  return s;
}

// Head-on: the impulse gives a^+ = -e a^- to the sweep tolerance (1e-9), held here to 1e-6.
TEST(Nscd, HeadOnRestitutionIsTheScenesAtThreeSpeeds) {
  for (double v : {0.1, 0.5, 2.0}) {
    const double gap = 3e-5;  // closes within a few steps at every speed
    const auto pp =
        bead_scene({V(0.01 - kR - gap / 2, 0.01, 0.01), V(0.01 + kR + gap / 2, 0.01, 0.01)},
                   {V(v / 2, 0, 0), V(-v / 2, 0, 0)}, nscd_sets({}));
    DemSolver a(pp, grid_from_scene(pp));
    for (int k = 0; k < 20; ++k) a.advance(1e-4);
    EXPECT_NEAR((a.particles().vx[1] - a.particles().vx[0]) / v, 0.9, 1e-6) << v;
    EXPECT_GT(a.report()["effects"]["nscd"]["contacts_found"].get<uint64_t>(), 0u);
    // Never overlapping: hard spheres.
    EXPECT_GE(a.particles().x[1] - a.particles().x[0], 2 * kR - 1e-12);

    const auto pw =
        bead_scene({V(0.01, 0.01, kR + gap)}, {V(0, 0, -v)},
                   nscd_sets({"walls.planes=[\"z_lo\"]", "contacts.wall_restitution=0.8"}));
    DemSolver b(pw, grid_from_scene(pw));
    for (int k = 0; k < 20; ++k) b.advance(1e-4);
    EXPECT_NEAR(b.particles().vz[0] / v, 0.8, 1e-6) << v;
    EXPECT_GE(b.particles().z[0], kR - 1e-12);
  }
}

// Oblique impacts on the floor against the rigid-body results (see contact_collision_test.cpp):
// sliding, v_t' = v_t - mu (1 + e) v_n and w' r = 5/2 mu (1 + e) v_n; sticking (v_t below
// 7/2 mu (1 + e) v_n), the contact point stops: v_t' = w' r = 5/7 v_t. Hard contacts have no
// tangential spring, so these are exact: 1e-6 relative.
TEST(Nscd, ObliqueImpactsMatchTheRigidBodyResults) {
  const double mu = 0.3, e = 0.9, vn = 0.5, threshold = 3.5 * mu * (1 + e) * vn;
  for (double vt : {3.0 * threshold, 0.5 * threshold}) {
    const auto s = bead_scene({V(0.01, 0.01, kR + 1e-5)}, {V(vt, 0, -vn)},
                              nscd_sets({"walls.planes=[\"z_lo\"]", "contacts.wall_restitution=0.9",
                                         "contacts.wall_friction=0.3"}));
    DemSolver solver(s, grid_from_scene(s));
    for (int k = 0; k < 5; ++k) solver.advance(1e-4);
    const auto& p = solver.particles();
    const double jt = vt > threshold ? mu * (1 + e) * vn : 2.0 / 7.0 * vt;
    EXPECT_NEAR(p.vx[0], vt - jt, 1e-6 * vt) << vt;
    EXPECT_NEAR(p.wy[0] * kR, 2.5 * jt, 1e-6 * vt) << vt;
    EXPECT_NEAR(p.vz[0], e * vn, 1e-6 * vn) << vt;
  }
}

// Five beads stacked on the floor under gravity, a step 100 times the soft model's limit: after
// 0.1 s the stack is at rest without overlaps, each step's sweeps converged to the tolerance, at
// any restitution. With e > 0 every contact the sweeps left unloaded recloses at the speed g h that
// gravity gives it in one step; the default bounce speed, 2 |g| h, holds it shut. With every impact
// bounced (nscd_bounce_speed = 0) the stack chatters at about e g h.
TEST(Nscd, RestingStackSatisfiesTheContactLawsToTheToleranceAtAnyRestitution) {
  std::vector<V> pos;
  for (int k = 0; k < 5; ++k) pos.emplace_back(0.01, 0.01, kR + k * (2 * kR + 1e-5) + 1e-5);
  auto stack = [&](double e, std::vector<std::string> more) {
    std::vector<std::string> sets{"walls.planes=[\"z_lo\"]",
                                  "dem.effects=[\"gravity\"]",
                                  "coupling.interval=1e-3",
                                  "contacts.restitution=" + std::to_string(e),
                                  "contacts.wall_restitution=" + std::to_string(e),
                                  "dem.substeps=1",
                                  "contacts.max_impact_speed=0.1"};
    sets.insert(sets.end(), more.begin(), more.end());
    const auto s = bead_scene(pos, std::vector<V>(5, V::Zero()), nscd_sets(sets));
    auto solver = std::make_unique<DemSolver>(s, grid_from_scene(s));
    for (int k = 0; k < 100; ++k) solver->advance(1e-3);
    return solver;
  };
  for (double e : {0.0, 0.5, 0.9}) {
    const auto solver = stack(e, {});
    const auto& p = solver->particles();
    EXPECT_GE(p.z[0], kR - 1e-9) << e;
    for (int k = 1; k < 5; ++k) EXPECT_GE(p.z[k] - p.z[k - 1], 2 * kR - 1e-9) << k << " " << e;
    for (int k = 0; k < 5; ++k) EXPECT_LT(std::abs(p.vz[k]), 1e-6) << k << " " << e;
    const auto r = solver->report()["effects"]["nscd"];
    EXPECT_EQ(r["contacts"].get<uint64_t>(), 5u) << e;  // four pairs and the floor
    EXPECT_LE(r["residual"].get<double>(), 1e-9) << e;
    EXPECT_EQ(r["unconverged_steps"].get<uint64_t>(), 0u) << e;
    // The load has to pass down the stack, one contact per sweep: more than one sweep a step.
    EXPECT_GT(r["sweeps_total"].get<uint64_t>(), 100u * 5u) << e;
  }
  // Every impact bounced: the top bead still moves at a sizeable share of e g h = 8.8 mm/s.
  const auto chattering = stack(0.9, {"contacts.nscd_bounce_speed=0.0"});
  double fastest = 0;
  for (int k = 0; k < 5; ++k) fastest = std::max(fastest, std::abs(chattering->particles().vz[k]));
  EXPECT_GT(fastest, 1e-4);
}

// A bead rolling on the floor under viscous damping at c = 50/s: once it rolls without slip,
// the damping takes the same fraction c h of its speed and of its spin each step, so it goes on
// rolling and its speed falls as (1 - c h)^n exactly (to the sweep tolerance). With the spin left
// undamped, friction would feed the spin's 2/7 of the energy back and the speed fall only at about
// 5/7 c: NSCD's beads have torques too.
TEST(Nscd, ViscousDampingDrainsTheSpinAsWellAsTheSpeed) {
  const double c = 50, h = 1e-3;
  const auto s = bead_scene(
      {V(0.01, 0.01, kR + 1e-7)}, {V(0.1, 0, 0)},
      nscd_sets({"walls.planes=[\"z_lo\"]", "dem.effects=[\"gravity\", \"viscous_damping\"]",
                 "viscous_damping.rate=50", "coupling.interval=1e-3", "dem.substeps=1",
                 "contacts.max_impact_speed=0.1", "contacts.wall_friction=0.3",
                 "contacts.wall_restitution=0.0"}));
  DemSolver solver(s, grid_from_scene(s));
  // Sliding ends after 2 v / (7 mu g) = 10 ms; by 20 ms it rolls.
  for (int k = 0; k < 20; ++k) solver.advance(h);
  const double v1 = solver.particles().vx[0];
  EXPECT_NEAR(solver.particles().wy[0] * kR, v1, 1e-9 * std::abs(v1));  // rolling, no slip
  for (int k = 0; k < 40; ++k) solver.advance(h);
  const auto& p = solver.particles();
  EXPECT_NEAR(p.vx[0] / v1, std::pow(1 - c * h, 40), 1e-6);
  EXPECT_NEAR(p.wy[0] * kR, p.vx[0], 1e-9 * std::abs(v1));
}

TEST(Nscd, SkinTooSmallForTheStepIsRefusedWithTheBound) {
  try {
    const auto s = bead_scene(
        {V(0.01, 0.01, 0.01)}, {V::Zero()},
        nscd_sets({"coupling.interval=1e-3", "dem.substeps=1", "contacts.max_impact_speed=1.0"}));
    DemSolver solver(s, grid_from_scene(s));
    FAIL();
  } catch (const scene::SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("contacts.neighbour_skin"), std::string::npos) << what;
    EXPECT_NE(what.find("at least 2 h v = 0.002 m"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace coflux::dem
