// The shipped pour end to end (launch/scenes/pour_column.toml: an empty 20 mm column that an
// insertion box fills with 1,000 glass beads over 0.4 s; real launcher, coupler, reservoir
// fluid_node and dem_node over DDS on loopback). Every bead comes in, each under its own number;
// the record holds them all, from the empty column of step 0 to the full one; the bed comes to
// rest inside the column, and its core packs as equal spheres do at random (the scene's check).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

TEST(PourColumn, EveryInsertedBeadIsRecordedAndTheBedPacksAtRandom) {
  const std::string out = fresh_dir("pour-column");
  const auto r = run({source("launch/scenes/pour_column.toml")}, out, std::chrono::seconds(400));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  const auto& dem = r.summary["counters"]["dem"];
  EXPECT_EQ(dem["insertion"]["inserted"], 1000) << dem.dump(2);
  EXPECT_EQ(dem["insertion"]["count"], 1000);
  EXPECT_EQ(dem["particles"], 1000);
  // 2,500 a second for 0.4 s: beads came in 400 intervals, each 2 or 3 of them.
  EXPECT_EQ(dem["insertion"]["intervals_adding"], 400);

  const auto f = h5::File::open_read(out + "/run.h5");
  const auto rows = f.root().u64_attribute("complete_rows").at(0);
  const h5::Group p = f.root().open_group("particles");
  const auto counts = p.open_dataset("count").read_all_u64();
  ASSERT_EQ(counts.size(), rows);
  EXPECT_EQ(counts.front(), 0u);  // step 0: the column is empty
  EXPECT_EQ(counts.back(), 1000u);
  EXPECT_TRUE(std::is_sorted(counts.begin(), counts.end()));
  const h5::Dataset ids = p.open_dataset("id");
  EXPECT_EQ(ids.row_shape().at(0), 1000u);  // rows sized for every bead the insertion adds
  std::vector<uint64_t> last;
  ids.read_row(rows - 1, last);
  std::vector<uint64_t> expected(1000);
  std::iota(expected.begin(), expected.end(), uint64_t(0));
  EXPECT_EQ(last, expected);  // appended in the order they came, none lost

  // At rest, inside the column (radius 10 mm about (12, 12) mm, floor z = 0), each bead pressed
  // into the wall or the floor by less than 1% of its diameter (the soft contacts' overlap: the
  // deepest, at the wall that carries part of the bed's weight by friction, is about 1.4 um).
  std::vector<double> x;
  p.open_dataset("position").read_row(rows - 1, x);
  size_t outside = 0;
  for (size_t i = 0; i < 1000; ++i)
    outside += std::hypot(x[3 * i] - 0.012, x[3 * i + 1] - 0.012) > 0.009 + 2e-5 ||
               x[3 * i + 2] < 0.001 - 2e-5;
  EXPECT_EQ(outside, 0u);
  const auto& m = r.summary["metrics"];
  // A bead's weight lifted by one diameter is 6.3e-5 J: the bed's kinetic energy is ten
  // thousand times below one bead's worth of potential energy.
  EXPECT_LT(m["kinetic_energy"].get<double>(), 1e-9) << m.dump(2);
  ASSERT_EQ(r.summary["checks"].size(), 1u) << r.summary["checks"].dump(2);
  const auto& c = r.summary["checks"][0];
  EXPECT_EQ(c["figure"], "bed_core_porosity");
  EXPECT_TRUE(c["pass"].get<bool>()) << c.dump(2);
  std::printf("pour: core porosity %.4f (random packings 0.36 to 0.445), bed height %.4g m\n",
              c["computed"].get<double>(), m["bed_height"].get<double>());
}

}  // namespace
}  // namespace coflux::test
