// The porosity models: each conserves solid volume to round-off (the cell sums equal the
// particles' volume) for random particles, many of them straddling cell faces and the faces of
// the domain (where walls stand), keeps the fluid-particle force equal and opposite, splits a
// particle on a cell face as its geometry says, and clamps eps at dem.min_porosity, counting it.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "common/column_cells.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

using V = Eigen::Vector3d;
const std::vector<std::string> kModels{"centre", "divided", "kernel"};
constexpr double kR = 0.5 * test::kDiameter;
const double kVolume = std::numbers::pi * test::kDiameter * test::kDiameter * test::kDiameter / 6.0;

// 2 mm cells (the particles' size, where the models differ most) in a 12 x 8 x 10 mm box with
// walls on every face.
std::vector<std::string> box_sets(const std::string& model, std::vector<std::string> more = {}) {
  std::vector<std::string> s{
      "domain.hi=[0.012, 0.008, 0.01]",
      "domain.cells=[6, 4, 5]",
      "dem.porosity_model=" + model,
      "dem.min_porosity=1e-6",
      "dem.effects=[\"drag\", \"pressure_gradient\"]",
      "contacts.model=hertz_mindlin",
      "dem.substeps=100",
      "walls.planes=[\"x_lo\", \"x_hi\", \"y_lo\", \"y_hi\", \"z_lo\", \"z_hi\"]"};
  s.insert(s.end(), more.begin(), more.end());
  return s;
}

const CellSums& couple_in_flow(DemSolver& solver, const Grid& g) {
  static std::vector<double> u, gp;
  u.assign(3 * g.cells(), 0.0);
  gp.assign(3 * g.cells(), 0.0);
  for (size_t c = 0; c < g.cells(); ++c) {
    u[3 * c] = 0.02 * std::sin(double(c)), u[3 * c + 2] = 0.05 + 0.01 * std::cos(double(c));
    gp[3 * c + 2] = -9810.0;
  }
  return solver.couple({u.data(), gp.data(), 1000.0, 1e-3});
}

// The cell sums of the force on the fluid are minus the particles' fluid forces, to round-off.
void expect_equal_and_opposite(const CellSums& sums, const Grid& g, const std::string& model) {
  V on_fluid = V::Zero();
  for (size_t c = 0; c < g.cells(); ++c)
    on_fluid += V(sums.force_on_fluid[3 * c], sums.force_on_fluid[3 * c + 1],
                  sums.force_on_fluid[3 * c + 2]);
  EXPECT_LE((on_fluid + sums.force_on_particles).norm(), 1e-14 * sums.force_on_particles.norm())
      << model;
}

TEST(PorosityModels, ConserveSolidVolumeForRandomStraddlingParticles) {
  std::mt19937 rng(3);
  // Centres anywhere in the box, so about half the particles cross a cell face and a third poke
  // through a face of the domain; plus one in a corner (crossing three faces) and one on a cell
  // face. They may overlap: the porosity does not care.
  std::uniform_real_distribution<double> ux(0, 0.012), uy(0, 0.008), uz(0, 0.01);
  std::vector<V> pos{V(0.3 * kR, 0.3 * kR, 0.3 * kR), V(0.004, 0.003, 0.005)};
  for (int i = 0; i < 40; ++i) pos.emplace_back(ux(rng), uy(rng), uz(rng));
  const std::vector<V> vel(pos.size(), V(0.01, 0, -0.02));
  for (const auto& model : kModels) {
    // 4 mm cells here, so that no cell is over-full with the centre model (then no clamp).
    const auto s = test::bead_scene(
        pos, vel, box_sets(model, {"domain.hi=[0.012, 0.008, 0.012]", "domain.cells=[3, 2, 3]"}));
    const Grid g = grid_from_scene(s);
    DemSolver solver(s, g);
    const CellSums& sums = couple_in_flow(solver, g);
    const double total = double(pos.size()) * kVolume;
    double cells = 0, from_eps = 0;
    for (size_t c = 0; c < g.cells(); ++c)
      cells += solver.cell_solid_volume()[c], from_eps += (1 - sums.porosity[c]) * g.cell_volume();
    EXPECT_NEAR(cells, total, 1e-12 * total) << model;
    ASSERT_EQ(solver.report()["counters"]["porosity_clamps"].get<uint64_t>(), 0u) << model;
    EXPECT_NEAR(from_eps, total, 1e-12 * total) << model;
    EXPECT_NEAR(sums.solid_volume, total, 1e-12 * total) << model;
    // Each particle's weights sum to 1, so a uniform fluid is interpolated exactly.
    const auto& w = solver.weights();
    for (size_t i = 0; i < pos.size(); ++i) {
      double sum = 0;
      for (uint32_t e = w.offset[i]; e < w.offset[i + 1]; ++e) sum += w.weight[e];
      EXPECT_NEAR(sum, 1.0, 1e-14) << model << " particle " << i;
    }
    // Scheme 3 stays equal and opposite whatever the spreading.
    expect_equal_and_opposite(sums, g, model);
  }
}

// In the paper's column on 9 x 9 cells across (the scenes' cut), particles against the wall put
// part of their volume in cells the fluid masks. After the spill every bit of it sits in open
// cells, where the porosity is of the volume open to the beads: (1 - eps) * share * V_cell summed
// is the particles' volume, and the force on the fluid stays equal and opposite.
TEST(PorosityModels, ColumnCutKeepsEverySolidVolumeInOpenCells) {
  const double R = 0.02115, cx = 0.02115;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ur(0.0, 1.0), uz(0.002, 0.028);
  std::vector<V> pos;
  for (int i = 0; i < 60; ++i) {
    // Most of them within a diameter of the wall.
    const double r = R - kR - (i % 3 == 0 ? ur(rng) * (R - kR) : ur(rng) * 2 * kR),
                 a = 2 * std::numbers::pi * ur(rng);
    pos.emplace_back(cx + r * std::cos(a), cx + r * std::sin(a), uz(rng));
  }
  const std::vector<V> vel(pos.size(), V(0.0, 0.0, 0.01));
  for (const auto& model : kModels) {
    const auto s = test::bead_scene(
        pos, vel,
        {"domain.hi=[0.0423, 0.0423, 0.03]", "domain.cells=[9, 9, 6]",
         "dem.porosity_model=" + model, "dem.min_porosity=1e-6",
         "dem.effects=[\"drag\", \"pressure_gradient\"]", "contacts.model=hertz_mindlin",
         "walls.planes=[\"z_lo\", \"z_hi\"]", "walls.cylinder_axis=[0.02115, 0.02115]",
         "walls.cylinder_radius=0.02115"});
    const Grid g = grid_from_scene(s);
    const auto cut = ColumnCells::from_scene(s, g);
    ASSERT_TRUE(cut.has_value());
    DemSolver solver(s, g);
    const CellSums& sums = couple_in_flow(solver, g);
    const double total = double(pos.size()) * kVolume;
    double in_open = 0, from_eps = 0, in_masked = 0;
    for (size_t c = 0; c < g.cells(); ++c) {
      if (!cut->open(c)) {
        in_masked += solver.cell_solid_volume()[c];
        EXPECT_EQ(sums.porosity[c], 1.0);
        continue;
      }
      in_open += solver.cell_solid_volume()[c];
      from_eps += (1 - sums.porosity[c]) * cut->open_share(c) * g.cell_volume();
    }
    EXPECT_EQ(in_masked, 0.0) << model;
    EXPECT_NEAR(in_open, total, 1e-12 * total) << model;
    ASSERT_EQ(solver.report()["counters"]["porosity_clamps"].get<uint64_t>(), 0u) << model;
    EXPECT_NEAR(from_eps, total, 1e-12 * total) << model;
    expect_equal_and_opposite(sums, g, model);
  }
}

TEST(PorosityModels, ParticleOnACellFaceSplitsAsItsGeometrySays) {
  // Centred on the face x = 4 mm between cells 1 and 2 (and mid-cell in y and z): centre puts it
  // all on one side; divided (a lattice symmetric about the centre) and kernel (a symmetric hat)
  // put exactly half on each side.
  for (const auto& model : kModels) {
    const auto s = test::bead_scene({V(0.004, 0.003, 0.005)}, {V::Zero()}, box_sets(model));
    const Grid g = grid_from_scene(s);
    DemSolver solver(s, g);
    couple_in_flow(solver, g);
    double left = 0, right = 0;
    for (int k = 0; k < g.n[2]; ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i)
          (i < 2 ? left : right) += solver.cell_solid_volume()[g.index(i, j, k)];
    if (model == "centre") {
      EXPECT_EQ(std::min(left, right), 0.0);
    } else {
      EXPECT_NEAR(left, 0.5 * kVolume, 1e-12 * kVolume) << model;
      EXPECT_NEAR(right, 0.5 * kVolume, 1e-12 * kVolume) << model;
    }
  }
}

TEST(PorosityModels, KernelSpreadsALargeParticleOverSeveralCells) {
  // A 2 mm particle in 1 mm cells: centre would empty its cell's fluid (eps < 0); the kernel (half
  // width one diameter) spreads it over 4 cells per axis, so no cell is more than a quarter solid.
  const auto s = test::bead_scene({V(0.006, 0.004, 0.005)}, {V::Zero()},
                                  box_sets("kernel", {"domain.cells=[12, 8, 10]"}));
  const Grid g = grid_from_scene(s);
  DemSolver solver(s, g);
  const CellSums& sums = couple_in_flow(solver, g);
  const double most = 1.0 - *std::min_element(sums.porosity.begin(), sums.porosity.end());
  EXPECT_LT(most, 0.25);
  EXPECT_GE(solver.weights().offset[1], 27u);
}

TEST(PorosityModels, DensePackingIsClampedAtTheMinimumAndCounted) {
  // Eight overlapping beads in one 2 mm cell: solid fraction 8 * 0.52 > 1, so eps would be
  // negative; it is clamped to dem.min_porosity = 0.3 and the clamp is counted once per coupling.
  std::vector<V> pos;
  for (int i = 0; i < 8; ++i)
    pos.emplace_back(0.005 + 1e-4 * (i % 2), 0.003 + 1e-4 * (i / 2 % 2), 0.005 + 1e-4 * (i / 4));
  const auto s = test::bead_scene(
      pos, std::vector<V>(8, V::Zero()),
      box_sets("centre", {"dem.min_porosity=0.3", "contacts.model=none", "walls.planes=[]"}));
  const Grid g = grid_from_scene(s);
  DemSolver solver(s, g);
  const CellSums& sums = couple_in_flow(solver, g);
  const size_t c = g.cell_of(pos[0]);
  EXPECT_DOUBLE_EQ(sums.porosity[c], 0.3);
  solver.advance(1e-5);  // the next interval's exchange (the beads barely move)
  couple_in_flow(solver, g);
  const auto r = solver.report();
  EXPECT_EQ(r["counters"]["porosity_clamps_last"].get<uint64_t>(), 1u);
  EXPECT_EQ(r["counters"]["porosity_clamps"].get<uint64_t>(), 2u);
  // The clamp changes what the fluid sees, not the solid volume the cells hold.
  EXPECT_NEAR(solver.cell_solid_volume()[c], 8 * kVolume, 1e-12 * kVolume);
}

TEST(PorosityModels, UnknownModelListsTheKnownOnes) {
  try {
    const auto s =
        test::bead_scene({V(0.01, 0.01, 0.01)}, {V::Zero()}, {"dem.porosity_model=smooth"});
    DemSolver solver(s, grid_from_scene(s));
    FAIL();
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("known: centre, divided, kernel"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace coflux::dem
