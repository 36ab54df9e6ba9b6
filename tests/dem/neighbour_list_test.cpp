// The neighbour search: the Verlet list holds every pair within the skin (against a brute-force
// search), stays valid without a rebuild while no particle has moved half the skin, is rebuilt as
// often as the motion demands, and is never built at all when the scene has no contacts.
#include "dem_node/solver/neighbour_list.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "common/scene.hpp"
#include "dem_node/solver/contacts.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

using V = Eigen::Vector3d;

Particles random_particles(size_t n, double box, std::mt19937& rng) {
  Particles p;
  p.resize(n);
  std::uniform_real_distribution<double> u(0.0, box), d(1e-3, 3e-3);  // polydisperse, 1-3 mm
  for (size_t i = 0; i < n; ++i) {
    p.x[i] = u(rng), p.y[i] = u(rng), p.z[i] = u(rng);
    p.diameter[i] = d(rng);
  }
  return p;
}

double gap(const Particles& p, size_t i, size_t j) {
  const V d(p.x[j] - p.x[i], p.y[j] - p.y[i], p.z[j] - p.z[i]);
  return d.norm() - 0.5 * (p.diameter[i] + p.diameter[j]);
}

std::set<std::pair<uint32_t, uint32_t>> listed(const NeighbourList& l) {
  std::set<std::pair<uint32_t, uint32_t>> s;
  for (size_t k = 0; k < l.pairs(); ++k) s.insert({l.first()[k], l.second()[k]});
  return s;
}

TEST(NeighbourList, ListsExactlyThePairsWithinTheSkinLikeABruteForceSearch) {
  std::mt19937 rng(7);
  // 2000 beads in a 40 mm box: dense enough for many overlaps and near misses.
  Particles p = random_particles(2000, 0.04, rng);
  const double skin = 2e-4;
  NeighbourList list(skin);
  ASSERT_TRUE(list.update(p));
  const auto got = listed(list);
  std::set<std::pair<uint32_t, uint32_t>> want;
  for (uint32_t i = 0; i < p.size(); ++i)
    for (uint32_t j = i + 1; j < p.size(); ++j)
      if (gap(p, i, j) < skin) want.insert({i, j});
  EXPECT_GT(want.size(), 100u);  // the case is not empty
  EXPECT_EQ(got, want);
}

TEST(NeighbourList, StaysValidUntilAParticleMovesHalfTheSkin) {
  std::mt19937 rng(11);
  Particles p = random_particles(2000, 0.04, rng);
  const double skin = 2e-4;
  NeighbourList list(skin);
  list.update(p);
  const auto before = listed(list);
  const Particles at_build = p;
  // Every particle moves by just under half the skin in a random direction: no rebuild, and every
  // pair now touching (gap < 0) was listed.
  std::normal_distribution<double> g(0.0, 1.0);
  for (size_t i = 0; i < p.size(); ++i) {
    V d(g(rng), g(rng), g(rng));
    d *= 0.499 * skin / d.norm();
    p.x[i] += d.x(), p.y[i] += d.y(), p.z[i] += d.z();
  }
  EXPECT_FALSE(list.update(p));
  EXPECT_EQ(list.rebuilds(), 1u);
  for (uint32_t i = 0; i < p.size(); ++i)
    for (uint32_t j = i + 1; j < p.size(); ++j)
      if (gap(p, i, j) < 0) {
        EXPECT_TRUE(before.count({i, j})) << i << " " << j;
      }
  // One particle a little more than half the skin from where the list was built makes it stale.
  p.x[5] = at_build.x[5] + 0.501 * skin, p.y[5] = at_build.y[5], p.z[5] = at_build.z[5];
  EXPECT_TRUE(list.update(p));
  EXPECT_EQ(list.rebuilds(), 2u);
}

TEST(NeighbourList, RebuildsAsOftenAsTheMotionDemands) {
  // Two beads drifting apart at 1 m/s each for 10 ms: each moves 10 mm, so with a 0.2 mm skin the
  // list goes stale every 0.1 mm: 100 rebuilds after the first, to within one (the check falls on
  // substep boundaries).
  const auto s =
      test::bead_scene({V(0.009, 0.01, 0.0), V(0.011, 0.01, 0.0)}, {V(0, 0, 1.0), V(0, 0, 1.0)},
                       {"contacts.model=linear_spring_dashpot", "coupling.interval=1.0e-5",
                        "dem.substeps=10", "domain.lo=[0.0, 0.0, -0.001]"});
  DemSolver solver(s, grid_from_scene(s));
  for (int k = 0; k < 1000; ++k) solver.advance(1e-5);
  const auto r = solver.report();
  const double rebuilds = r["counters"]["neighbour_rebuilds"].get<double>();
  EXPECT_NEAR(rebuilds, 101.0, 1.0);
}

TEST(NeighbourList, SceneWithoutContactsNeverSearches) {
  // The shipped settling scene (no contact model): no contact effect is built and no neighbour
  // list is ever made, however long it runs.
  const auto s = scene::Scene::load_file(
      std::string(COFLUX_SOURCE_DIR) + "/launch/scenes/settling_sphere.toml",
      {"particles.positions=[[0.05, 0.05, 0.9], [0.05, 0.0505, 0.9]]"});
  DemSolver solver(s, grid_from_scene(s));
  std::vector<double> u(3 * grid_from_scene(s).cells(), 0.0), gp(u.size(), 0.0);
  for (int k = 0; k < 100; ++k) {
    solver.couple({u.data(), gp.data(), 1000.0, 1e-3});
    solver.advance(1e-3);
  }
  const auto r = solver.report();
  EXPECT_EQ(solver.contacts(), nullptr);
  EXPECT_FALSE(r["effects"].contains("contacts"));
  EXPECT_EQ(r["counters"]["neighbour_rebuilds"].get<uint64_t>(), 0u);
  EXPECT_EQ(r["counters"]["contacts"].get<uint64_t>(), 0u);
  // The same two overlapping beads with a contact model: the list is built and the pair found.
  auto with = scene::Scene::load_file(
      std::string(COFLUX_SOURCE_DIR) + "/launch/scenes/settling_sphere.toml",
      {"particles.positions=[[0.05, 0.05, 0.9], [0.05, 0.0515, 0.9]]",
       "contacts.model=linear_spring_dashpot", "dem.substeps=200"});
  DemSolver contacting(with, grid_from_scene(with));
  contacting.couple({u.data(), gp.data(), 1000.0, 1e-3});
  contacting.advance(1e-3);
  const auto rc = contacting.report();
  EXPECT_GE(rc["counters"]["neighbour_rebuilds"].get<uint64_t>(), 1u);
  EXPECT_GT(rc["effects"]["contacts"]["contacts_found"].get<uint64_t>(), 0u);
}

}  // namespace
}  // namespace coflux::dem
