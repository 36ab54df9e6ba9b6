// Rolling friction (contacts.rolling_friction, wall_rolling_friction: the constant directional
// torque mu_r r_eff F_n against the relative rolling; under nscd an angular impulse bounded by
// mu_r r_eff P_n) under each contact model, through the real DemSolver, against rigid-body
// mechanics:
// - a bead rolling on the floor slows at 5/7 mu_r g (the torque mu_r r m g against rolling, with
//   the floor's friction keeping the contact point at rest: m a (1 + I/(m r^2)) = -mu_r m g), comes
//   to rest and stays there; without rolling friction it rolls on;
// - two beads colliding head-on with opposite spins, no Coulomb friction: each spin falls by
//   mu_r r_eff J / I (J the normal impulse, 2 m_eff v at e = 1), and the two spins' sum is kept.
// NSCD steps at 1 ms where the soft models need 0.5 us: no contact stiffness to resolve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem_node/solver/contacts.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "dem_node/solver/nscd.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

using test::bead_mass;
using test::bead_scene;
using test::kDiameter;
using V = Eigen::Vector3d;

constexpr double kR = 0.5 * kDiameter, kG = 9.81;
constexpr double kYoung = 1e8, kPoisson = 0.25, kStiffness = 1e4;

// Static overlap of a bead resting on the floor under its weight, for each model's normal law
// (Hertz: F = 4/3 E* sqrt(r) delta^1.5 with E* = E / (2 (1 - nu^2)) for like materials).
double resting_overlap(const std::string& model) {
  if (model == "nscd") return 0.0;  // hard spheres
  const double w = bead_mass() * kG;
  if (model == "linear_spring_dashpot") return w / kStiffness;
  const double e_star = kYoung / (2 * (1 - kPoisson * kPoisson));
  return std::pow(3 * w / (4 * e_star * std::sqrt(kR)), 2.0 / 3.0);
}

std::vector<std::string> sets(const std::string& model, std::vector<std::string> more) {
  std::vector<std::string> s{"contacts.model=" + model,
                             "contacts.stiffness=" + std::to_string(kStiffness),
                             "contacts.youngs_modulus=" + std::to_string(kYoung),
                             "contacts.poisson_ratio=" + std::to_string(kPoisson),
                             "contacts.max_impact_speed=1.0",
                             "coupling.interval=5e-6",
                             "dem.substeps=10"};
  if (model == "nscd")
    s.insert(s.end(), {"coupling.interval=1e-3", "dem.substeps=1", "contacts.max_impact_speed=0.5",
                       "contacts.neighbour_skin=1e-3", "contacts.nscd_tolerance=1e-10",
                       "contacts.nscd_max_sweeps=10000"});
  s.insert(s.end(), more.begin(), more.end());
  return s;
}

const char* const kModels[] = {"linear_spring_dashpot", "hertz_mindlin", "nscd"};

// Velocity of the bead after advancing the solver to time t.
double roll_until(DemSolver& solver, double t, double dt) {
  while (solver.time() < t - 0.5 * dt) solver.advance(dt);
  return solver.particles().vx[0];
}

TEST(RollingFriction, ABeadRollingOnTheFloorSlowsAtFiveSeventhsMuRGAndStops) {
  const double mu_r = 0.02, v0 = 0.05, a = 5.0 / 7.0 * mu_r * kG;  // 0.1401 m/s^2
  for (const char* model : kModels) {
    const auto s =
        bead_scene({V(0.002, 0.01, kR - resting_overlap(model))}, {V(v0, 0, 0)},
                   sets(model, {"walls.planes=[\"z_lo\"]", "dem.effects=[\"gravity\"]",
                                "contacts.wall_friction=0.3", "contacts.wall_restitution=0.5",
                                "contacts.wall_rolling_friction=" + std::to_string(mu_r),
                                "domain.hi=[0.04, 0.02, 0.02]"}));
    DemSolver solver(s, grid_from_scene(s));
    solver.mutable_particles().wy[0] = v0 / kR;  // rolling without slip from the start
    const double dt = s.get_double("coupling.interval");
    const double v1 = roll_until(solver, 0.05, dt), v2 = roll_until(solver, 0.25, dt);
    const double measured = (v1 - v2) / 0.2;
    std::printf("%s: deceleration %.6g m/s^2 (5/7 mu_r g = %.6g)\n", model, measured, a);
    EXPECT_NEAR(measured, a, 0.01 * a) << model;
    // Still rolling, not sliding: the contact point is at rest.
    const auto& p = solver.particles();
    EXPECT_NEAR(p.vx[0] - p.wy[0] * kR, 0.0, 1e-3 * v2) << model;
    // v0 / a = 0.357 s: at rest after that, and it stays at rest (no chatter about zero).
    roll_until(solver, 0.45, dt);
    const double x_stop = p.x[0];
    EXPECT_LT(std::abs(p.vx[0]), 1e-5) << model;
    roll_until(solver, 0.6, dt);
    EXPECT_LT(std::abs(p.vx[0]), 1e-5) << model;
    EXPECT_LT(std::abs(p.wy[0]) * kR, 1e-5) << model;
    EXPECT_NEAR(p.x[0], x_stop, 1e-6) << model;
    std::printf("%s: stopped after %.6g m (v0^2 / 2a = %.6g)\n", model, x_stop - 0.002,
                v0 * v0 / (2 * a));
    // Rolled v0^2 / (2 a) = 8.92 mm.
    EXPECT_NEAR(x_stop - 0.002, v0 * v0 / (2 * a), 0.01 * v0 * v0 / (2 * a)) << model;
  }
}

TEST(RollingFriction, WithoutItTheBeadRollsOn) {
  const double v0 = 0.05;
  for (const char* model : kModels) {
    const auto s =
        bead_scene({V(0.002, 0.01, kR - resting_overlap(model))}, {V(v0, 0, 0)},
                   sets(model, {"walls.planes=[\"z_lo\"]", "dem.effects=[\"gravity\"]",
                                "contacts.wall_friction=0.3", "contacts.wall_restitution=0.5",
                                "domain.hi=[0.04, 0.02, 0.02]"}));
    DemSolver solver(s, grid_from_scene(s));
    solver.mutable_particles().wy[0] = v0 / kR;
    EXPECT_NEAR(roll_until(solver, 0.25, s.get_double("coupling.interval")), v0, 1e-4 * v0)
        << model;
  }
}

TEST(RollingFriction, HeadOnCollisionOfSpinningBeadsLosesMuRReffJOverIOfEachSpin) {
  const double mu_r = 0.1, v = 0.5, w0 = 1000.0;
  const double m = bead_mass(), inertia = 0.4 * m * kR * kR;
  const double j = 2 * (0.5 * m) * (2 * v);           // e = 1: the normal impulse 2 m_eff v_rel
  const double dw = mu_r * (0.5 * kR) * j / inertia;  // 118.75 rad/s
  for (const char* model : kModels) {
    const auto s =
        bead_scene({V(0.008, 0.01, 0.01), V(0.0105, 0.01, 0.01)}, {V(v, 0, 0), V(-v, 0, 0)},
                   sets(model, {"contacts.friction=0.0", "contacts.restitution=1.0",
                                "contacts.rolling_friction=" + std::to_string(mu_r),
                                "contacts.max_impact_speed=1.0", "contacts.neighbour_skin=2e-3"}));
    DemSolver solver(s, grid_from_scene(s));
    solver.mutable_particles().wy[0] = w0;
    solver.mutable_particles().wy[1] = -w0;
    const double dt = s.get_double("coupling.interval");
    bool started = false;
    for (int k = 0; k < 200000; ++k) {
      solver.advance(dt);
      const bool touching = solver.contacts() ? solver.contacts()->touching_pairs() > 0
                                              : solver.nscd()->touching() > 0;
      started = started || touching;
      if (started && !touching) break;
    }
    ASSERT_TRUE(started) << model;
    const auto& p = solver.particles();
    std::printf("%s: spins %.6g and %.6g rad/s (expected +-%.6g)\n", model, p.wy[0], p.wy[1],
                w0 - dw);
    EXPECT_NEAR(p.wy[0], w0 - dw, 0.01 * dw) << model;
    EXPECT_NEAR(p.wy[1], -(w0 - dw), 0.01 * dw) << model;
    EXPECT_NEAR(p.wy[0] + p.wy[1], 0.0, 1e-9 * w0) << model;
    EXPECT_NEAR(p.vx[0], -v, 1e-3 * v) << model;  // the normal rebound is untouched
  }
}

}  // namespace
}  // namespace coflux::dem
