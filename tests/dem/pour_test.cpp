// Pouring 5,000 glass beads (d = 2 mm, e = 0.9, mu = 0.3 for bead-bead and bead-wall pairs) into
// the paper's 42.3 mm column (cylinder wall and floor) under gravity, once per contact model: the
// settled bed's packing fraction lies between 0.58 and 0.64 (random packings of frictional
// spheres: poured beds of glass beads settle at 0.59-0.62, below random close packing, 0.64, and
// above random loose packing of mu = 0.3 spheres, about 0.58), and the settled bed stays at rest:
// no bead moves more than 1e-6 m over the next second, NSCD included, at a step twenty times the
// soft models'.
//
// Three stages, each a solver built from the scene and the state of the one before (save_state
// and load_state carry the particles and every contact's history, so no tangential spring is
// lost between stages):
// 1. pour: 0.6 s at the model's parameters, e = 0.9 (the beads fall 25 mm in 0.07 s and have
//    stopped rearranging by 0.4 s); the packing is measured here.
// 2. settle: a bed of e = 0.9 rings for seconds, and some modes no contact law damps at all: a
//    bead spinning about the normals of its contacts, or rolling without slip in its pocket. The
//    field settles beds with a global damping (LAMMPS's fix viscous), and so does this stage: the
//    viscous_damping effect at 50/s (on speeds and spins), until no point of any bead is faster
//    than 1e-7 m/s (1e-4 under NSCD, whose sweeps' own error keeps beads spinning at 1e-2 rad/s).
// 3. rest: 1 s back at the model's own parameters, no damping (NSCD at its large step); the
//    largest excursion of any bead at any interval of that second stays under 1e-6 m.
// Every model carries a rolling friction of 0.05 at rest (the soft ones when they settle too):
// without one, a sphere on a plane or in a shallow pocket has no rolling resistance and a bed
// never holds still.
//
// NSCD pours (its sweeps accelerated as a nonsmooth conjugate gradient, 10 to 70 a step; plain
// Gauss-Seidel stalled at the 1,000-sweep cap once the bed formed) and rests at 1 ms.
//
// The soft models are softened (k_n = 200 N/m, E = 5e5 Pa) so the step can be 5e-5 s: the
// packing of a poured bed is set by friction and restitution, not by the stiffness, as long as
// the overlaps stay small (here the static overlap at the bottom of the bed is below 1% of d).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <unordered_map>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "common/state_block.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "dem_node/solver/nscd.hpp"
#include "tests/dem/pour_column_scene.hpp"

namespace coflux::dem {
namespace {

constexpr double kD = 2e-3, kR = 0.02115;  // bead diameter, column radius, m
constexpr int kBeads = 5000;

// The fastest point of any bead, |v| + r |w|: a bead that barely moves may still spin, and a spin
// about an axis off its centre swings it in its pocket like a pendulum.
double max_speed(const Particles& p) {
  double fastest = 0;
  for (size_t i = 0; i < p.size(); ++i)
    fastest = std::max(
        fastest, std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]) +
                     0.5 * p.diameter[i] *
                         std::sqrt(p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]));
  return fastest;
}

// Effect states are keyed "effects.<position>.<name>.": a stage that adds an effect (the
// settling's damping) moves the others. This carries each effect's state to the position of the
// effect of the same name, and leaves an effect new to the stage as it was built.
StateBlock carried_over(const StateBlock& from, const StateBlock& fresh) {
  auto split = [](const std::string& key) {  // "effects.2.contacts.list.x0" -> {"contacts", ...}
    const size_t a = key.find('.', 8), b = key.find('.', a + 1);
    return std::pair{key.substr(a + 1, b - a - 1), key.substr(0, a + 1)};
  };
  std::map<std::string, std::string> prefix_of;  // effect name -> "effects.<its position>."
  auto names = [&](const auto& m) {
    for (const auto& kv : m)
      if (kv.first.rfind("effects.", 0) == 0)
        prefix_of[split(kv.first).first] = split(kv.first).second;
  };
  names(fresh.reals);
  names(fresh.counts);
  StateBlock out = fresh;
  auto carry = [&](const auto& src, auto& dst) {
    for (const auto& [key, v] : src) {
      if (key.rfind("effects.", 0) != 0) {
        dst[key] = v;
        continue;
      }
      const auto [name, prefix] = split(key);
      if (prefix_of.count(name)) dst[prefix_of[name] + key.substr(prefix.size())] = v;
    }
  };
  carry(from.reals, out.reals);
  carry(from.counts, out.counts);
  return out;
}

std::unique_ptr<DemSolver> stage(const std::vector<std::string>& sets, const DemSolver* from) {
  const auto s = scene::Scene::load_text(test::pour_column(), "pour.toml", sets);
  auto solver = std::make_unique<DemSolver>(s, grid_from_scene(s));
  if (from) {
    StateBlock st, fresh;
    from->save_state(st);
    solver->save_state(fresh);
    solver->load_state(carried_over(st, fresh));
  }
  return solver;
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

// Pours with `sets` for `duration` and checks the packing.
std::unique_ptr<DemSolver> pour_and_pack(const std::vector<std::string>& sets, double duration) {
  auto pour = stage(sets, nullptr);
  EXPECT_EQ(pour->particles().size(), size_t(kBeads));
  while (pour->time() < duration - 1e-9) pour->advance(1e-3);
  const double phi = interior_packing(pour->particles());
  EXPECT_GE(phi, 0.58);
  EXPECT_LE(phi, 0.64);
  ::testing::Test::RecordProperty("packing_fraction", std::to_string(phi));
  std::printf("packing fraction %.4f (max speed %.2e m/s, kinetic energy %.2e J after the pour)\n",
              phi, max_speed(pour->particles()), pour->kinetic_energy());
  return pour;
}

// Pours with `sets` for 0.6 s, checks the packing (and `check_pour`), settles with `relax_sets`
// added until no point of any bead is faster than `settled_below` (m/s), then runs 1 s with
// `rest_sets` added and checks the creep.
void pour_settle_rest(const std::vector<std::string>& sets,
                      const std::vector<std::string>& relax_sets, double settled_below,
                      const std::vector<std::string>& rest_sets,
                      const std::function<void(const DemSolver&)>& check_pour = {}) {
  auto pour = pour_and_pack(sets, 0.6);
  if (check_pour) check_pour(*pour);
  if (::testing::Test::HasFailure()) return;

  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> all = sets;
    all.insert(all.end(), more.begin(), more.end());
    return all;
  };
  auto relax = stage(with(relax_sets), pour.get());
  while (relax->time() < 2.0 && max_speed(relax->particles()) >= settled_below)
    for (int k = 0; k < 50; ++k) relax->advance(1e-3);
  ASSERT_LT(max_speed(relax->particles()), settled_below)
      << "the bed did not relax by t = 2 s (max speed " << max_speed(relax->particles()) << ")";
  std::printf("relaxed at t = %.2f s\n", relax->time());

  auto rest = stage(with(rest_sets), relax.get());
  const Particles start = rest->particles();
  const double t0 = rest->time();
  // The largest excursion at any interval of the second, not only at its end: a bead rocking in
  // its pocket would come back.
  double moved = 0;
  while (rest->time() < t0 + 1.0 - 1e-9) {
    rest->advance(1e-3);
    moved = std::max(moved, largest_displacement(start, rest->particles()));
  }
  EXPECT_LT(moved, 1e-6);
  ::testing::Test::RecordProperty("creep_over_1s", std::to_string(moved));
  std::printf("largest displacement over 1 s at rest %.3e m (max speed %.2e m/s)\n", moved,
              max_speed(rest->particles()));
}

// Settling: viscous damping at 50/s drains in 0.1 s what e = 0.9 takes seconds to.
const std::vector<std::string> kRelax = {"dem.effects=[\"gravity\", \"viscous_damping\"]",
                                         "viscous_damping.rate=50"};
const std::vector<std::string> kSoftRolling = {"contacts.rolling_friction=0.05",
                                               "contacts.wall_rolling_friction=0.05"};
std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(Pour, LinearSpringDashpotBedPacksAndStaysAtRest) {
  pour_settle_rest(
      {"contacts.model=linear_spring_dashpot", "contacts.stiffness=200", "dem.substeps=20"},
      kRelax + kSoftRolling, 1e-7, kSoftRolling);
}

TEST(Pour, HertzMindlinBedPacksAndStaysAtRest) {
  pour_settle_rest(
      {"contacts.model=hertz_mindlin", "contacts.youngs_modulus=5e5", "dem.substeps=20"},
      kRelax + kSoftRolling, 1e-7, kSoftRolling);
}

// NSCD: poured at 2e-4 s (the skin must see 2 h v at 1 m/s impacts), the sweeps stopping at 1e-3
// (a change of a thousandth of the largest impulse: an error in the beads' speeds of a few 1e-5
// m/s, moving them a few nm a step), and held shut below 1 cm/s (contacts.nscd_bounce_speed): a
// resting bed's reclosing contacts are not bounced. The bed has stopped rearranging by 0.3 s
// (kinetic energy 1e-8 J from 3e-3 J at the impacts, 10 sweeps a step); it pours on to 0.6 s, as
// the soft models do, so that it is calmer when the sweeps' tolerance tightens.
const std::vector<std::string> kNscdPour = {"contacts.model=nscd", "contacts.neighbour_skin=4e-4",
                                            "dem.substeps=5", "contacts.nscd_tolerance=1e-3",
                                            "contacts.nscd_bounce_speed=0.01"};
// Settled and at rest at 1e-3 s, twenty times the soft models' step: the sweeps to 1e-6, and
// contacts closing slower than 5 cm/s held shut. At rest with the soft models' rolling friction:
// without it a bead resting on two neighbours rolls about the axis through its two contacts
// without slip, a pendulum (here one of period ~1.4 s that swung a bead 3.4 um and back) that the
// damped settling, overdamped for it, leaves displaced, and that swings once the damping stops.
const std::vector<std::string> kNscdRest = {
    "dem.substeps=1", "contacts.max_impact_speed=0.1", "contacts.neighbour_skin=2e-4",
    "contacts.nscd_tolerance=1e-6", "contacts.nscd_bounce_speed=0.05"};

// Settled by the damping at the resting step and tolerance, without rolling friction (which
// doubles the sweeps of a moving bed) until no point of a bead is faster than 1e-4 m/s: below
// that the sweeps' own error keeps some spinning at 1e-2 rad/s. At rest with rolling friction.
TEST(Pour, NscdBedPacksAndStaysAtRestAtItsLargeStep) {
  pour_settle_rest(kNscdPour, kRelax + kNscdRest, 1e-4, kNscdRest + kSoftRolling,
                   [](const DemSolver& pour) {
                     const auto r = pour.report()["effects"]["nscd"];
                     EXPECT_EQ(r["unconverged_steps"].get<uint64_t>(), 0u);
                     std::printf("%llu sweeps in %llu steps of the pour\n",
                                 (unsigned long long)r["sweeps_total"].get<uint64_t>(),
                                 (unsigned long long)r["calls"].get<uint64_t>());
                   });
}

}  // namespace
}  // namespace coflux::dem
