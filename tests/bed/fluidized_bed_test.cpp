// The default scene end to end (real launcher, coupler, vans fluid_node and dem_node over DDS on
// loopback): a two-way fluidized bed of 2,000 beads. Whatever the drag law, a fluidized bed's
// pressure drop carries the buoyant weight of its particles per unit area (momentum conservation,
// docs/reference.md); the run's time-averaged pressure drop must land within 2% of it. The bed must
// also have expanded beyond its packed height and stayed bounded, and the exchanged momentum
// must balance to round-off.
#include <gtest/gtest.h>

#include <numbers>

#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

// `coflux run` with no scene: the README's first command.
TEST(FluidizedBed, DefaultScenePressureDropCarriesTheBuoyantWeight) {
  const std::string out = fresh_dir("fluidized-bed");
  const auto r = run({}, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  ASSERT_EQ(r.summary.value("scene", ""), "fluidized_bed_small");
  const auto& m = r.summary["metrics"];

  // The scene: 2000 beads of 2 mm, 2442 kg/m^3, in water, over a 20 mm x 20 mm section.
  const double n = 2000, d = 2e-3, rho_p = 2442, rho_f = 1000, g = 9.81, area = 0.02 * 0.02;
  ASSERT_EQ(m["particle_count"].get<double>(), n);
  const double weight = n * std::numbers::pi * d * d * d / 6 * (rho_p - rho_f) * g / area;
  const double dp = m["pressure_drop"].get<double>();
  EXPECT_NEAR(dp, weight, 0.02 * weight) << "buoyant weight per area " << weight << " Pa";

  // Packed at about 0.6 the bed would stand N V_p / (0.6 A) ~ 35 mm; fluidized it is taller, and
  // it stays well inside the 120 mm column.
  const double packed = n * std::numbers::pi * d * d * d / 6 / (0.6 * area);
  const double height = m["bed_height"].get<double>();
  EXPECT_GT(height, 1.1 * packed);
  EXPECT_LT(height, 0.1);
  const double eps = m["bed_porosity"].get<double>();
  EXPECT_GT(eps, 0.4);
  EXPECT_LT(eps, 0.9);
  // Numerically quiet: a porosity that jumps as particles cross cells would make the fluid's
  // continuity source, hence the pressure drop, swing by far more than the weight every interval
  // (the divided model does: +-1000 Pa here); the smooth kernel keeps it within a few per cent.
  EXPECT_LT(m["pressure_drop_fluctuation"].get<double>(), 0.1 * weight);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
}

// The paper's 42.3 mm column (launch/scenes/fluidized_bed_42mm.toml, 20,100 beads) at reduced
// duration: settled for 0.4 s, the inlet ramped to 0.05 m/s by 0.5 s, the pressure drop averaged
// over 0.6 to 0.8 s, once the bed is lifted. On 9 cells across, the staircase of whole cells has
// 8.5% more area than the column; the pressure drop is the buoyant weight over the true area
// pi R^2 only because the cut cells carry their open share (common/column_cells.hpp).
TEST(FluidizedBed, Column42mmPressureDropCarriesTheBuoyantWeightOverTheTrueArea) {
  const std::string out = fresh_dir("fluidized-bed-42mm");
  const auto r = run({source("launch/scenes/fluidized_bed_42mm.toml"), "--set",
                      "scene.duration=0.8", "--set", "output.average_from=0.6"},
                     out, std::chrono::seconds(900));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  const auto& m = r.summary["metrics"];
  const double n = 20100, d = 2e-3, rho_p = 2442, rho_f = 1000, g = 9.81, radius = 0.02115;
  ASSERT_EQ(m["particle_count"].get<double>(), n);
  const double weight = n * std::numbers::pi * d * d * d / 6 * (rho_p - rho_f) * g /
                        (std::numbers::pi * radius * radius);
  // The inlet table has a settling plateau and the fluidized one; the figure is the last's.
  const auto& dp = m["pressure_drop"].back();
  ASSERT_DOUBLE_EQ(dp["velocity"].get<double>(), 0.05);
  EXPECT_NEAR(dp["pressure_drop"].get<double>(), weight, 0.02 * weight)
      << "buoyant weight per true area " << weight << " Pa";
  // Bounded: the bed stays in the 300 mm column, and the exchange balances to round-off.
  EXPECT_LT(m["bed_height"].back()["bed_height"].get<double>(), 0.3);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
}

// The paper's DEM is 2-D: launch/scenes/fluidized_bed_2d.toml, 1,000 discs in a pseudo-2-D bed
// one bead thick. The momentum fact holds over the slab's section (40 mm x 2 mm), and every
// recorded disc is in the mid-plane y = 1 mm with no velocity across it.
TEST(FluidizedBed, DiscBedPressureDropCarriesTheBuoyantWeightOfItsSlab) {
  const std::string out = fresh_dir("fluidized-bed-2d");
  const auto r = run({source("launch/scenes/fluidized_bed_2d.toml"), "--set", "scene.duration=0.6",
                      "--set", "output.average_from=0.3", "--set", "output.record_every=100"},
                     out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  const auto& m = r.summary["metrics"];
  const double n = 1000, d = 2e-3, rho_p = 2442, rho_f = 1000, g = 9.81, area = 0.04 * 0.002;
  ASSERT_EQ(m["particle_count"].get<double>(), n);
  const double weight = n * std::numbers::pi * d * d * d / 6 * (rho_p - rho_f) * g / area;
  EXPECT_NEAR(m["pressure_drop"].get<double>(), weight, 0.02 * weight)
      << "buoyant weight per slab area " << weight << " Pa";
  EXPECT_LT(m["bed_height"].get<double>(), 0.2);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);

  const auto f = h5::File::open_read(out + "/run.h5");
  const auto complete = f.root().u64_attribute("complete_rows");
  const h5::Group p = f.root().open_group("particles");
  const h5::Dataset pos = p.open_dataset("position"), vel = p.open_dataset("velocity");
  ASSERT_GE(complete.at(0), 5u);
  std::vector<double> x, v;
  for (uint64_t row = 0; row < complete.at(0); ++row) {
    pos.read_row(row, x);
    vel.read_row(row, v);
    ASSERT_EQ(x.size(), 3 * size_t(n));
    for (size_t i = 0; i < size_t(n); ++i) {
      // Snapshots are single precision (msgs/coflux.idl): the mid-plane as stored.
      ASSERT_EQ(x[3 * i + 1], double(float(0.001))) << "row " << row << " disc " << i;
      ASSERT_EQ(v[3 * i + 1], 0.0) << "row " << row << " disc " << i;
    }
  }
}

}  // namespace
}  // namespace coflux::test
