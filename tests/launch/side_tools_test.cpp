// What the launcher asks of the sides instead of linking their solvers (docs/architecture.md):
// `--check-scene` refuses what a side's own styles refuse, with the file, line and key, and says
// which figures of merit the side computes; `--list-styles` gives every registered style, which
// `coflux scene-keys` shows by its key; `coflux eval` evaluates a drag law with the solver's code.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "runtime/child_process.hpp"
#include "tests/run_helpers.hpp"

namespace coflux {
namespace {

using test::bin;
using test::source;

struct Output {
  int code = -1;
  std::string text;
};

// Runs a program with its stdout and stderr captured together.
Output run_program(std::vector<std::string> argv, const std::string& stdin_file = "") {
  if (!stdin_file.empty()) {
    std::string line;
    for (const auto& a : argv) line += "'" + a + "' ";
    argv = {"/bin/sh", "-c", line + "< '" + stdin_file + "'"};
  }
  runtime::SpawnOptions opt;
  opt.capture_stdout = true;
  opt.stderr_file = "=stdout";
  runtime::ChildProcess p(argv, opt);
  Output out;
  while (auto l = p.read_line(std::chrono::seconds(20))) out.text += *l + "\n";
  out.code = p.wait_for(std::chrono::seconds(5)).value_or(-1);
  return out;
}

TEST(SideTools, EachSideChecksItsOwnStylesAndNamesTheKey) {
  const std::string scene = source("launch/scenes/fluidized_bed_small.toml");
  const auto good = run_program({bin("dem_node"), "--check-scene", "--scene", scene});
  ASSERT_EQ(good.code, 0) << good.text;
  const auto metrics = nlohmann::json::parse(good.text).at("metrics");
  EXPECT_NE(std::find(metrics.begin(), metrics.end(), "bed_height"), metrics.end()) << good.text;

  const auto bad = run_program(
      {bin("dem_node"), "--check-scene", "--scene", scene, "--set", "drag.law=\"pape\""});
  EXPECT_EQ(bad.code, 2) << bad.text;
  EXPECT_NE(bad.text.find("drag.law: unknown drag law 'pape'"), std::string::npos) << bad.text;
  // The fluid does not own the drag law: it lets the DEM refuse it.
  EXPECT_EQ(run_program({bin("fluid_node"), "--check-scene", "--scene", scene, "--set",
                         "drag.law=\"pape\""})
                .code,
            0);
  const auto unknown_solver = run_program({bin("fluid_node"), "--check-scene", "--scene", scene,
                                           "--set", "fluid.pressure_solver=\"jacobi\""});
  EXPECT_EQ(unknown_solver.code, 2) << unknown_solver.text;
  EXPECT_NE(unknown_solver.text.find("fluid.pressure_solver"), std::string::npos)
      << unknown_solver.text;

  // The launcher refuses the run before any process joins the bus, with the side's words.
  const auto run =
      run_program({bin("coflux"), "run", scene, "--out", test::fresh_dir("side-tools-refused"),
                   "--set", "drag.law=\"pape\""});
  EXPECT_EQ(run.code, 2) << run.text;
  EXPECT_NE(run.text.find("unknown drag law 'pape'"), std::string::npos) << run.text;
}

TEST(SideTools, SceneKeysShowEveryRegisteredStyleByItsKey) {
  const auto styles = run_program({bin("dem_node"), "--list-styles"});
  ASSERT_EQ(styles.code, 0) << styles.text;
  const auto laws = nlohmann::json::parse(styles.text).at("drag.law");
  for (const char* law : {"paper", "di_felice", "wen_yu", "gidaspow", "beetstra", "rong"})
    EXPECT_NE(std::find(laws.begin(), laws.end(), law), laws.end()) << law;

  const auto keys = run_program({bin("coflux"), "scene-keys"});
  ASSERT_EQ(keys.code, 0) << keys.text;
  const auto at = keys.text.find("\ndrag.law ");
  ASSERT_NE(at, std::string::npos) << keys.text;
  const std::string line = keys.text.substr(at + 1, keys.text.find('\n', at + 1) - at - 1);
  EXPECT_NE(line.find("registered in dem_node: "), std::string::npos) << line;
  EXPECT_NE(line.find("rong"), std::string::npos) << line;
  EXPECT_NE(keys.text.find("registered in fluid_node: "), std::string::npos);
}

TEST(SideTools, EvalGivesTheDragOfTheScenesLaw) {
  // A bead alone (porosity 1) in water at 0.1 m/s, Re = 200: the paper's law is Schiller-Naumann,
  // written here from its formula.
  const double d = 2e-3, rho = 1000.0, mu = 1e-3, u = 0.1, re = rho * d * u / mu;
  const double cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
  const double want = cd * std::numbers::pi * rho * d * d * u * u / 8.0;
  std::ifstream in(source("launch/scenes/fluidized_bed_small.toml"));
  const std::string scene{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string request = test::fresh_dir("side-tools-eval") + "/request.json";
  std::ofstream(request)
      << nlohmann::json{{"scene", scene}, {"drag", {{"porosity", {1.0}}, {"slip", {u}}}}}.dump();
  const auto got = run_program({bin("coflux"), "eval"}, request);
  ASSERT_EQ(got.code, 0) << got.text;
  const auto answer = nlohmann::json::parse(got.text);
  EXPECT_EQ(answer.at("drag_law"), "paper");
  EXPECT_NEAR(answer.at("drag")[0].get<double>(), want, 1e-12 * want);

  std::ofstream(request) << nlohmann::json{{"scene", scene}, {"drag_coefficient", {}}}.dump();
  const auto bad = run_program({bin("coflux"), "eval"}, request);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.text.find("unknown question \"drag_coefficient\""), std::string::npos) << bad.text;
}

}  // namespace
}  // namespace coflux
