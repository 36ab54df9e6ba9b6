// The momentum audit can fail, and says where. A fluid side that leaves a known share of the
// particles' force out of its equations (leaky_fluid_node, built for this test) is caught at the
// first interval, the error naming the step and the figure; the same run with the real fluid_node
// balances within the default tolerance. And the share a boundary takes is what the DEM's own cell
// sums put at the unsolved inlet: half of the bottom layer's force, read from run.h5, against the
// fluid's report of it.
#include <gtest/gtest.h>

#include <regex>

#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

const std::vector<std::string> kBed{source("launch/scenes/packed_bed.toml"),
                                    "--set",
                                    "scene.duration=0.01",
                                    "--set",
                                    "output.average_from=0.005",
                                    "--set",
                                    "output.record_every=1"};

TEST(Audit, ALeakingFluidIsCaughtAtTheFirstIntervalWithTheFigure) {
  auto args = kBed;
  args.insert(args.end(), {"--fluid-program", bin("leaky_fluid_node")});
  const std::string out = fresh_dir("audit-leak");
  const auto r = run(args, out);
  EXPECT_NE(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "error") << r.summary.dump(2);
  const std::string error = r.summary.value("error", "");
  EXPECT_NE(error.find("Newton's third law broken at step 0"), std::string::npos) << error;
  // Step 0 ran and is in the record, with the imbalance that ended the run.
  EXPECT_EQ(r.summary["steps"].get<int>(), 1) << error;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(error, m, std::regex("relative imbalance ([0-9.e+-]+)"))) << error;
  // The leak takes COFLUX_DROPPED_SHARE of what the solved faces get, which is all of the force
  // but the inlet's half layer: the bed's 47 layers drag alike, so half of one in 47.
  const double rel = std::stod(m[1].str());
  EXPECT_NEAR(rel, 1e-3 * (1 - 0.5 / 47), 1e-6) << error;
  std::vector<double> recorded;
  h5::File::open_read(out + "/run.h5")
      .root()
      .open_group("balance")
      .open_dataset("rel_imbalance")
      .read_row(0, recorded);
  EXPECT_NEAR(recorded.at(0), rel, 1e-3 * rel);
}

TEST(Audit, TheSameRunWithTheRealFluidBalancesAndItsInletTakesHalfTheBottomLayer) {
  const std::string out = fresh_dir("audit-clean");
  const auto r = run(kBed, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto& b = r.summary["balance"];
  EXPECT_LE(b["max_rel_imbalance"].get<double>(), 1e-12);
  EXPECT_EQ(b["tolerance"].get<double>(), 1e-10);

  const auto f = h5::File::open_read(out + "/run.h5");
  const auto fields = f.root().open_group("fields").open_group("particles");
  const auto balance = f.root().open_group("balance");
  const auto cells = f.root().open_group("grid").u64_attribute("cells");
  const size_t layer = size_t(cells.at(0)) * size_t(cells.at(1));
  const double dt = 1e-3;
  for (uint64_t k = 0; k < 10; ++k) {
    std::vector<double> force, boundary, fluid, particles;
    fields.open_dataset("force_on_fluid").read_row(k, force);
    balance.open_dataset("impulse_boundary").read_row(k, boundary);
    balance.open_dataset("impulse_fluid").read_row(k, fluid);
    balance.open_dataset("impulse_particles").read_row(k, particles);
    double bottom = 0, total = 0;
    for (size_t c = 0; c < force.size() / 3; ++c) {
      total += force[3 * c + 2];
      if (c < layer) bottom += force[3 * c + 2];
    }
    // The sides are periodic: only the inlet below the bed is unsolved.
    EXPECT_NEAR(boundary[2], 0.5 * bottom * dt, 1e-12 * std::abs(total * dt)) << "step " << k;
    EXPECT_EQ(boundary[0], 0.0);
    EXPECT_NEAR(fluid[2] + boundary[2], -particles[2], 1e-12 * std::abs(particles[2]));
    EXPECT_GT(std::abs(boundary[2]), 0.005 * std::abs(particles[2]));
  }
}

}  // namespace
}  // namespace coflux::test
