// How a run fails, end to end with real processes: a bad scene is refused before anything starts,
// with its file, line and key; a node killed mid-run is noticed by the coupler within 3 s and the
// run reports it; nodes started with different scenes are refused at the handshake; an output
// folder that cannot be, or that another run holds, is refused with the reason.
#include <gtest/gtest.h>
#include <signal.h>

#include <thread>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

using namespace std::chrono;

struct BadScene {
  const char* file;
  int line;
  const char* key;
};

// Readable test names in ctest instead of the parameter's bytes.
void PrintTo(const BadScene& b, std::ostream* os) { *os << b.file; }

class MalformedScene : public ::testing::TestWithParam<BadScene> {};

TEST_P(MalformedScene, RefusedNamingFileLineAndKey) {
  const BadScene b = GetParam();
  const std::string out = fresh_dir(std::string("bad-") + b.file);
  const std::string path = source(std::string("tests/scenes_bad/") + b.file);
  const auto r = run({path}, out, seconds(20));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  const std::string where = path + ":" + std::to_string(b.line) + ": " + b.key + ":";
  EXPECT_NE(r.output.find(where), std::string::npos) << "expected '" << where << "' in:\n"
                                                     << r.output;
  EXPECT_EQ(r.summary.value("status", ""), "error");
  EXPECT_NE(r.summary.value("error", "").find(where), std::string::npos) << r.summary.dump(2);
  // Nothing was started: no node logs.
  EXPECT_FALSE(std::filesystem::exists(out + "/coupler.log"));
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, MalformedScene,
    ::testing::Values(BadScene{"syntax_error.toml", 19, "particles.diameter"},
                      BadScene{"unknown_key.toml", 17, "fluid.velocty"},
                      BadScene{"wrong_type.toml", 20, "particles.density"},
                      BadScene{"negative_diameter.toml", 19, "particles.diameter"},
                      BadScene{"restitution_above_one.toml", 25, "contacts.restitution"},
                      BadScene{"nan_value.toml", 16, "fluid.viscosity"}),
    [](const auto& info) {
      std::string n = info.param.file;
      return n.substr(0, n.find('.'));
    });

TEST(RunFailures, OverrideOfUnknownKeyIsRefused) {
  const std::string out = fresh_dir("bad-override");
  const auto r = run({"--set", "fluid.densty=1000"}, out, seconds(20));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--set fluid.densty=1000: unknown key 'fluid.densty'"), std::string::npos)
      << r.output;
}

// A scene that runs long enough to be killed in the middle: no gravity, so the bead stays put.
std::vector<std::string> long_run() {
  return {source("launch/scenes/settling_sphere.toml"), "--set", "scene.duration=1000", "--set",
          "gravity.g=[0,0,0]"};
}

int wait_for_step(const std::string& out, int step, seconds timeout) {
  const auto end = steady_clock::now() + timeout;
  while (steady_clock::now() < end) {
    const std::string log = read_file(out + "/launcher.out");
    (void)log;
    const auto procs = read_json(out + "/processes.json");
    if (!procs.is_null() && std::filesystem::exists(out + "/coupler.log")) {
      std::this_thread::sleep_for(milliseconds(100));
      // The nodes are stepping once the coupler logged that both are ready.
      if (read_file(out + "/coupler.log").find("ready") != std::string::npos) {
        std::this_thread::sleep_for(milliseconds(step));
        return procs["dem_node"].get<int>();
      }
    }
    std::this_thread::sleep_for(milliseconds(50));
  }
  return -1;
}

bool alive(pid_t pid) {
  // A zombie (exited, not yet reaped by the launcher) counts as gone.
  const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
  if (stat.empty()) return false;
  const auto close = stat.rfind(')');
  return close != std::string::npos && stat.size() > close + 2 && stat[close + 2] != 'Z';
}

TEST(RunFailures, KilledDemNodeIsNoticedWithinThreeSeconds) {
  const std::string out = fresh_dir("kill-dem");
  auto launcher = start_run(long_run(), out);
  ASSERT_GT(wait_for_step(out, 500, seconds(30)), 0) << read_file(out + "/launcher.out");
  const auto procs = read_json(out + "/processes.json");
  const pid_t dem = procs["dem_node"].get<int>(), coupler = procs["coupler"].get<int>();
  ASSERT_TRUE(alive(coupler));
  const auto killed_at = steady_clock::now();
  ASSERT_EQ(::kill(dem, SIGKILL), 0);
  while (alive(coupler) && steady_clock::now() - killed_at < seconds(10))
    std::this_thread::sleep_for(milliseconds(10));
  const double noticed_s = duration<double>(steady_clock::now() - killed_at).count();
  EXPECT_LT(noticed_s, 3.0) << "the coupler took " << noticed_s << " s to notice; its log:\n"
                            << read_file(out + "/coupler.log");

  const auto r = finish_run(*launcher, out, seconds(30));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.summary.value("status", ""), "error");
  EXPECT_NE(r.summary["exit_codes"]["coupler"].get<int>(), 0);
  EXPECT_NE(r.summary.value("error", "").find("dem_node"), std::string::npos) << r.summary.dump(2);
  EXPECT_GT(r.summary["steps"].get<int>(), 0);
}

TEST(RunFailures, KilledFluidNodeIsNoticedAndNamed) {
  const std::string out = fresh_dir("kill-fluid");
  auto launcher = start_run(long_run(), out);
  ASSERT_GT(wait_for_step(out, 300, seconds(30)), 0);
  const auto procs = read_json(out + "/processes.json");
  ASSERT_EQ(::kill(procs["fluid_node"].get<int>(), SIGKILL), 0);
  const auto r = finish_run(*launcher, out, seconds(30));
  EXPECT_EQ(r.summary.value("status", ""), "error");
  EXPECT_NE(r.summary.value("error", "").find("fluid_node"), std::string::npos)
      << r.summary.dump(2);
}

// Nodes started by hand with different scenes (as on different hosts): the coupler refuses to
// start and says which node differs.
TEST(RunFailures, DifferentScenesAreRefusedAtTheHandshake) {
  const std::string out = fresh_dir("hash-mismatch");
  const std::string run_id = "mismatch-" + std::to_string(::getpid());
  const std::string scene = source("launch/scenes/settling_sphere.toml");
  runtime::SpawnOptions o;
  o.env = loopback_env();
  o.stdout_file = out + "/coupler.log";
  o.stderr_file = "=stdout";
  runtime::ChildProcess coupler(
      {bin("coupler"), "--run-id", run_id, "--scene", scene, "--out", out}, o);
  o.stdout_file = out + "/fluid.log";
  runtime::ChildProcess fluid({bin("fluid_node"), "--run-id", run_id, "--scene", scene}, o);
  o.stdout_file = out + "/dem.log";
  runtime::ChildProcess dem(
      {bin("dem_node"), "--run-id", run_id, "--scene", scene, "--set", "particles.density=2500"},
      o);
  const auto code = coupler.wait_for(seconds(30));
  ASSERT_TRUE(code.has_value());
  EXPECT_NE(*code, 0);
  const auto result = read_json(out + "/coupler.json");
  const std::string err = result.value("error", "");
  EXPECT_NE(err.find("refusing to start"), std::string::npos) << err;
  EXPECT_NE(err.find("dem_node"), std::string::npos) << err;
  // The nodes are told to stop and do not wait forever.
  EXPECT_TRUE(fluid.wait_for(seconds(10)).has_value());
  EXPECT_TRUE(dem.wait_for(seconds(10)).has_value());
}

// An output folder that cannot be one is refused with the reason, before anything starts (the
// launcher once aborted here, leaving no word but a C++ exception).
TEST(RunFailures, OutputFolderThatCannotBeMadeIsRefusedWithTheReason) {
  const std::string dir = fresh_dir("bad-out");
  const std::string file = dir + "/a-file";
  std::ofstream(file) << "not a folder\n";
  for (const auto& [out, why] : std::vector<std::pair<std::string, std::string>>{
           {file, "is a file, not a folder"},
           {file + "/below", "cannot make the run's folder"},
           {"/proc/no-such-folder/run", "cannot make the run's folder"}}) {
    runtime::SpawnOptions o;
    o.stdout_file = dir + "/launcher.out";
    o.stderr_file = "=stdout";
    o.env = loopback_env();
    runtime::ChildProcess p({bin("coflux"), "run", "--out", out, "--quiet"}, o);
    const auto code = p.wait_for(seconds(20));
    ASSERT_TRUE(code.has_value());
    EXPECT_EQ(*code, 2) << out;
    const std::string said = read_file(dir + "/launcher.out");
    EXPECT_NE(said.find(why), std::string::npos) << out << ": " << said;
    EXPECT_EQ(said.find("terminate called"), std::string::npos) << said;
  }
  EXPECT_EQ(read_file(file), "not a folder\n");
}

// Bytes that are not text, as the scene or in an override, are refused with exit 2 and a summary
// that is valid JSON (the launcher once aborted writing it).
TEST(RunFailures, BinaryScenesAndOverridesAreRefusedWithAReadableSummary) {
  const std::string dir = fresh_dir("binary-scene");
  std::string garbage;
  for (int i = 0; i < 3000; ++i) garbage += char((i * 7919 + 13) % 256);
  std::ofstream(dir + "/garbage.toml", std::ios::binary) << garbage;
  const std::vector<std::vector<std::string>> cases = {
      {dir + "/garbage.toml"}, {"--set", std::string("scene.name=\"\xff\xfe\"")}};
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string out = dir + "/run" + std::to_string(i);
    std::filesystem::create_directories(out);
    const auto r = run(cases[i], out, seconds(20));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(r.summary.value("status", ""), "error") << read_file(out + "/summary.json");
    EXPECT_FALSE(r.summary.value("error", "").empty());
  }
}

// Two runs into one folder: the second is refused while the first goes on, naming the folder, and
// the first's record and summary are its own (the second once truncated the first's run.h5, which
// then still reported ok).
TEST(RunFailures, SecondRunIntoTheSameFolderIsRefusedAndTheFirstIsUntouched) {
  const std::string out = fresh_dir("same-out");
  // The bead held still (no gravity) for 20,000 steps, a few seconds.
  auto first = start_run({source("launch/scenes/settling_sphere.toml"), "--set",
                          "scene.duration=20", "--set", "gravity.g=[0,0,0]"},
                         out);
  const auto t0 = steady_clock::now();
  while (!std::filesystem::exists(out + "/processes.json") &&
         steady_clock::now() - t0 < seconds(20))
    std::this_thread::sleep_for(milliseconds(20));
  const std::string second_dir = fresh_dir("same-out-second");
  runtime::SpawnOptions o;
  o.stdout_file = second_dir + "/launcher.out";
  o.stderr_file = "=stdout";
  o.env = loopback_env();
  runtime::ChildProcess second(
      {bin("coflux"), "run", source("launch/scenes/settling_sphere.toml"), "--out", out, "--quiet"},
      o);
  const auto code = second.wait_for(seconds(20));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2);
  EXPECT_NE(read_file(second_dir + "/launcher.out").find("is the folder of a run still going"),
            std::string::npos)
      << read_file(second_dir + "/launcher.out");
  // Twenty thousand steps take 25 s alone; on a loaded machine more.
  const auto r = finish_run(*first, out, seconds(180));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary.value("status", ""), "ok");
  EXPECT_EQ(r.summary["steps"].get<int>(), 20000);
}

// Scenes that ask more than a run can give are refused before any process starts, naming the key
// and the figure: 2^63 steps (an interval of 1e-300 s, a duration of 1e30 s) once wrapped into
// an undefined cast, and a grid too large for the bus or for this host's memory ended in an HDF5
// error that hid the cause.
TEST(RunFailures, StepsAndGridsBeyondWhatARunCanHoldAreRefusedAtStart) {
  const std::pair<std::string, std::vector<std::string>> cases[] = {
      {"coupling.interval", {"coupling.interval=1e-300"}},
      {"coupling.interval", {"scene.duration=1e30"}},
      {"domain.cells", {"domain.cells=[2000, 2000, 1000]"}},
      {"domain.cells", {"domain.cells=[1000, 1000, 1000]"}},
  };
  for (const auto& [key, sets] : cases) {
    std::vector<std::string> args{source("launch/scenes/settling_sphere.toml")};
    for (const auto& set : sets) args.insert(args.end(), {"--set", set});
    const std::string out = fresh_dir("bounds");
    const auto t0 = steady_clock::now();
    const auto r = run(args, out, seconds(30));
    EXPECT_EQ(r.exit_code, 2) << sets[0] << ": " << r.output;
    EXPECT_LT(duration<double>(steady_clock::now() - t0).count(), 10.0) << sets[0];
    const std::string why = r.summary.value("error", "");
    EXPECT_NE(why.find(key), std::string::npos) << sets[0] << ": " << why;
    EXPECT_TRUE(why.find("coupling steps") != std::string::npos ||
                why.find("DDS sequence") != std::string::npos ||
                why.find("of memory") != std::string::npos)
        << sets[0] << ": " << why;
    EXPECT_FALSE(std::filesystem::exists(out + "/processes.json")) << sets[0];
  }
}

// A coupler asked to record with nowhere to write says so at once (its nodes would otherwise
// wait for the record's readers until the handshake timed out).
TEST(RunFailures, ACouplerWithoutOutRefusesARecordingScene) {
  const std::string out = fresh_dir("no-out");
  runtime::SpawnOptions o;
  o.env = loopback_env();
  o.stdout_file = out + "/coupler.log";
  o.stderr_file = "=stdout";
  runtime::ChildProcess coupler({bin("coupler"), "--run-id", "no-out-" + std::to_string(::getpid()),
                                 "--scene", source("launch/scenes/settling_sphere.toml")},
                                o);
  const auto code = coupler.wait_for(seconds(10));
  ASSERT_TRUE(code.has_value());
  EXPECT_NE(*code, 0);
  EXPECT_NE(read_file(out + "/coupler.log")
                .find("output.record_every = 1 asks for a record but the coupler has no --out"),
            std::string::npos)
      << read_file(out + "/coupler.log");
}

}  // namespace
}  // namespace coflux::test
