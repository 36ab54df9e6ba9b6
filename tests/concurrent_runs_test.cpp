// Two runs at the same time on one machine: each has its own run id, hence its own DDS partition,
// so neither sees the other's samples and both finish with their own, correct results.
#include <gtest/gtest.h>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

TEST(ConcurrentRuns, TwoRunsOnOneMachineDoNotMix) {
  const std::string out_a = fresh_dir("concurrent-a"), out_b = fresh_dir("concurrent-b");
  const std::string scene = source("launch/scenes/settling_sphere.toml");
  auto a = start_run({scene, "--set", "particles.density=2442"}, out_a);
  auto b = start_run({scene, "--set", "particles.density=7800"}, out_b);
  const auto ra = finish_run(*a, out_a, std::chrono::seconds(120));
  const auto rb = finish_run(*b, out_b, std::chrono::seconds(120));
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  ASSERT_EQ(rb.exit_code, 0) << rb.output;
  EXPECT_NE(ra.summary["run_id"], rb.summary["run_id"]);

  const double eps = 1.0 - std::numbers::pi * 8e-9 / 6.0 / 8e-6;
  const double va = paper_terminal_velocity(2e-3, 2442, 1000, 1e-3, 9.81, eps, 4.7);
  const double vb = paper_terminal_velocity(2e-3, 7800, 1000, 1e-3, 9.81, eps, 4.7);
  EXPECT_NEAR(ra.summary["metrics"]["terminal_velocity"].get<double>(), va, 0.005 * va);
  EXPECT_NEAR(rb.summary["metrics"]["terminal_velocity"].get<double>(), vb, 0.005 * vb);
  EXPECT_EQ(ra.summary["steps"].get<int>(), 1000);
  EXPECT_EQ(rb.summary["steps"].get<int>(), 1000);
  EXPECT_LE(ra.summary["balance"]["max_rel_imbalance"].get<double>(), 1e-12);
  EXPECT_LE(rb.summary["balance"]["max_rel_imbalance"].get<double>(), 1e-12);
}

}  // namespace
}  // namespace coflux::test
