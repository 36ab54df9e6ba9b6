// coflux study end to end: the settling sphere at two DEM steps (and one step count the scene
// refuses), real runs; the CSV, Markdown and PNG it writes agree with the variants' own
// summary.json files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "tests/launch/png_check.hpp"
#include "tests/run_helpers.hpp"

using namespace coflux::test;
namespace fs = std::filesystem;

namespace {

// Splits one CSV line, honouring "quoted, fields".
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out{""};
  bool q = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      q = !q;
    } else if (c == ',' && !q) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

}  // namespace

TEST(Study, SettlingSphereAtTwoDemStepsAgainstTheAnalyticTerminalVelocity) {
  const std::string out = fresh_dir("study");
  // 0.3 s: about six relaxation times of the bead (v_t / g' = 0.26 / 5.8 = 0.045 s), so it is at
  // its terminal velocity; 300 coupling steps keep each run to a few seconds.
  const double vt = paper_terminal_velocity(2e-3, 2442, 1000, 1e-3, 9.81, 1.0, 4.7);
  char ref[64];
  std::snprintf(ref, sizeof ref, "terminal_velocity=%.17g", vt);
  const std::vector<std::string> argv{bin("coflux"),
                                      "study",
                                      source("launch/scenes/settling_sphere.toml"),
                                      "--vary",
                                      "dem.substeps=0,2,5",  // 0: refused by the scene check
                                      "--set",
                                      "scene.duration=0.3",
                                      "--metric",
                                      "terminal_velocity",
                                      "--reference",
                                      ref,
                                      "--out",
                                      out};
  coflux::runtime::SpawnOptions o;
  o.stdout_file = out + "/study.out";
  o.stderr_file = "=stdout";
  o.env = loopback_env();
  coflux::runtime::ChildProcess p(argv, o);
  const auto code = p.wait_for(std::chrono::seconds(120));
  const std::string log = read_file(out + "/study.out");
  ASSERT_TRUE(code) << log;
  EXPECT_EQ(*code, 1) << "a failed variant makes the study's exit code 1\n" << log;
  // Progress: one line per variant, and the study went on after the failure.
  for (const char* s : {"[1/3] variant_00  dem.substeps=0", "[2/3] variant_01  dem.substeps=2",
                        "[3/3] variant_02  dem.substeps=5"})
    EXPECT_NE(log.find(s), std::string::npos) << s << "\n" << log;

  std::ifstream csv(out + "/study.csv");
  ASSERT_TRUE(csv) << log;
  std::string line;
  std::getline(csv, line);
  const auto header = split_csv(line);
  const std::vector<std::string> want_header{"variant",
                                             "dem.substeps",
                                             "status",
                                             "wall_s",
                                             "terminal_velocity",
                                             "terminal_velocity_reference",
                                             "terminal_velocity_rel_error",
                                             "max_rel_error",
                                             "on_front",
                                             "is_reference",
                                             "run_dir",
                                             "message"};
  ASSERT_EQ(header, want_header);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(csv, line)) rows.push_back(split_csv(line));
  ASSERT_EQ(rows.size(), 3u);
  auto col = [&](const std::vector<std::string>& r, const std::string& name) {
    return r[std::find(header.begin(), header.end(), name) - header.begin()];
  };

  // The refused variant: failed, with the scene check's message, no metric.
  EXPECT_EQ(col(rows[0], "status"), "failed");
  EXPECT_NE(col(rows[0], "message").find("dem.substeps"), std::string::npos)
      << col(rows[0], "message");
  EXPECT_EQ(col(rows[0], "terminal_velocity"), "");
  EXPECT_EQ(col(rows[0], "on_front"), "0");

  std::vector<double> wall, err;
  for (size_t i = 1; i < 3; ++i) {
    const auto& r = rows[i];
    EXPECT_EQ(col(r, "variant"), "variant_0" + std::to_string(i));
    EXPECT_EQ(col(r, "dem.substeps"), i == 1 ? "2" : "5");
    ASSERT_EQ(col(r, "status"), "ok") << col(r, "message");
    const auto s = read_json(out + "/variant_0" + std::to_string(i) + "/summary.json");
    ASSERT_EQ(s.value("status", ""), "ok");
    const double m = s["metrics"]["terminal_velocity"].get<double>();
    // %.17g round-trips a double exactly.
    EXPECT_EQ(std::stod(col(r, "terminal_velocity")), m);
    EXPECT_EQ(std::stod(col(r, "wall_s")), s["wall_s"]["total"].get<double>());
    EXPECT_EQ(std::stod(col(r, "terminal_velocity_reference")), vt);
    const double e = std::fabs(m - vt) / vt;
    EXPECT_NEAR(std::stod(col(r, "terminal_velocity_rel_error")), e, 1e-15);
    EXPECT_NEAR(std::stod(col(r, "max_rel_error")), e, 1e-15);
    // The runs reached the terminal velocity: within 1% (the scene's own mark is 0.5% at 1 s).
    EXPECT_LT(e, 0.01);
    EXPECT_EQ(col(r, "is_reference"), "0");
    wall.push_back(std::stod(col(r, "wall_s")));
    err.push_back(e);
  }
  // The front of two points: each is on it unless the other is at least as good in both (errors
  // within a relative 1e-6 of each other are ties, pareto.hpp).
  for (size_t i = 0; i < 2; ++i) {
    const size_t j = 1 - i;
    const bool dominated = wall[j] <= wall[i] && err[j] <= err[i] * (1 + 1e-6) &&
                           (wall[j] < wall[i] || err[j] < err[i] * (1 - 1e-6));
    EXPECT_EQ(col(rows[i + 1], "on_front"), dominated ? "0" : "1") << i;
  }

  // The Markdown table: a header, its rule, one line per variant.
  const std::string md = read_file(out + "/study.md");
  size_t table_lines = 0;
  std::stringstream ms(md);
  for (std::string l; std::getline(ms, l);) table_lines += !l.empty() && l[0] == '|';
  EXPECT_EQ(table_lines, 5u) << md;
  EXPECT_NE(md.find("failed:"), std::string::npos) << md;
  EXPECT_TRUE(is_sensible_plot(out + "/study.png")) << log;
}
