// Discs, the 2-D DEM's particles (particles.shape = "disc", dem_node/solver/plane_of_motion.hpp):
// they stay in their plane to the bit through many frictional collisions and fluid forces that push
// across it, collide in the plane as the rigid-body result says, settle at the bead's terminal
// velocity, conserve solid volume in the slab under every porosity model, and a scene that cannot
// hold discs is refused naming its key.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "dem_node/solver/contacts.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

using test::bead_mass;
using test::kDiameter;
using V = Eigen::Vector3d;
constexpr double kR = 0.5 * kDiameter;
const double kVolume = std::numbers::pi * kDiameter * kDiameter * kDiameter / 6.0;

// A 2-D box in x and z, 20 mm each, a bead thick across y (the plane y = 1 mm), walls on its
// four edges.
std::vector<std::string> disc_sets(std::vector<std::string> more = {}) {
  std::vector<std::string> s{"particles.shape=\"disc\"",
                             "domain.hi=[0.02, 0.002, 0.02]",
                             "domain.cells=[2, 1, 2]",
                             "contacts.model=hertz_mindlin",
                             "contacts.youngs_modulus=1e7",
                             "contacts.max_impact_speed=1.0",
                             "coupling.interval=1e-4",
                             "dem.substeps=10",
                             "walls.planes=[\"x_lo\", \"x_hi\", \"z_lo\", \"z_hi\"]"};
  s.insert(s.end(), more.begin(), more.end());
  return s;
}

// Many frictional collisions, with gravity that has a component across the plane and spins the
// scene gives about every axis before the first step is taken: every centre stays on the plane
// and every spin about its normal, exactly.
TEST(Discs, StayInTheirPlaneThroughManyFrictionalCollisions) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<V> pos, vel;
  for (int k = 0; k < 6; ++k)
    for (int i = 0; i < 6; ++i) {
      pos.emplace_back(0.002 + 0.003 * i, 0.001, 0.002 + 0.003 * k);
      vel.emplace_back(u(rng), 0.0, u(rng));
    }
  const auto s =
      test::bead_scene(pos, vel,
                       disc_sets({"dem.effects=[\"gravity\"]", "gravity.g=[0.0, 3.0, -9.81]",
                                  "contacts.friction=0.3", "contacts.wall_friction=0.3",
                                  "contacts.restitution=0.9", "contacts.wall_restitution=0.9"}));
  DemSolver solver(s, grid_from_scene(s));
  const double e0 = solver.kinetic_energy();
  double highest = 0;
  for (const V& x : pos) highest = std::max(highest, x.z());
  uint64_t contacts = 0;
  for (int k = 0; k < 2000; ++k) {  // 0.2 s: each disc meets others and the walls many times
    solver.advance(1e-4);
    contacts += solver.contacts()->touching_pairs() + solver.contacts()->touching_walls();
  }
  const auto& p = solver.particles();
  EXPECT_GT(contacts, 1000u);
  for (size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p.y[i], 0.001) << i;
    ASSERT_EQ(p.vy[i], 0.0) << i;
    ASSERT_EQ(p.wx[i], 0.0) << i;
    ASSERT_EQ(p.wz[i], 0.0) << i;
    ASSERT_TRUE(std::isfinite(p.x[i]) && std::isfinite(p.z[i]) && std::isfinite(p.wy[i]));
  }
  // No energy from nowhere: what the discs have is at most what they started with plus the work
  // of gravity's in-plane part down to the floor.
  const double fall = 9.81 * bead_mass() * double(pos.size()) * (highest - kR);
  EXPECT_LT(solver.kinetic_energy(), e0 + fall);
}

// Oblique impact on the floor, sliding throughout, as the sphere's test in
// contact_collision_test.cpp: v_t' = v_t - mu (1 + e) v_n, w r = 5/2 mu (1 + e) v_n, v_n' = e v_n
// (a disc has the bead's inertia, 2/5 m r^2).
TEST(Discs, SlidingImpactIsTheRigidBodyResultInThePlane) {
  const double mu = 0.3, e = 0.9, vn = 0.5, vt = 3.0 * 3.5 * mu * (1 + e) * vn;
  const auto s = test::bead_scene(
      {V(0.01, 0.001, kR + 1e-5)}, {V(vt, 0, -vn)},
      disc_sets({"dem.effects=[]", "contacts.wall_friction=0.3", "contacts.wall_restitution=0.9",
                 "contacts.youngs_modulus=1e8", "coupling.interval=2e-6",
                 "contacts.max_impact_speed=3.0", "walls.planes=[\"z_lo\"]"}));
  DemSolver solver(s, grid_from_scene(s));
  bool started = false;
  for (int k = 0; k < 100000; ++k) {
    solver.advance(2e-6);
    const bool touching = solver.contacts()->touching_walls() > 0;
    started = started || touching;
    if (started && !touching) break;
  }
  ASSERT_TRUE(started);
  const auto& p = solver.particles();
  const double jt = mu * (1 + e) * vn;
  EXPECT_NEAR(vt - p.vx[0], jt, 0.01 * jt);
  EXPECT_NEAR(p.vz[0], e * vn, 0.01 * e * vn);
  EXPECT_NEAR(p.wy[0] * kR, 2.5 * jt, 0.01 * 2.5 * jt);
  EXPECT_EQ(p.vy[0], 0.0);
  EXPECT_EQ(p.wx[0], 0.0);
  EXPECT_EQ(p.wz[0], 0.0);
}

// A disc falling through still water whose flow crosses the plane at 0.1 m/s settles at the
// bead's terminal velocity: its drag and buoyancy are the bead's, and the cross-flow, which would
// carry a sphere along y, leaves it in its plane. The reference solves the paper's law's balance
// (rho_p - rho_f) V g = C_D(Re) pi rho_f d^2 w^2 / 8 eps^(-m n), w the slip, by bisection.
TEST(Discs, SettleAtTheBeadsTerminalVelocity) {
  const auto s = test::bead_scene(
      {V(0.01, 0.001, 0.19)}, {V(0, 0, 0)},
      {"particles.shape=\"disc\"", "domain.hi=[0.02, 0.002, 0.2]", "domain.cells=[1, 1, 1]",
       "dem.effects=[\"gravity\", \"pressure_gradient\", \"drag\"]", "drag.law=\"paper\"",
       "coupling.interval=1e-3", "dem.substeps=1"});
  const Grid g = grid_from_scene(s);
  DemSolver solver(s, g);
  const double rho_f = 1000.0, mu_f = 1e-3, rho_p = test::kDensity, gz = 9.81;
  const std::vector<double> u{0.0, 0.1, 0.0}, gp{0.0, 0.0, -rho_f * gz};
  double eps = 0;
  for (int k = 0; k < 600; ++k) {
    eps = solver.couple({u.data(), gp.data(), rho_f, mu_f}).porosity[0];
    solver.advance(1e-3);
  }
  const double mn = s.get_double("drag.mn");
  auto excess = [&](double w) {  // drag minus buoyant weight at slip w (vertical)
    const double slip = std::hypot(w, 0.1);
    const double re = eps * rho_f * kDiameter * slip / mu_f;
    const double cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
    return cd * std::numbers::pi * rho_f * kDiameter * kDiameter * slip * w / 8.0 *
               std::pow(eps, -mn) -
           (rho_p - rho_f) * kVolume * gz;
  };
  double lo = 0.01, hi = 1.0;
  for (int k = 0; k < 100; ++k) (excess(0.5 * (lo + hi)) > 0 ? hi : lo) = 0.5 * (lo + hi);
  const auto& p = solver.particles();
  // 0.6 s is twenty relaxation times (v_t / g ~ 0.03 s): the approach is complete to 1e-8.
  EXPECT_NEAR(-p.vz[0], 0.5 * (lo + hi), 1e-4 * 0.5 * (lo + hi));
  EXPECT_EQ(p.vy[0], 0.0);
  EXPECT_EQ(p.y[0], 0.001);
}

// The porosity models put each disc's bead volume in the slab's cells: the sum is the discs'
// volume to round-off, for discs anywhere in the plane, many across cell faces and edges.
TEST(Discs, ConserveSolidVolumeInTheSlabUnderEveryPorosityModel) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0, 0.012), uz(0, 0.01);
  std::vector<V> pos;
  for (int i = 0; i < 30; ++i) pos.emplace_back(ux(rng), 0.001, uz(rng));
  const std::vector<V> vel(pos.size(), V(0.0, 0.0, 0.0));
  for (const std::string model : {"centre", "divided", "kernel"}) {
    const auto s =
        test::bead_scene(pos, vel,
                         {"particles.shape=\"disc\"", "domain.hi=[0.012, 0.002, 0.01]",
                          "domain.cells=[6, 1, 5]", "dem.porosity_model=\"" + model + "\"",
                          "dem.min_porosity=1e-6", "dem.effects=[\"drag\"]"});
    const Grid g = grid_from_scene(s);
    DemSolver solver(s, g);
    const std::vector<double> u(3 * g.cells(), 0.01), gp(3 * g.cells(), 0.0);
    solver.couple({u.data(), gp.data(), 1000.0, 1e-3});
    double cells = 0;
    for (size_t c = 0; c < g.cells(); ++c) cells += solver.cell_solid_volume()[c];
    const double total = double(pos.size()) * kVolume;
    EXPECT_NEAR(cells, total, 1e-12 * total) << model;
  }
}

// A lattice and a pour of discs fill the plane only.
TEST(Discs, LatticeAndPourFillThePlane) {
  for (const std::string init : {"lattice", "pour"}) {
    const auto s =
        test::bead_scene({V(0.01, 0.001, 0.01)}, {V(0, 0, 0)},
                         disc_sets({"particles.init=\"" + init + "\"", "particles.count=40",
                                    "particles.lattice_lo=[0.0, 0.0, 0.0]",
                                    "particles.lattice_hi=[0.02, 0.02, 0.02]",
                                    "particles.pour_hi=[0.02, 0.002, 0.02]"}));
    DemSolver solver(s, grid_from_scene(s));
    const auto& p = solver.particles();
    ASSERT_EQ(p.size(), 40u) << init;
    for (size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.y[i], 0.001) << init;
    for (size_t i = 0; i < p.size(); ++i)
      for (size_t j = i + 1; j < p.size(); ++j)
        EXPECT_GE(std::hypot(p.x[i] - p.x[j], p.z[i] - p.z[j]), kDiameter * (1 - 1e-12)) << init;
  }
}

// Each scene that cannot hold discs is refused, naming the key.
TEST(Discs, ScenesThatCannotHoldDiscsAreRefusedNamingTheKey) {
  struct Case {
    std::vector<V> pos, vel;
    std::vector<std::string> sets;
    std::string key;
  };
  const V on(0.01, 0.001, 0.01), still(0, 0, 0);
  const std::vector<Case> cases{
      {{V(0.01, 0.0012, 0.01)}, {still}, {}, "particles.positions"},
      {{on}, {V(0.1, 0.05, 0.0)}, {}, "particles.velocities"},
      {{on}, {still}, {"walls.planes=[\"y_lo\"]"}, "walls.planes"},
      {{on}, {still}, {"domain.cells=[2, 2, 2]"}, "domain.cells"},
      {{on}, {still}, {"domain.hi=[0.02, 0.0015, 0.02]"}, "domain.hi"},
      {{on},
       {still},
       {"walls.cylinder_axis=[0.01, 0.001]", "walls.cylinder_radius=0.009"},
       "walls.cylinder_radius"},
  };
  for (const auto& c : cases) {
    try {
      const auto s = test::bead_scene(c.pos, c.vel, disc_sets(c.sets));
      DemSolver solver(s, grid_from_scene(s));
      ADD_FAILURE() << c.key << ": accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace coflux::dem
