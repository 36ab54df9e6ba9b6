// Beds of several sizes (docs/polydisperse.md), piece by piece through the DEM library: the sizes
// a scene declares and how they are dealt (exact shares, reproducible by seed) or drawn (the
// requested shares within their binomial spread); particle files with a diameter per row; a pour
// that keeps each pair apart by its own radii; the drag of each bead at its own diameter; the
// porosity models conserving the solid volume of a mixture; a contact between unequal spheres at
// their effective radius, mass pairs conserving momentum; the soft-contact step checked at the
// smallest bead.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "common/bead_sizes.hpp"
#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/solver/contacts.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "dem_node/solver/drag_law.hpp"
#include "dem_node/solver/initial_state.hpp"
#include "tests/dem/dem_test_scene.hpp"
#include "tests/scene_test_helpers.hpp"

namespace coflux::dem {
namespace {

using V = Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

using scene_test_helpers::error_of;

// A binary scene: 1 mm and 2 mm beads at `sets`.
scene::Scene binary(const std::vector<V>& pos, std::vector<std::string> sets) {
  sets.insert(sets.begin(), {"particles.diameters=[0.001, 0.002]"});
  return test::bead_scene(pos, std::vector<V>(pos.size(), V::Zero()), sets);
}

TEST(BeadSizes, VolumeSharesBecomeNumberSharesByTheCubeOfTheSize) {
  const auto s = binary({V(0.01, 0.01, 0.01)},
                        {"particles.fractions=[0.5, 0.5]", "particles.fractions_by=\"volume\""});
  const BeadSizes b = BeadSizes::from_scene(s);
  // Equal volumes of 1 mm and 2 mm beads: eight small for each large.
  ASSERT_TRUE(b.several());
  EXPECT_NEAR(b.number_fractions()[0], 8.0 / 9.0, 1e-15);
  EXPECT_NEAR(b.number_fractions()[1], 1.0 / 9.0, 1e-15);
  EXPECT_DOUBLE_EQ(b.smallest(), 1e-3);
  EXPECT_DOUBLE_EQ(b.largest(), 2e-3);
  // Sauter mean: (8 * 1 + 8) / (8 * 1 + 4) mm = 4/3 mm.
  EXPECT_NEAR(b.sauter_mean(), 4e-3 / 3.0, 1e-15);
}

TEST(BeadSizes, DealtSharesAreExactAndTheOrderIsTheSeeds) {
  const BeadSizes b({1e-3, 1.5e-3, 2e-3}, {0.25, 0.35, 0.4});
  const auto a = b.assign(1001, 7), again = b.assign(1001, 7), other = b.assign(1001, 8);
  ASSERT_EQ(a.size(), 1001u);
  EXPECT_EQ(a, again);
  EXPECT_NE(a, other);
  // 250.25, 350.35, 400.4: the floors, and the one bead left to the largest remainder (0.4).
  EXPECT_EQ(std::count(a.begin(), a.end(), 1e-3), 250);
  EXPECT_EQ(std::count(a.begin(), a.end(), 1.5e-3), 350);
  EXPECT_EQ(std::count(a.begin(), a.end(), 2e-3), 401);
  // Shuffled: the first hundred hold all three sizes (each absent with odds below 0.75^100).
  for (double d : {1e-3, 1.5e-3, 2e-3})
    EXPECT_GT(std::count(a.begin(), a.begin() + 100, d), 0) << d;
}

// i.i.d. draws: each size's count is binomial(N, f), standard deviation sqrt(N f (1 - f)); five
// of them is a bound a correct sampler breaks once in two million runs, and a sampler off by 1%
// of the share (0.35 -> 0.3535, 3.5 sigma ... at N = 1e6 about 7 sigma) breaks it.
TEST(BeadSizes, DrawsMatchTheSharesWithinFiveBinomialSigmaAndRepeatBySeed) {
  const BeadSizes b({1e-3, 1.5e-3, 2e-3}, {0.25, 0.35, 0.4});
  const size_t n = 1000000;
  uint64_t state = 42, state2 = 42;
  std::vector<size_t> count(3, 0);
  for (size_t i = 0; i < n; ++i) {
    const double d = b.draw(state);
    ASSERT_EQ(d, b.draw(state2));
    count[d == 1e-3 ? 0 : d == 1.5e-3 ? 1 : 2]++;
  }
  for (size_t k = 0; k < 3; ++k) {
    const double f = b.number_fractions()[k], sigma = std::sqrt(double(n) * f * (1 - f));
    EXPECT_NEAR(double(count[k]), double(n) * f, 5 * sigma) << k;
  }
}

TEST(BeadSizes, BadSizesAreRefusedNamingTheKey) {
  const std::vector<V> one{V(0.01, 0.01, 0.01)};
  auto e = error_of([&] { BeadSizes::from_scene(binary(one, {"particles.diameter=0.003"})); });
  EXPECT_NE(e.find("particles.diameter: with particles.diameters it is the bed's largest size"),
            std::string::npos)
      << e;
  e = error_of([&] { BeadSizes::from_scene(binary(one, {"particles.fractions=[0.5, 0.6]"})); });
  EXPECT_NE(e.find("particles.fractions: the shares sum to 1.1"), std::string::npos) << e;
  e = error_of([&] { BeadSizes::from_scene(binary(one, {"particles.fractions=[1.0]"})); });
  EXPECT_NE(e.find("gives 1 shares for the 2 sizes"), std::string::npos) << e;
}

class CsvBed : public ::testing::Test {
 protected:
  std::filesystem::path dir_ =
      std::filesystem::temp_directory_path() / ("coflux-poly-" + std::to_string(getpid()));
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  scene::Scene file_scene(const std::string& body) {
    std::ofstream(dir_ / "bed.csv") << body;
    const std::string text =
        std::string(test::kSmallBox) + test::kWaterAndGlassBeads + R"(diameters = [1.0e-3, 2.0e-3]
init = "file"
file = "bed.csv"
[dem]
effects = []
)";
    return scene::Scene::load_text(text, (dir_ / "scene.toml").string());
  }
};

TEST_F(CsvBed, FourAndSevenFieldRowsGiveEachBeadItsDiameterExactly) {
  auto s = file_scene("# x, y, z, d\n0.005, 0.005, 0.005, 0.001\n0.01,0.01,0.01,0.0015\n");
  auto st = initial_state(s, grid_from_scene(s));
  ASSERT_EQ(st.diameters.size(), 2u);
  EXPECT_EQ(st.diameters[0], 0.001);
  EXPECT_EQ(st.diameters[1], 0.0015);  // any size between the scene's smallest and largest
  EXPECT_TRUE(st.velocities.empty());
  s = file_scene("0.005 0.005 0.005 0.1 0 -0.2 0.002\n");
  st = initial_state(s, grid_from_scene(s));
  ASSERT_EQ(st.diameters.size(), 1u);
  EXPECT_EQ(st.diameters[0], 0.002);
  EXPECT_EQ(st.velocities.at(0), V(0.1, 0, -0.2));
  // Through the solver: each bead's volume and mass are its own size's.
  DemSolver solver(s, grid_from_scene(s));
  EXPECT_NEAR(solver.particles().mass[0], 2442.0 * kPi * 8e-9 / 6, 1e-18);
}

TEST_F(CsvBed, RowsWithoutADiameterAreDealtTheScenesSizes) {
  std::string body;
  for (int i = 0; i < 10; ++i) body += "0.01, 0.01, " + std::to_string(0.001 + 0.0018 * i) + "\n";
  const auto s = file_scene(body);
  const auto st = initial_state(s, grid_from_scene(s));
  ASSERT_EQ(st.diameters.size(), 10u);
  EXPECT_EQ(std::count(st.diameters.begin(), st.diameters.end(), 0.001), 5);
}

TEST_F(CsvBed, BadDiametersAreRefusedNamingFileLineAndField) {
  const std::string at = (dir_ / "bed.csv").string();
  auto e = error_of([&] {
    const auto s = file_scene("0.005,0.005,0.005,0.001\n0.01,0.01,0.01,0.003\n");
    initial_state(s, grid_from_scene(s));
  });
  EXPECT_NE(e.find(at + ":2: field 4: the diameter 0.003 m is outside the scene's sizes, 0.001 "
                        "to 0.002 m"),
            std::string::npos)
      << e;
  e = error_of([&] {
    const auto s = file_scene("0.005,0.005,0.005,0.001\n0.01,0.01,0.01\n");
    initial_state(s, grid_from_scene(s));
  });
  EXPECT_NE(e.find(at + ":2: 3 fields, and the first particle's line has 4"), std::string::npos)
      << e;
  e = error_of([&] {
    const auto s = file_scene("0.005,0.005,0.005,0.1,0.2\n");
    initial_state(s, grid_from_scene(s));
  });
  EXPECT_NE(e.find(at + ":1: 5 fields; expected x,y,z or x,y,z,vx,vy,vz"), std::string::npos) << e;
  e = error_of([&] {
    const auto s = file_scene("0.005,0.005,0.005,-0.001\n");
    initial_state(s, grid_from_scene(s));
  });
  EXPECT_NE(e.find(at + ":1: field 4: the diameter -0.001 m is not a positive number"),
            std::string::npos)
      << e;
}

TEST(PolydispersePour, KeepsEveryPairApartByItsOwnRadiiInTheScenesShares) {
  const auto s = binary({V(0.01, 0.01, 0.01)}, {"particles.init=\"pour\"", "particles.count=600",
                                                "particles.fractions=[0.75, 0.25]"});
  const auto st = initial_state(s, grid_from_scene(s));
  ASSERT_EQ(st.positions.size(), 600u);
  ASSERT_EQ(st.diameters.size(), 600u);
  EXPECT_EQ(std::count(st.diameters.begin(), st.diameters.end(), 1e-3), 450);
  size_t near = 0;  // pairs closer than two large radii: only the small are allowed there
  for (size_t i = 0; i < st.positions.size(); ++i)
    for (size_t j = 0; j < i; ++j) {
      const double dist = (st.positions[i] - st.positions[j]).norm();
      ASSERT_GE(dist, 0.5 * (st.diameters[i] + st.diameters[j]) * (1 - 1e-12)) << i << " " << j;
      near += dist < 2e-3;
    }
  EXPECT_GT(near, 0u);  // the pour does use the room the small beads leave
}

// Each bead's drag at its own diameter: two beads, 1 mm and 2 mm, at rest in one cell of
// uniform flow, against the law's coefficient at that diameter and the cell's porosity.
TEST(PolydisperseDrag, EachBeadFeelsTheLawAtItsOwnDiameter) {
  for (const std::string law : {"di_felice", "beetstra", "wen_yu", "gidaspow", "rong", "paper"}) {
    const auto s = binary({V(0.006, 0.006, 0.006), V(0.014, 0.014, 0.014)},
                          {"domain.cells=[1, 1, 1]", "drag.law=" + law, "dem.effects=[\"drag\"]",
                           "dem.porosity_model=\"divided\"", "particles.fractions=[0.5, 0.5]"});
    const Grid g = grid_from_scene(s);
    DemSolver solver(s, g);
    const std::vector<double> u{0.0, 0.0, 0.08}, gp{0.0, 0.0, 0.0};
    solver.couple({u.data(), gp.data(), 1000.0, 1e-3});
    const Particles& p = solver.particles();
    ASSERT_NE(p.diameter[0], p.diameter[1]);
    const double eps = 1.0 - (p.volume[0] + p.volume[1]) / g.cell_volume();
    const auto made = DragLawRegistry::instance().make(law, s);
    for (size_t i = 0; i < 2; ++i) {
      const double expected = made->coefficient({p.diameter[i], 0.08, eps, 1000.0, 1e-3}) * 0.08;
      EXPECT_NEAR(solver.fluid_forces().fz[i], expected, 1e-12 * expected) << law << " bead " << i;
    }
  }
}

TEST(PolydispersePorosity, ModelsConserveTheSolidVolumeOfAMixture) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0, 0.012), uy(0, 0.008), uz(0, 0.012);
  std::vector<V> pos;
  for (int i = 0; i < 42; ++i) pos.emplace_back(ux(rng), uy(rng), uz(rng));
  for (const std::string model : {"centre", "divided", "kernel"}) {
    const auto s = binary(
        pos, {"domain.hi=[0.012, 0.008, 0.012]", "domain.cells=[3, 2, 3]",
              "dem.porosity_model=" + model, "dem.min_porosity=1e-6", "dem.effects=[\"drag\"]"});
    const Grid g = grid_from_scene(s);
    DemSolver solver(s, g);
    const std::vector<double> u(3 * g.cells(), 0.01), gp(3 * g.cells(), 0.0);
    solver.couple({u.data(), gp.data(), 1000.0, 1e-3});
    // 21 beads of each size, dealt equal numbers.
    const double total = 21 * kPi / 6 * (1e-9 + 8e-9);
    double cells = 0;
    for (size_t c = 0; c < g.cells(); ++c) cells += solver.cell_solid_volume()[c];
    EXPECT_NEAR(cells, total, 1e-12 * total) << model;
  }
}

// A 2 mm and a 1 mm bead at rest, overlapping by delta: over one short step each takes the Hertz
// force 4/3 E* sqrt(r_eff) delta^1.5 at r_eff = r1 r2 / (r1 + r2), opposite, so that each one's
// velocity is the force over its own mass (the pair's momentum stays zero).
TEST(PolydisperseContact, UnequalSpheresPushAtTheirEffectiveRadiusAndConserveMomentum) {
  const double delta = 1e-5, r1 = 1e-3, r2 = 0.5e-3, h = 1e-9;
  // The sizes are dealt in the order particles.size_seed (default 1) gives; r_eff and the gap
  // are the same whichever bead is below.
  const auto dealt = BeadSizes({1e-3, 2e-3}, {0.5, 0.5}).assign(2, 1);
  ASSERT_NE(dealt[0], dealt[1]);
  const auto s = binary(
      {V(0.01, 0.01, 0.01), V(0.01, 0.01, 0.01 + r1 + r2 - delta)},
      {"contacts.model=hertz_mindlin", "contacts.youngs_modulus=1e8", "contacts.poisson_ratio=0.25",
       "contacts.max_impact_speed=0.1", "coupling.interval=1e-9", "dem.substeps=1"});
  DemSolver solver(s, grid_from_scene(s));
  ASSERT_EQ(solver.particles().diameter[0], dealt[0]);
  solver.advance(h);
  const Particles& p = solver.particles();
  const double e_star = 1e8 / (2 * (1 - 0.25 * 0.25)), r_eff = r1 * r2 / (r1 + r2);
  const double force = 4.0 / 3.0 * e_star * std::sqrt(r_eff) * std::pow(delta, 1.5);
  // Bead 0 is below: pushed down, bead 1 up, each by the same impulse on its own mass.
  EXPECT_NEAR(p.mass[0] * p.vz[0], -force * h, 1e-4 * force * h);
  EXPECT_NEAR(p.mass[1] * p.vz[1], force * h, 1e-4 * force * h);
  EXPECT_NEAR(p.mass[0] / p.mass[1], std::pow(dealt[0] / dealt[1], 3), 1e-12);
}

// The soft step is checked at the smallest bead: a step the 2 mm beads take is refused once 0.5
// mm beads join them, and the message's limit is the small pair's.
TEST(PolydisperseContact, SoftStepIsCheckedAtTheSmallestBead) {
  const std::vector<V> one{V(0.01, 0.01, 0.01)};
  const std::vector<std::string> sets{"contacts.model=hertz_mindlin", "contacts.youngs_modulus=5e6",
                                      "coupling.interval=2e-4", "dem.substeps=10",
                                      "contacts.max_impact_speed=0.5"};
  EXPECT_NO_THROW(DemSolver(test::bead_scene(one, {V::Zero()}, sets),
                            grid_from_scene(test::bead_scene(one, {V::Zero()}, sets))));
  auto with_small = sets;
  with_small.push_back("particles.diameters=[0.0005, 0.002]");
  const auto e = error_of([&] {
    const auto s = test::bead_scene(one, {V::Zero()}, with_small);
    DemSolver(s, grid_from_scene(s));
  });
  EXPECT_NE(e.find("dem.substeps: the DEM step coupling.interval / dem.substeps = 2e-05 s is "
                   "above the hertz_mindlin stability limit"),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace coflux::dem
