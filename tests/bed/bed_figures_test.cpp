// The figures a fluidized-bed run reports, checked on inputs whose answer is known exactly:
// v_mf from a pressure-drop curve made of two lines, the plateaus of an inlet sweep, the pressure
// drop summed from a pressure gradient of known integral, and the height and porosity of a
// lattice bed counted by hand.
#include "dem_node/solver/bed_figures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "common/min_fluidization.hpp"
#include "common/plateaus.hpp"
#include "common/scene.hpp"
#include "dem_node/solver/core_volume.hpp"
#include "fluid_node/solver/pressure_drop_probe.hpp"

namespace coflux {
namespace {

scene::Scene bed_scene(const std::vector<std::string>& sets) {
  const char* text = R"(
[scene]
name = "bed"
duration = 10.0
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.02, 0.02, 0.1]
cells = [4, 4, 20]
[coupling]
interval = 1.0e-3
[fluid]
model = "vans"
density = 1000.0
viscosity = 1.0e-3
inlet_velocity = 0.05
boundary_z_lo = "inlet"
boundary_z_hi = "outlet"
[gravity]
g = [0.0, 0.0, -9.81]
[particles]
diameter = 2.0e-3
density = 2442.0
positions = [[0.01, 0.01, 0.01]]
[output]
metrics = ["pressure_drop", "bed_height", "bed_porosity"]
)";
  return scene::Scene::load_text(text, "bed.toml", sets);
}

TEST(MinFluidization, TwoLinesCrossWhereTheyShould) {
  // dp = 20000 U below 0.025 m/s, 500 Pa above: v_mf = 0.025 exactly.
  std::vector<CurvePoint> c;
  for (double u : {0.005, 0.01, 0.015, 0.02, 0.03, 0.04, 0.05})
    c.push_back({u, std::min(20000.0 * u, 500.0)});
  const auto f = min_fluidization(c);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->v_mf, 0.025, 1e-12);
  EXPECT_NEAR(f->dp_fluidized, 500.0, 1e-9);
  EXPECT_EQ(f->packed_points, 4u);
}

TEST(MinFluidization, NoisyCurveStaysClose) {
  // 1% alternating noise on both lines moves the crossing by about as much.
  std::vector<CurvePoint> c;
  int i = 0;
  for (double u : {0.004, 0.008, 0.012, 0.016, 0.02, 0.03, 0.035, 0.04, 0.045})
    c.push_back({u, std::min(25000.0 * u, 600.0) * (1.0 + ((i++ % 2) ? 0.01 : -0.01))});
  const auto f = min_fluidization(c);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->v_mf, 0.024, 0.024 * 0.03);
}

TEST(MinFluidization, RefusesACurveWithoutAPackedBranch) {
  EXPECT_FALSE(min_fluidization({{0.03, 500.0}, {0.04, 500.0}}));
}

TEST(Plateaus, SteadyRunAveragesItsSecondHalf) {
  const auto p = plateaus_from_scene(bed_scene({}));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_DOUBLE_EQ(p[0].begin, 5.0);
  EXPECT_DOUBLE_EQ(p[0].end, 10.0);
  EXPECT_DOUBLE_EQ(p[0].velocity, 0.05);
  EXPECT_DOUBLE_EQ(plateaus_from_scene(bed_scene({"output.average_from=2.0"}))[0].begin, 2.0);
  EXPECT_THROW(plateaus_from_scene(bed_scene({"output.average_from=12.0"})), scene::SceneError);
}

TEST(Plateaus, SweepUpAndDown) {
  // Up 0.01 -> 0.03 and down again, each held 2 s with 0.5 s ramps between.
  const auto p = plateaus_from_scene(bed_scene(
      {"fluid.inlet_table=[0.0, 0.01, 2.0, 0.01, 2.5, 0.03, 4.5, 0.03, 5.0, 0.01, 7.0, 0.01]"}));
  // The last velocity is held from 5 s to the end of the run (10 s): one plateau, not the table's
  // 5-7 s and a hold after it.
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p[0].begin, 1.0);
  EXPECT_TRUE(p[0].rising);
  EXPECT_DOUBLE_EQ(p[1].velocity, 0.03);
  EXPECT_TRUE(p[1].rising);
  EXPECT_DOUBLE_EQ(p[1].begin, 3.5);
  EXPECT_FALSE(p[2].rising);
  EXPECT_DOUBLE_EQ(p[2].velocity, 0.01);
  EXPECT_DOUBLE_EQ(p[2].begin, 7.5);
  EXPECT_DOUBLE_EQ(p[2].end, 10.0);
}

TEST(Plateaus, HoldsBeforeTheTableAndPointsAtOneVelocityAreOnePlateau) {
  // The inlet holds 0.01 m/s from t = 0 (before the table's first time) to 3 s, written as three
  // points; then 0.02 m/s to the end.
  const auto p = plateaus_from_scene(
      bed_scene({"fluid.inlet_table=[1.0, 0.01, 2.0, 0.01, 3.0, 0.01, 3.5, 0.02, 10.0, 0.02]"}));
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p[0].begin, 1.5);
  EXPECT_DOUBLE_EQ(p[0].end, 3.0);
  EXPECT_DOUBLE_EQ(p[1].begin, 6.75);
  EXPECT_DOUBLE_EQ(p[1].end, 10.0);
}

TEST(Plateaus, AverageFromMovesTheFinalPlateausWindow) {
  // Settle, ramp to 0.05 m/s by 0.5 s and hold to the end (10 s): by default 5.25 .. 10 s.
  const std::string table = "fluid.inlet_table=[0.0, 0.0, 0.4, 0.0, 0.5, 0.05]";
  EXPECT_DOUBLE_EQ(plateaus_from_scene(bed_scene({table})).back().begin, 5.25);
  const auto p = plateaus_from_scene(bed_scene({table, "output.average_from=0.6"}));
  EXPECT_DOUBLE_EQ(p.back().begin, 0.6);
  EXPECT_DOUBLE_EQ(p.back().velocity, 0.05);
  EXPECT_DOUBLE_EQ(p.front().begin, 0.2);  // the settling plateau keeps its second half
  // Before the final plateau starts, or past the end: refused naming the key.
  EXPECT_THROW(plateaus_from_scene(bed_scene({table, "output.average_from=0.3"})),
               scene::SceneError);
  EXPECT_THROW(plateaus_from_scene(bed_scene({table, "output.average_from=10.0"})),
               scene::SceneError);
}

TEST(PressureDropProbe, IntegratesTheDynamicGradient) {
  // dp/dz = rho g_z - G inside 0 < z < 0.05 (a bed), rho g_z above: dP = G * 0.05 exactly, as
  // the cells split the bed at a face.
  const auto s = bed_scene({});
  fluid::PressureDropProbe probe(s);
  ASSERT_TRUE(probe.active());
  const double G = 6000.0, rho_g = 1000.0 * -9.81;
  std::vector<double> gp(3 * 4 * 4 * 20, 0.0);
  for (int k = 0; k < 20; ++k)
    for (int c = 0; c < 16; ++c) gp[3 * (c + 16 * k) + 2] = rho_g - (k < 10 ? G : 0.0);
  EXPECT_NEAR(probe.pressure_drop(gp), G * 0.05, 1e-9 * G);
}

TEST(PressureDropProbe, ColumnAveragesOnlyOpenCells) {
  // With a column of radius 8 mm the corner cells are outside; whatever the gradient there,
  // it does not count.
  const auto s = bed_scene({"walls.cylinder_radius=0.008", "walls.cylinder_axis=[0.01, 0.01]"});
  fluid::PressureDropProbe probe(s);
  std::vector<double> gp(3 * 4 * 4 * 20, 1000.0 * -9.81);
  for (int k = 0; k < 20; ++k)
    for (int c : {0, 3, 12, 15}) gp[3 * (c + 16 * k) + 2] = -1e9;
  EXPECT_NEAR(probe.pressure_drop(gp), 0.0, 1e-9);
}

TEST(BedFigures, LatticeHeightAndPorosity) {
  // 10 x 10 beads per layer on a 2 mm pitch, 10 layers: 99% of the centres lie at or below the
  // top layer's, z = 0.019, so H = 0.019 + 0.001 = 0.02 m; eps = 1 - 1000 V_p / (A H).
  const auto s = bed_scene({});
  dem::BedFigures bed(s);
  dem::Particles p;
  p.resize(1000);
  const double d = 2e-3, vp = std::numbers::pi * d * d * d / 6;
  for (int k = 0, i = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int l = 0; l < 10; ++l, ++i) {
        p.x[size_t(i)] = 1e-3 + 2e-3 * l;
        p.y[size_t(i)] = 1e-3 + 2e-3 * j;
        p.z[size_t(i)] = 1e-3 + 2e-3 * k;
        p.diameter[size_t(i)] = d;
        p.volume[size_t(i)] = vp;
      }
  const double h = bed.bed_height(p);
  EXPECT_NEAR(h, 0.02, 1e-15);
  EXPECT_NEAR(bed.bed_porosity(p, h), 1.0 - 1000 * vp / (0.02 * 0.02 * 0.02),
              1e-13);  // a sum of 1000
  // The centres' mean is 0.01 m, so the uniform bed of the same centre of mass is 0.02 m tall:
  // a packed lattice's two heights agree.
  EXPECT_NEAR(bed.uniform_height(p), 0.02, 1e-15);
  // Throw the top layer (a tenth of the beads) up by 10 cm: the mean rises by 0.1 / 10, so the
  // uniform height by 2 * 0.01 = 0.02 m.
  for (size_t i = 900; i < 1000; ++i) p.z[i] += 0.1;
  EXPECT_NEAR(bed.uniform_height(p), 0.04, 1e-14);
}

// The volume of a sphere inside a cylinder slab, held against a Monte Carlo count of points drawn
// in the sphere (4e6 of them: the count's standard error is below 2.5e-4 of the sphere's volume,
// so 1.5e-3 is six of them), for spheres the wall cuts, the faces cut, both, and neither.
TEST(CoreVolume, TheExactVolumeInsideACylinderSlabMatchesACountOfPoints) {
  const dem::CylinderSlab core{0.0, 0.0, 0.006, 0.004, 0.016};
  const double a = 1e-3, whole = 4.0 / 3.0 * std::numbers::pi * a * a * a;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-a, a);
  struct Case {
    double x, y, z;
  };
  for (const Case& c :
       {Case{0.0055, 0.0, 0.010}, Case{0.0042, 0.0042, 0.010}, Case{0.0, 0.0, 0.0165},
        Case{0.0058, 0.0, 0.0038}, Case{0.0, 0.003, 0.010}, Case{0.0071, 0.0, 0.010}}) {
    size_t in = 0, drawn = 0;
    while (drawn < 4000000) {
      const double dx = u(rng), dy = u(rng), dz = u(rng);
      if (dx * dx + dy * dy + dz * dz > a * a) continue;
      ++drawn;
      const double x = c.x + dx, y = c.y + dy, z = c.z + dz;
      in += std::hypot(x, y) <= core.radius && z >= core.z0 && z <= core.z1;
    }
    const double counted = double(in) / double(drawn);
    EXPECT_NEAR(dem::sphere_volume_inside(core, c.x, c.y, c.z, a) / whole, counted, 1.5e-3)
        << c.x << " " << c.y << " " << c.z;
  }
  // Wholly inside, and cut by a face through its centre: exactly all and half.
  EXPECT_NEAR(dem::sphere_volume_inside(core, 0.0, 0.0, 0.01, a), whole, 1e-12 * whole);
  EXPECT_NEAR(dem::sphere_volume_inside(core, 0.0, 0.0, 0.016, a), 0.5 * whole, 1e-12 * whole);
}

}  // namespace
}  // namespace coflux
