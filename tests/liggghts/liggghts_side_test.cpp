// The LIGGGHTS side end to end: the real launcher, coupler and fluid_node over DDS on loopback,
// with liggghts_node (real LIGGGHTS, under mpirun for two ranks) as the particle side. The same
// scenes as dem_node's, changed by dem.engine only, must give the same physics: a settling bead's
// terminal velocity from its drag law, the default bed's pressure drop from its buoyant weight,
// and the bed's height and porosity within 3% of dem_node's; the momentum audit compares the
// impulse LIGGGHTS integrated with the fluid's; a rank that dies is noticed.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <thread>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

using namespace std::chrono;

const std::string kLiggghts = "dem.engine=\"liggghts\"";

// The terminal velocity of the paper's law, as tests/settling_sphere_test.cpp checks dem_node's.
TEST(LiggghtsSide, SettlingBeadReachesItsDragLawsTerminalVelocity) {
  const std::string out = fresh_dir("liggghts-settling");
  const auto r = run({source("launch/scenes/settling_sphere.toml"), "--set", kLiggghts}, out);
  ASSERT_EQ(r.exit_code, 0) << r.output << read_file(out + "/dem_node.log");
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  const double eps = 1.0 - std::numbers::pi * 8e-9 / 6.0 / 8e-6;
  const double expected = paper_terminal_velocity(2e-3, 2442, 1000, 1e-3, 9.81, eps, 4.7);
  EXPECT_NEAR(r.summary["metrics"]["terminal_velocity"].get<double>(), expected, 0.005 * expected);
  EXPECT_LE(r.summary["balance"]["max_rel_imbalance"].get<double>(), 1e-12);
  EXPECT_EQ(r.summary["engine"]["dem"].value("name", ""), "liggghts") << r.summary.dump(2);
}

double buoyant_weight_per_area() {  // the default scene's 2,000 beads over 20 mm x 20 mm
  return 2000 * std::numbers::pi * 8e-9 / 6 * (2442 - 1000) * 9.81 / (0.02 * 0.02);
}

// The default scene with each engine, and LIGGGHTS on two ranks.
TEST(LiggghtsSide, DefaultBedMatchesDemNodeAndCarriesItsBuoyantWeightOnOneAndTwoRanks) {
  std::vector<std::pair<std::string, RunResult>> runs;
  for (const auto& [name, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"dem_node", {}},
           {"liggghts 1 rank", {"--set", kLiggghts}},
           {"liggghts 2 ranks", {"--set", kLiggghts, "--dem-ranks", "2"}}}) {
    const std::string out = fresh_dir("liggghts-bed-" + std::to_string(runs.size()));
    runs.emplace_back(name, run(args, out, seconds(300)));
    const auto& r = runs.back().second;
    ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.output << read_file(out + "/dem_node.log");
    ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  }
  const double weight = buoyant_weight_per_area();
  const auto& ref = runs[0].second.summary["metrics"];
  for (const auto& [name, r] : runs) {
    const auto& m = r.summary["metrics"];
    EXPECT_NEAR(m["pressure_drop"].get<double>(), weight, 0.02 * weight) << name;
    EXPECT_NEAR(m["bed_height"].get<double>(), ref["bed_height"].get<double>(),
                0.03 * ref["bed_height"].get<double>())
        << name;
    EXPECT_NEAR(m["bed_porosity"].get<double>(), ref["bed_porosity"].get<double>(),
                0.03 * ref["bed_porosity"].get<double>())
        << name;
    EXPECT_EQ(m["particle_count"].get<double>(), 2000) << name;
    // The audit held at its default tolerance (the run would have ended in error otherwise), and
    // with room: the two impulses agree to round-off.
    EXPECT_LE(r.summary["balance"]["max_rel_imbalance"].get<double>(), 1e-12) << name;
  }
  // One rank or two: the same bed, within its own fluctuation.
  const auto& one = runs[1].second.summary["metrics"];
  const auto& two = runs[2].second.summary["metrics"];
  EXPECT_NEAR(one["pressure_drop"].get<double>(), two["pressure_drop"].get<double>(),
              3 * one["pressure_drop_fluctuation"].get<double>());
  EXPECT_NEAR(one["bed_height"].get<double>(), two["bed_height"].get<double>(),
              0.01 * one["bed_height"].get<double>());
  EXPECT_EQ(runs[0].second.summary["engine"]["dem"].value("name", ""), "coflux");
  EXPECT_EQ(runs[2].second.summary["engine"]["dem"].value("ranks", 0), 2);
}

pid_t child_of(pid_t parent) {
  const std::string list = read_file("/proc/" + std::to_string(parent) + "/task/" +
                                     std::to_string(parent) + "/children");
  return list.empty() ? 0 : pid_t(std::stol(list));
}

// A rank killed mid-run takes the side with it (mpirun ends the job), and the coupler names the
// particle side within seconds rather than waiting on it.
TEST(LiggghtsSide, KilledRankIsNoticedAndNamed) {
  const std::string out = fresh_dir("liggghts-killed-rank");
  auto launcher =
      start_run({"--set", kLiggghts, "--dem-ranks", "2", "--set", "scene.duration=5"}, out);
  const auto t0 = steady_clock::now();
  while (!std::filesystem::exists(out + "/processes.json") &&
         steady_clock::now() - t0 < seconds(30))
    std::this_thread::sleep_for(milliseconds(50));
  const pid_t mpirun = read_json(out + "/processes.json")["dem_node"].get<int>();
  pid_t rank = 0;
  while (!(rank = child_of(mpirun)) && steady_clock::now() - t0 < seconds(30))
    std::this_thread::sleep_for(milliseconds(50));
  ASSERT_GT(rank, 0);
  std::this_thread::sleep_for(seconds(2));  // into the run
  ASSERT_EQ(::kill(rank, SIGKILL), 0);
  const auto killed = steady_clock::now();
  const auto r = finish_run(*launcher, out, seconds(60));
  EXPECT_LT(duration<double>(steady_clock::now() - killed).count(), 15.0);
  EXPECT_EQ(r.summary.value("status", ""), "error");
  EXPECT_NE(r.summary.value("error", "").find("dem_node"), std::string::npos) << r.summary.dump(2);
}

}  // namespace
}  // namespace coflux::test
