// Pouring 5,000 glass beads (d = 2 mm, e = 0.9, mu = 0.3 for bead-bead and bead-wall pairs) into
// the paper's 42.3 mm column (cylinder wall and floor) under gravity, once per contact model: the
// settled bed's packing fraction lies between 0.58 and 0.64 (random packings of frictional
// spheres: poured beds of glass beads settle at 0.59-0.62, below random close packing, 0.64, and
// above random loose packing of mu = 0.3 spheres, about 0.58), and the settled bed stays at rest:
// no bead moves more than 1e-6 m over the next second, NSCD included, at a step twenty times the
// soft models'.
//
// NOT YET VERIFIED, hence DISABLED_ (run with --gtest_also_run_disabled_tests): on the shared
// machine a model's pour did not finish within 25 min of wall time (a few minutes of CPU), far over
// the suite's budget; the settling criterion (max speed below 1e-4 m/s) may be too strict for
// e = 0.9, so the pour runs to its 2 s cap. To do: measure, then cut the cost (one settled bed
// per model saved to HDF5 and reused, a KE criterion, a larger softened step).
//
// The soft models are softened (k_n = 200 N/m, E = 5e5 Pa) so the step can be 5e-5 s: the
// packing of a poured bed is set by friction and restitution, not by the stiffness, as long as
// the overlaps stay small (here the static overlap at the bottom of the bed is below 1% of d).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <unordered_map>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/dem_solver.hpp"
#include "dem_node/nscd.hpp"

namespace coflux::dem {
namespace {

constexpr double kD = 2e-3, kR = 0.02115;  // bead diameter, column radius, m
constexpr int kBeads = 5000;

// The pour box is the column up to 50 mm: a cloud of solid fraction 0.3 (random addition fills it
// quickly), falling at most 25 mm onto the bed below, impacts under 1 m/s.
const char* kColumn = R"([scene]
name = "pour"
duration = 2.0
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.0423, 0.0423, 0.06]
cells = [2, 2, 3]
[coupling]
interval = 1.0e-3
[fluid]
density = 1000.0
viscosity = 1.0e-3
[particles]
diameter = 2.0e-3
density = 2442.0
init = "pour"
count = 5000
pour_lo = [0.0, 0.0, 0.0]
pour_hi = [0.0423, 0.0423, 0.05]
[dem]
effects = ["gravity"]
[contacts]
restitution = 0.9
wall_restitution = 0.9
friction = 0.3
wall_friction = 0.3
max_impact_speed = 1.0
[walls]
planes = ["z_lo"]
cylinder_axis = [0.02115, 0.02115]
cylinder_radius = 0.02115
)";

double max_speed(const Particles& p) {
  double v2 = 0;
  for (size_t i = 0; i < p.size(); ++i)
    v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  return std::sqrt(v2);
}

// Advances in 0.05 s chunks until no bead is faster than 1e-4 m/s (at most 2 s); returns the time.
double settle(DemSolver& solver) {
  while (solver.time() < 2.0) {
    for (int k = 0; k < 50; ++k) solver.advance(1e-3);
    if (max_speed(solver.particles()) < 1e-4) break;
  }
  return solver.time();
}

// Solid fraction of the bed's interior, where the field measures a packing: a cylinder 2 d inside
// the wall, from 2 d above the floor to 3 d below the highest bead centre (the wall and the floor
// order the beads in layers for a few diameters, and the top surface is rough by a diameter).
// Sampled on a 0.1 mm grid (d / 20): a plane of samples cuts each bead in discs whose area errors
// average out, about 1e-3 on the fraction, far inside the 0.03 margins.
double interior_packing(const Particles& p) {
  double zmax = 0;
  for (size_t i = 0; i < p.size(); ++i) zmax = std::max(zmax, p.z[i]);
  const double z0 = 2 * kD, z1 = zmax - 3 * kD, r_in = kR - 2 * kD, step = kD / 20;
  // Beads binned on a d grid: a sample point lies only in beads of its own and the next bins.
  auto key = [](int i, int j, int k) {
    return (uint64_t(uint32_t(i)) << 42) ^ (uint64_t(uint32_t(j)) << 21) ^ uint64_t(uint32_t(k));
  };
  std::unordered_map<uint64_t, std::vector<uint32_t>> bins;
  for (size_t i = 0; i < p.size(); ++i)
    bins[key(int(p.x[i] / kD), int(p.y[i] / kD), int(p.z[i] / kD))].push_back(uint32_t(i));
  uint64_t inside = 0, solid = 0;
  for (double z = z0 + 0.5 * step; z < z1; z += step)
    for (double y = kR - r_in + 0.5 * step; y < kR + r_in; y += step)
      for (double x = kR - r_in + 0.5 * step; x < kR + r_in; x += step) {
        if (std::hypot(x - kR, y - kR) > r_in) continue;
        ++inside;
        const int bx = int(x / kD), by = int(y / kD), bz = int(z / kD);
        bool hit = false;
        for (int k = bz - 1; k <= bz + 1 && !hit; ++k)
          for (int j = by - 1; j <= by + 1 && !hit; ++j)
            for (int i = bx - 1; i <= bx + 1 && !hit; ++i) {
              const auto it = bins.find(key(i, j, k));
              if (it == bins.end()) continue;
              for (uint32_t b : it->second) {
                const double dx = x - p.x[b], dy = y - p.y[b], dz = z - p.z[b];
                if (dx * dx + dy * dy + dz * dz < 0.25 * kD * kD) {
                  hit = true;
                  break;
                }
              }
            }
        solid += hit;
      }
  EXPECT_GT(z1 - z0, 5 * kD) << "the bed is too shallow for an interior";
  return double(solid) / double(inside);
}

double largest_displacement(const Particles& a, const Particles& b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::hypot(a.x[i] - b.x[i], a.y[i] - b.y[i], a.z[i] - b.z[i]));
  return m;
}

// Pours, checks the packing, then runs 1 s more on a solver built with `rest_sets` (NSCD's large
// step) from the settled state, or on the same one, and checks the creep.
void pour_settle_rest(const std::vector<std::string>& sets,
                      const std::vector<std::string>& rest_sets = {}) {
  const auto s = scene::Scene::load_text(kColumn, "pour.toml", sets);
  DemSolver solver(s, grid_from_scene(s));
  ASSERT_EQ(solver.particles().size(), size_t(kBeads));
  const double t = settle(solver);
  ASSERT_LT(t, 2.0) << "the bed did not come to rest (max speed " << max_speed(solver.particles())
                    << " m/s)";
  const double phi = interior_packing(solver.particles());
  EXPECT_GE(phi, 0.58) << "settled after " << t << " s";
  EXPECT_LE(phi, 0.64) << "settled after " << t << " s";
  ::testing::Test::RecordProperty("packing_fraction", std::to_string(phi));
  std::printf("packing fraction %.4f (settled after %.2f s)\n", phi, t);

  std::unique_ptr<DemSolver> rest;
  DemSolver* r = &solver;
  if (!rest_sets.empty()) {
    std::vector<std::string> all = sets;
    all.insert(all.end(), rest_sets.begin(), rest_sets.end());
    const auto rs = scene::Scene::load_text(kColumn, "rest.toml", all);
    rest = std::make_unique<DemSolver>(rs, grid_from_scene(rs));
    rest->mutable_particles() = solver.particles();
    r = rest.get();
  }
  const Particles start = r->particles();
  const double t0 = r->time();
  while (r->time() < t0 + 1.0 - 1e-9) r->advance(1e-3);
  const double moved = largest_displacement(start, r->particles());
  EXPECT_LT(moved, 1e-6);
  std::printf("largest displacement over 1 s at rest %.3e m\n", moved);
}

TEST(Pour, DISABLED_LinearSpringDashpotBedPacksAndStaysAtRest) {
  pour_settle_rest(
      {"contacts.model=linear_spring_dashpot", "contacts.stiffness=200", "dem.substeps=20"});
}

TEST(Pour, DISABLED_HertzMindlinBedPacksAndStaysAtRest) {
  pour_settle_rest(
      {"contacts.model=hertz_mindlin", "contacts.youngs_modulus=5e5", "dem.substeps=20"});
}

// Poured at 2e-4 s (the skin must see 2 h v at 1 m/s impacts), at rest at 1e-3 s: twenty times the
// soft models' step.
TEST(Pour, DISABLED_NscdBedPacksAndStaysAtRestAtItsLargeStep) {
  pour_settle_rest({"contacts.model=nscd", "contacts.neighbour_skin=4e-4", "dem.substeps=5",
                    "contacts.nscd_tolerance=1e-4"},
                   {"dem.substeps=1", "contacts.max_impact_speed=0.1",
                    "contacts.neighbour_skin=2e-4", "contacts.nscd_tolerance=1e-6"});
}

}  // namespace
}  // namespace coflux::dem
