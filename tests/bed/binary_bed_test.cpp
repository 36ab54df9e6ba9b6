// A bed of two sizes end to end (launch/scenes/binary_bed.toml: 2,000 beads of 1 mm and 500 of
// 2 mm, fluidized at 0.05 m/s, real launcher, coupler, vans fluid_node and dem_node over DDS on
// loopback). Both sizes are fluidized, each toward its own porosity, and a random mix sorts
// itself: the large sink, the small rise (docs/polydisperse.md). The record must carry each bead's
// own diameter (the counts of both sizes in every snapshot); the pressure drop must carry the
// buoyant weight of both sizes; the segregation index, the small beads' mean height over the
// large's, must go from its mixed start to well above it.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

struct Frame {
  size_t small = 0, large = 0;
  double index = 0;        // mean height of the small beads over that of the large
  double lower_large = 0;  // the share of large beads among the lower half of all beads
};

Frame frame(const h5::Dataset& pos, const h5::Dataset& dia, uint64_t row) {
  std::vector<double> x, d;
  pos.read_row(row, x);
  dia.read_row(row, d);
  Frame f;
  double zs = 0, zl = 0;
  std::vector<std::pair<double, bool>> by_height;  // (z, large)
  for (size_t i = 0; i < d.size(); ++i) {
    if (std::isnan(d[i])) continue;
    // Single precision in the record (msgs/coflux.idl): the sizes as stored.
    const bool large = d[i] == double(float(2e-3));
    if (!large && d[i] != double(float(1e-3)))
      ADD_FAILURE() << "row " << row << " bead " << i << " has diameter " << d[i];
    (large ? zl : zs) += x[3 * i + 2];
    ++(large ? f.large : f.small);
    by_height.emplace_back(x[3 * i + 2], large);
  }
  f.index = (zs / double(f.small)) / (zl / double(f.large));
  std::sort(by_height.begin(), by_height.end());
  const size_t half = by_height.size() / 2;
  for (size_t i = 0; i < half; ++i) f.lower_large += by_height[i].second;
  f.lower_large /= double(half);
  return f;
}

struct BinaryRun {
  nlohmann::json summary;
  Frame start, end;
};

BinaryRun run_binary(const std::string& name, const std::vector<std::string>& sets) {
  const std::string out = fresh_dir(name);
  std::vector<std::string> args{source("launch/scenes/binary_bed.toml")};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  const auto r = run(args, out, std::chrono::seconds(400));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  BinaryRun b{r.summary, {}, {}};
  const auto f = h5::File::open_read(out + "/run.h5");
  const auto rows = f.root().u64_attribute("complete_rows").at(0);
  const h5::Group p = f.root().open_group("particles");
  const h5::Dataset pos = p.open_dataset("position"), dia = p.open_dataset("diameter");
  EXPECT_GE(rows, 10u);
  b.start = frame(pos, dia, 0);
  b.end = frame(pos, dia, rows - 1);
  // Each bead keeps its own size through the exchange and the record.
  for (const Frame& fr : {b.start, b.end}) {
    EXPECT_EQ(fr.small, 2000u);
    EXPECT_EQ(fr.large, 500u);
  }
  return b;
}

// The start is the same in both tests: the sizes dealt at random over an fcc lattice 46 mm tall.
// Its index differs from 1 by chance only (about 9 layers' spread / sqrt(500), 3% of the mean
// height): within 0.1 of 1; and the large hold about their share of the whole, 0.2, of its lower
// half. Measured: 1.046 and 0.206 (docs/polydisperse.md).
void expect_mixed_start(const Frame& f) {
  EXPECT_NEAR(f.index, 1.0, 0.1);
  EXPECT_NEAR(f.lower_large, 0.2, 0.03);
}

// Fluidized at 0.07 m/s, above both sizes' minimum fluidization, each toward its own porosity
// (0.73 small, 0.54 large): the large sink below the small. Fully sorted, the lower half holds
// every large bead, a share 500 / 1250 = 0.4, and the index is that of two stacked layers,
// about 2.8 for these volumes (docs/polydisperse.md: 2.78 and 0.400 measured at 1.5 s). The
// bounds 2.0 and 0.36 are far from both the start and the settled bed of the next test (1.17,
// 0.236), and below the measured end by more than its wobble (2.78 to 2.87 over 1 to 3 s).
TEST(BinaryBed, FluidizedTwoSizesSortThemselvesAndCarryTheBuoyantWeightOfBoth) {
  const auto b = run_binary("binary-bed", {"scene.duration=1.5", "output.average_from=1.0"});
  expect_mixed_start(b.start);
  EXPECT_GT(b.end.index, 2.0) << "start " << b.start.index;
  EXPECT_GT(b.end.lower_large, 0.36);
  const auto& m = b.summary["metrics"];
  EXPECT_GT(m["size_segregation"].get<double>(), 2.0);
  ASSERT_EQ(m["particle_count"].get<double>(), 2500);

  // The buoyant weight of both sizes per area. The bed stands four cells tall, its dense layer of
  // large beads in the inlet cell, where a share of the drag lands on the inlet face; the probe
  // reads it to within a few per cent (-3.4% measured; +2.5% for a bed of 2 mm beads alone of the
  // same volume): 5%.
  const double pi = std::numbers::pi, rho_p = 2442, rho_f = 1000, g = 9.81, area = 0.02 * 0.02;
  const double solid = 2000 * pi * 1e-9 / 6 + 500 * pi * 8e-9 / 6;
  const double weight = solid * (rho_p - rho_f) * g / area;
  EXPECT_NEAR(m["pressure_drop"].get<double>(), weight, 0.05 * weight)
      << "buoyant weight per area " << weight << " Pa";
  EXPECT_LE(b.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
}

// The control: the same start in still water settles into a packed bed within half a second and
// stays as mixed as the fall left it (the large settle faster, so a little sorting: 1.17
// measured). Sorting to the fluidized test's bounds needs the fluidization, each size at its own
// diameter's drag.
TEST(BinaryBed, SettledInStillWaterTheTwoSizesStayMixed) {
  const auto b = run_binary("binary-bed-still", {"scene.duration=0.6", "output.average_from=0.4",
                                                 "fluid.inlet_velocity=0.0"});
  expect_mixed_start(b.start);
  EXPECT_LT(b.end.index, 1.4);
  EXPECT_LT(b.end.lower_large, 0.3);
}

}  // namespace
}  // namespace coflux::test
