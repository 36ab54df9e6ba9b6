// The fault suite (docs/reliability.md): a signal to each process of a running run at a random
// step, and a disk that fills up, each asserting its outcome: the run ends with status error and a
// reason that names the cause, every process of it is gone within seconds, and its summary.json
// is whole. Nothing is reported ok that is not.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <random>
#include <thread>

#include "runtime/local_process.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

using namespace std::chrono;
namespace fs = std::filesystem;

struct SignalCase {
  std::string name;
  std::string target;  // "launcher", "coupler", "fluid_node" or "dem_node"
  int sig;
  std::string reason;  // a phrase summary.json's error must hold
};

void PrintTo(const SignalCase& c, std::ostream* os) { *os << c.name; }

class SignalAtARandomStep : public ::testing::TestWithParam<SignalCase> {};

bool all_gone(const nlohmann::json& procs) {
  for (const char* p : {"coupler", "fluid_node", "dem_node"})
    if (runtime::local_process_state(procs[p].get<int>()) != runtime::ProcessState::gone)
      return false;
  return true;
}

TEST_P(SignalAtARandomStep, EndsTheRunWithItsReasonAndLeavesNoProcessBehind) {
  const SignalCase c = GetParam();
  const std::string out = fresh_dir("signal-" + c.name);
  // 20 s of a bead held in rising water, about 4 s of wall time; a frozen coupler is given up
  // after the step deadline.
  auto launcher = start_run({source("launch/scenes/settling_sphere.toml"), "--set",
                             "scene.duration=20", "--set", "fluid.velocity=[0.0, 0.0, 0.25]",
                             "--set", "output.record_every=0", "--set", "coupling.step_deadline=4"},
                            out);
  const auto t0 = steady_clock::now();
  while (read_file(out + "/coupler.log").find("dem_node ready") == std::string::npos &&
         steady_clock::now() - t0 < seconds(40))
    std::this_thread::sleep_for(milliseconds(20));
  const auto procs = read_json(out + "/processes.json");
  ASSERT_TRUE(procs.contains("coupler")) << read_file(out + "/launcher.out");
  std::mt19937 rng(std::random_device{}());
  const auto after = milliseconds(std::uniform_int_distribution<int>(200, 2500)(rng));
  std::this_thread::sleep_for(after);
  const pid_t victim = c.target == "launcher" ? launcher->pid() : procs[c.target].get<int>();
  ASSERT_EQ(::kill(victim, c.sig), 0);
  const auto sent = steady_clock::now();

  const auto code = launcher->wait_for(seconds(30));
  ASSERT_TRUE(code.has_value()) << "the launcher did not end";
  while (!all_gone(procs) && steady_clock::now() - sent < seconds(20))
    std::this_thread::sleep_for(milliseconds(20));
  const double ended_s = duration<double>(steady_clock::now() - sent).count();
  EXPECT_TRUE(all_gone(procs)) << "a process of the run is still there";
  const auto summary = read_json(out + "/summary.json");
  std::cout << c.name << ": signalled " << after.count() << " ms into the run, at step "
            << summary.value("steps", 0) << "; everything ended " << ended_s
            << " s later: " << summary.value("error", "") << "\n";
  EXPECT_NE(*code, 0);
  EXPECT_EQ(summary.value("status", ""), "error") << summary.dump(2);
  EXPECT_NE(summary.value("error", "").find(c.reason), std::string::npos) << summary.dump(2);
  // A frozen coupler is given up after the step deadline (4 s); all else is seen within seconds.
  EXPECT_LT(ended_s, c.sig == SIGSTOP ? 12.0 : 8.0);
}

INSTANTIATE_TEST_SUITE_P(
    Faults, SignalAtARandomStep,
    ::testing::Values(
        SignalCase{"coupler_killed", "coupler", SIGKILL, "coupler was killed by signal 9"},
        SignalCase{"coupler_terminated", "coupler", SIGTERM, "interrupted by the user"},
        SignalCase{"coupler_frozen", "coupler", SIGSTOP, "was stopped (SIGSTOP or a debugger)"},
        SignalCase{"fluid_terminated", "fluid_node", SIGTERM, "fluid_node"},
        SignalCase{"dem_killed", "dem_node", SIGKILL, "dem_node"},
        SignalCase{"launcher_killed", "launcher", SIGKILL, "the launcher that started the run"},
        SignalCase{"launcher_hung_up", "launcher", SIGHUP, "hung up (SIGHUP"},
        SignalCase{"launcher_terminated", "launcher", SIGTERM, "interrupted by the user"}),
    [](const auto& info) { return info.param.name; });

// A node killed before the handshake: the coupler, waiting for it to say ready, would wait its
// whole ready timeout (30 s); the launcher sees the node gone and ends the run within seconds,
// naming it.
TEST(Faults, ANodeKilledBeforeTheHandshakeEndsTheRunNamedWithinSeconds) {
  const std::string out = fresh_dir("killed-before-handshake");
  auto launcher = start_run({source("launch/scenes/settling_sphere.toml")}, out);
  const auto t0 = steady_clock::now();
  while (!fs::exists(out + "/processes.json") && steady_clock::now() - t0 < seconds(20))
    std::this_thread::sleep_for(milliseconds(2));
  const auto procs = read_json(out + "/processes.json");
  ASSERT_EQ(::kill(procs["dem_node"].get<int>(), SIGKILL), 0);
  const auto killed = steady_clock::now();
  const auto r = finish_run(*launcher, out, seconds(40));
  const double ended_s = duration<double>(steady_clock::now() - killed).count();
  std::cout << "ended " << ended_s << " s after the kill: " << r.summary.value("error", "") << "\n";
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(ended_s, 15.0);
  EXPECT_EQ(r.summary.value("status", ""), "error");
  EXPECT_NE(r.summary.value("error", "")
                .find("dem_node was killed by signal 9 before the run "
                      "started"),
            std::string::npos)
      << r.summary.dump(2);
  EXPECT_TRUE(all_gone(procs));
}

// A tmpfs of `size` mounted on `dir` for one test (root only: CI runs the suite as root).
class SmallDisk {
 public:
  SmallDisk(const std::string& dir, const std::string& size) : dir_(dir) {
    fs::create_directories(dir);
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }

 private:
  std::string dir_;
  bool mounted_ = false;
};

// The record fills the disk while the run goes: the run ends with status error naming the full
// disk, and its summary is whole (written into the room the run's folder set aside).
TEST(Faults, ADiskThatFillsWhileRecordingEndsTheRunWithTheReasonAndAWholeSummary) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const std::string disk = fresh_dir("disk-full");
  SmallDisk small(disk, "6m");
  if (!small.mounted()) GTEST_SKIP() << "this machine refuses a tmpfs mount";
  const std::string out = disk + "/run";
  fs::create_directories(out);
  // The pour column records every step's fields and particles: a few MiB a simulated second.
  const auto r = run({source("launch/scenes/pour_column.toml"), "--set", "scene.duration=2",
                      "--set", "output.record_every=1"},
                     out, seconds(120));
  std::cout << "disk full: exit " << r.exit_code << ", steps " << r.summary.value("steps", 0)
            << ": " << r.summary.value("error", "") << "\n";
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary.value("status", ""), "error") << r.output;
  EXPECT_NE(r.summary.value("error", "").find("No space left on device"), std::string::npos)
      << r.summary.dump(2) << r.output;
  EXPECT_GT(r.summary.value("steps", 0), 0);
}

// A disk with no room left before the run: refused at once, saying so, and no empty summary.
TEST(Faults, ADiskWithNoRoomIsRefusedBeforeTheRun) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const std::string disk = fresh_dir("disk-no-room");
  SmallDisk small(disk, "2m");
  if (!small.mounted()) GTEST_SKIP() << "this machine refuses a tmpfs mount";
  {
    std::ofstream fill(disk + "/filler", std::ios::binary);
    const std::string block(1 << 16, 'x');
    while (fill.write(block.data(), block.size())) {
    }
  }
  const std::string out = disk + "/run";
  runtime::SpawnOptions o;
  const std::string said = fresh_dir("disk-no-room-out") + "/launcher.out";
  o.stdout_file = said;
  o.stderr_file = "=stdout";
  o.env = loopback_env();
  runtime::ChildProcess p({bin("coflux"), "run", source("launch/scenes/settling_sphere.toml"),
                           "--set", "scene.duration=0.05", "--out", out},
                          o);
  const auto code = p.wait_for(seconds(30));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2) << read_file(said);
  EXPECT_NE(read_file(said).find("the disk is full"), std::string::npos) << read_file(said);
  EXPECT_FALSE(fs::exists(out + "/summary.json") && fs::file_size(out + "/summary.json") == 0);
}

}  // namespace
}  // namespace coflux::test
