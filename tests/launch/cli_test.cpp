// The launcher's command line as a user meets it: an unknown command or option is named with the
// nearest one, --version answers, a scene file after a repeated option is the scene, --help lists
// what ./launch/coflux adds (test, build), and a failed run says why even with --quiet and never
// points at a ParaView file.
#include <gtest/gtest.h>

#include "runtime/child_process.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

struct Output {
  int code = -1;
  std::string text;
};

// Runs the launcher with stdout and stderr captured together.
Output coflux(const std::vector<std::string>& args) {
  std::vector<std::string> argv{bin("coflux")};
  argv.insert(argv.end(), args.begin(), args.end());
  runtime::SpawnOptions opt;
  opt.capture_stdout = true;
  opt.stderr_file = "=stdout";
  opt.env = loopback_env();
  runtime::ChildProcess p(argv, opt);
  Output out;
  while (auto l = p.read_line(std::chrono::seconds(60))) out.text += *l + "\n";
  out.code = p.wait_for(std::chrono::seconds(10)).value_or(-1);
  return out;
}

bool has(const Output& o, const std::string& what) {
  return o.text.find(what) != std::string::npos;
}

TEST(Cli, AnUnknownCommandIsNamedWithTheNearestOne) {
  const auto o = coflux({"rnu", "scene.toml"});
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_TRUE(has(o, "coflux: unknown command 'rnu'; did you mean 'run'?")) << o.text;
  const auto far = coflux({"frobnicate"});
  EXPECT_EQ(far.code, 2);
  EXPECT_TRUE(has(far, "unknown command 'frobnicate' The commands: run, replay")) << far.text;
  EXPECT_FALSE(has(far, "A subcommand is required")) << far.text;
}

TEST(Cli, VersionAnswersWithTheProjectsVersion) {
  const auto o = coflux({"--version"});
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_EQ(o.text, std::string("coflux ") + COFLUX_VERSION + "\n");
}

TEST(Cli, AnUnknownOptionIsNamedNotTakenForTheScene) {
  const auto o = coflux({"run", "--outt", "/tmp/x"});
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_TRUE(has(o, "coflux run: unknown option --outt; did you mean --out?")) << o.text;
  EXPECT_FALSE(has(o, "File does not exist")) << o.text;
}

TEST(Cli, HelpListsTestAndBuildAndRunsNothing) {
  const auto o = coflux({"--help"});
  EXPECT_EQ(o.code, 0) << o.text;
  for (const char* c : {"run", "replay", "plot", "study", "scene-keys", "test", "build"})
    EXPECT_TRUE(has(o, std::string("  ") + c)) << c << "\n" << o.text;
  const auto t = coflux({"test"});
  EXPECT_EQ(t.code, 2);
  EXPECT_TRUE(has(t, "'test' is run by ./launch/coflux test, which builds first")) << t.text;
}

// `--set K=V SCENE`: the scene file after a repeated option is the run's scene, not an override.
TEST(Cli, ASceneFileAfterARepeatedOptionIsTheScene) {
  const std::string out = fresh_dir("cli-scene-after-set");
  const auto o = coflux({"run", "--set", "scene.duration=0.005", "--set", "output.record_every=0",
                         source("launch/scenes/settling_sphere.toml"), "--out", out, "--quiet"});
  EXPECT_EQ(o.code, 0) << o.text;
  const auto s = read_json(out + "/summary.json");
  EXPECT_EQ(s.value("scene", ""), "settling_sphere") << s.dump(2);
  EXPECT_EQ(s.value("steps", 0), 5);
}

// A run that fails says so on the terminal even with --quiet, with the reason, and does not
// point at a ParaView file of a run that did not finish.
TEST(Cli, AFailedRunSaysWhyEvenQuietAndOffersNoParaViewFile) {
  const std::string out = fresh_dir("cli-failed");
  // The bead's fluid is refused by the DEM's check before the run: a failure with a reason.
  const auto quiet = coflux({"run", source("launch/scenes/settling_sphere.toml"), "--set",
                             "drag.law=\"pape\"", "--out", out, "--quiet"});
  EXPECT_NE(quiet.code, 0);
  EXPECT_TRUE(has(quiet, "drag.law")) << quiet.text;
  // A run whose fluid side is a program that fails at once (/bin/false in fluid_node's place):
  // the run starts, the coupler writes its record's run.xdmf, and the run fails.
  const std::string out2 = fresh_dir("cli-failed-loud");
  const auto loud = coflux({"run", source("launch/scenes/settling_sphere.toml"), "--fluid-program",
                            "/bin/false", "--out", out2});
  EXPECT_NE(loud.code, 0) << loud.text;
  EXPECT_TRUE(has(loud,
                  "coflux: run failed: fluid_node exited with code 1 before the run "
                  "started"))
      << loud.text;
  EXPECT_TRUE(std::filesystem::exists(out2 + "/run.xdmf"));
  EXPECT_FALSE(has(loud, "in ParaView")) << loud.text;
  const std::string out3 = fresh_dir("cli-failed-quiet-run");
  const auto q2 = coflux({"run", source("launch/scenes/settling_sphere.toml"), "--fluid-program",
                          "/bin/false", "--out", out3, "--quiet"});
  EXPECT_NE(q2.code, 0);
  EXPECT_TRUE(has(q2, "coflux: run failed: fluid_node exited with code 1")) << q2.text;
  EXPECT_EQ(std::count(q2.text.begin(), q2.text.end(), '\n'), 1) << q2.text;
}

}  // namespace
}  // namespace coflux::test
