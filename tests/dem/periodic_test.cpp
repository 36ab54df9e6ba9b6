// Periodic sides for the DEM (dem_node/solver/periodic_box.hpp): the axes the fluid makes periodic.
// A pair touching across a periodic face must collide exactly as it would in the middle of the
// box (same rebound, momentum conserved), a bead leaving through one face must come back through
// the other, and the porosity models must keep every particle's volume inside the domain to
// round-off, folding what straddles a periodic face into the cells across it.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "dem_node/solver/dem_solver.hpp"
#include "dem_node/solver/scene_check.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

using V = Eigen::Vector3d;
constexpr double kR = 0.5 * test::kDiameter;

std::vector<std::string> periodic_xy(std::vector<std::string> more = {}) {
  std::vector<std::string> s{"fluid.boundary_x_lo=\"periodic\"",
                             "fluid.boundary_x_hi=\"periodic\"",
                             "fluid.boundary_y_lo=\"periodic\"",
                             "fluid.boundary_y_hi=\"periodic\"",
                             "contacts.model=hertz_mindlin",
                             "contacts.restitution=0.9",
                             "contacts.friction=0.0",
                             "dem.substeps=100"};
  s.insert(s.end(), more.begin(), more.end());
  return s;
}

// Two beads approaching head-on along x at 0.2 m/s each, centred at x0 - 1.2 r and x0 + 1.2 r.
struct Rebound {
  V v0, v1, momentum;
};
Rebound collide(double x0) {
  const auto s = test::bead_scene({V(x0 - 1.2 * kR, 0.01, 0.01), V(x0 + 1.2 * kR, 0.01, 0.01)},
                                  {V(0.2, 0, 0), V(-0.2, 0, 0)}, periodic_xy());
  DemSolver solver(s, grid_from_scene(s));
  for (int k = 0; k < 150; ++k) solver.advance(1e-5);  // 1.5 ms: closing 0.5 ms, contact < 0.2 ms
  const auto& p = solver.particles();
  return {V(p.vx[0], p.vy[0], p.vz[0]), V(p.vx[1], p.vy[1], p.vz[1]),
          p.mass[0] * V(p.vx[0], p.vy[0], p.vz[0]) + p.mass[1] * V(p.vx[1], p.vy[1], p.vz[1])};
}

TEST(Periodic, PairAcrossTheFaceCollidesAsInTheMiddle) {
  const Rebound middle = collide(0.01);
  // The contact point on the face x = 0: one bead sits just inside x = 0.02, the other just past 0.
  const auto s = test::bead_scene({V(0.02 - 1.2 * kR, 0.01, 0.01), V(1.2 * kR, 0.01, 0.01)},
                                  {V(0.2, 0, 0), V(-0.2, 0, 0)}, periodic_xy());
  DemSolver solver(s, grid_from_scene(s));
  for (int k = 0; k < 150; ++k) solver.advance(1e-5);
  const auto& p = solver.particles();
  // The rebound is the same to round-off (the same forces in the same order, positions differ
  // by the period).
  EXPECT_NEAR(p.vx[0], middle.v0.x(), 1e-12);
  EXPECT_NEAR(p.vx[1], middle.v1.x(), 1e-12);
  // It did happen: restitution 0.9 within the soft model's 1%.
  EXPECT_NEAR(p.vx[1] - p.vx[0], 0.9 * 0.4, 0.01 * 0.36);
  EXPECT_NEAR(p.mass[0] * p.vx[0] + p.mass[1] * p.vx[1], 0.0, 1e-18);
  // Both stayed inside the box: positions wrap.
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_GE(p.x[i], 0.0);
    EXPECT_LT(p.x[i], 0.02);
  }
}

TEST(Periodic, BeadLeavingThroughOneFaceReturnsThroughTheOther) {
  const auto s = test::bead_scene({V(0.0198, 0.0003, 0.01)}, {V(0.5, -0.5, 0)}, periodic_xy());
  DemSolver solver(s, grid_from_scene(s));
  for (int k = 0; k < 100; ++k) solver.advance(1e-5);  // 1 ms: 0.5 mm along +x and -y
  const auto& p = solver.particles();
  EXPECT_NEAR(p.x[0], 0.0198 + 0.0005 - 0.02, 1e-12) << "out through x_hi, in through x_lo";
  EXPECT_NEAR(p.y[0], 0.0003 - 0.0005 + 0.02, 1e-12) << "out through y_lo, in through y_hi";
}

TEST(Periodic, PorosityConservesSolidVolumeAcrossPeriodicFaces) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 0.02), uz(0.002, 0.018);
  std::vector<V> pos;
  for (int i = 0; i < 40; ++i) pos.emplace_back(u(rng), u(rng), uz(rng));
  pos.emplace_back(0.3 * kR, 0.3 * kR, 0.01);  // straddles the x and y faces at once
  const std::vector<V> vel(pos.size(), V::Zero());
  const double volume = std::numbers::pi * test::kDiameter * test::kDiameter * test::kDiameter / 6;
  const double total = double(pos.size()) * volume;
  for (const char* model : {"centre", "divided", "kernel"}) {
    const auto s = test::bead_scene(
        pos, vel,
        periodic_xy({std::string("dem.porosity_model=") + model, "domain.cells=[5, 5, 4]",
                     "dem.min_porosity=1e-6", "walls.planes=[\"z_lo\", \"z_hi\"]"}));
    const Grid g = grid_from_scene(s);
    DemSolver solver(s, g);
    std::vector<double> uf(3 * g.cells(), 0.0), gp(3 * g.cells(), 0.0);
    solver.couple({uf.data(), gp.data(), 1000.0, 1e-3});
    double cells = 0.0, near_faces = 0.0;
    for (int k = 0; k < g.n[2]; ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) {
          const double v = solver.cell_solid_volume()[g.index(i, j, k)];
          cells += v;
          if (i == g.n[0] - 1 || j == g.n[1] - 1) near_faces += v;
        }
    EXPECT_NEAR(cells, total, 1e-12 * total) << model;
    // The corner bead's part past x = 0 and y = 0 is in the top cells of x and y, not mirrored.
    if (std::string(model) != "centre") {
      EXPECT_GT(near_faces, 0.0) << model;
    }
  }
}

TEST(Periodic, WallOnAPeriodicAxisIsRefusedNamingTheKey) {
  try {
    const auto s = test::bead_scene({V(0.01, 0.01, 0.01)}, {V::Zero()},
                                    periodic_xy({"walls.planes=[\"x_lo\", \"z_lo\"]"}));
    check_scene_names(s);
    FAIL() << "a wall on a periodic axis was accepted";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("walls.planes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("periodic"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coflux::dem
