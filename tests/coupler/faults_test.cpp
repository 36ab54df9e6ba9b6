// Faults over the real bus. A stranger on the host (tests/intruder) forges samples into an
// unsecured run: each is refused as not of the run's peers, counted, and never used, so the run's
// result is bit for bit that of an undisturbed run; one already there at the handshake stops the
// run from starting; under DDS Security it reads and reaches nothing. A node stuck past
// coupling.step_deadline, or stopped, ends the run with an error naming it.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <thread>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

using namespace std::chrono;

size_t count_of(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = 0; (at = text.find(what, at)) != std::string::npos; at += what.size()) ++n;
  return n;
}

// The intruder (tests/intruder, made from msgs/coflux.idl alone) against the run the launcher is
// starting into `out`, once its processes are named: on the loopback bus alone, without the run's
// credentials.
std::unique_ptr<runtime::ChildProcess> start_intruder(const std::string& out,
                                                      const std::vector<std::string>& extra) {
  const auto t0 = steady_clock::now();
  while (!std::filesystem::exists(out + "/processes.json") &&
         steady_clock::now() - t0 < seconds(20))
    std::this_thread::sleep_for(milliseconds(10));
  const auto procs = read_json(out + "/processes.json");
  if (!procs.contains("run_id")) return nullptr;
  runtime::SpawnOptions o;
  o.stdout_file = out + "/intruder.log";
  o.stderr_file = "=stdout";
  o.env = loopback_env();
  // In the run's own DDS domain, as a stranger who has read the run's folder would be.
  std::vector<std::string> argv{bin("intruder"), "--partition", procs["run_id"].get<std::string>(),
                                "--domain", procs["dds_domain"].get<std::string>()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return std::make_unique<runtime::ChildProcess>(argv, o);
}

// The intruder's closing line, "... forged F, delivered D": F and D.
std::pair<uint64_t, uint64_t> forged_and_delivered(const std::string& said) {
  unsigned long long f = 0, d = 0;
  const auto at = said.find("forged ", said.rfind("intruder: "));
  if (at == std::string::npos ||
      std::sscanf(said.c_str() + at, "forged %llu, delivered %llu", &f, &d) != 2)
    return {0, 0};
  return {f, d};
}

const std::vector<std::string> kSettlingInRisingWater{source("launch/scenes/settling_sphere.toml"),
                                                      "--set",
                                                      "scene.duration=20",
                                                      "--set",
                                                      "fluid.velocity=[0.0, 0.0, 0.25]",
                                                      "--set",
                                                      "output.record_every=0"};

// Without DDS Security (`coflux run --insecure`), a stranger on the host reads the run, and forges
// the four samples that once steered it: a stop, an error status, the fluid's fields of the next
// step, and well-formed fields of the step with the water 0.05 m/s faster. Each node and the
// coupler accept only the participants matched at the handshake (docs/protocol.md "Who may
// write"), so every forged sample that reached a reader is refused and counted, exactly, in
// summary.json, and the run ends ok bit for bit as the undisturbed one.
TEST(Faults, ForgedSamplesOfAStrangerAreRefusedCountedAndNotUsed) {
  const std::string clean_dir = fresh_dir("faults-clean");
  const auto clean = run(kSettlingInRisingWater, clean_dir);
  ASSERT_EQ(clean.exit_code, 0) << clean.output;
  EXPECT_EQ(clean.summary["refused"].value("foreign_writer", -1), 0) << clean.summary.dump(2);

  const std::string out = fresh_dir("faults-forged");
  auto insecure = kSettlingInRisingWater;
  insecure.push_back("--insecure");
  auto launcher = start_run(insecure, out);
  const auto intruder = start_intruder(out, {"--count", "40"});
  ASSERT_TRUE(intruder);
  const auto r = finish_run(*launcher, out, seconds(60));
  const auto ic = intruder->wait_for(seconds(10));
  const std::string said = read_file(out + "/intruder.log");
  ASSERT_EQ(r.exit_code, 0) << r.output << said;
  ASSERT_TRUE(ic.has_value());
  ASSERT_EQ(*ic, 0) << "the intruder did not forge everything before the run ended: " << said;
  // Unsecured, it reads the run: the scene, the commands and the fields.
  EXPECT_EQ(said.find("scenes seen 0"), std::string::npos) << said;
  EXPECT_EQ(said.find("fluid fields seen 0"), std::string::npos) << said;
  const auto [forged, delivered] = forged_and_delivered(said);
  EXPECT_EQ(forged, 40u) << said;
  // Stops reach both nodes, statuses the coupler, fields the particle side: 10 of each, 50 in all.
  EXPECT_EQ(delivered, 50u) << said;
  EXPECT_EQ(r.summary["refused"].value("foreign_writer", uint64_t(0)), delivered)
      << r.summary["refused"].dump(2);
  EXPECT_EQ(r.summary["refused"]["coupler"].value("foreign_writer", uint64_t(0)), 10u);
  EXPECT_EQ(r.summary["refused"]["fluid"].value("foreign_writer", uint64_t(0)), 10u);
  EXPECT_EQ(r.summary["refused"]["dem"].value("foreign_writer", uint64_t(0)), 30u);
  EXPECT_NE(read_file(out + "/dem_node.log").find("which is not this run's peer"),
            std::string::npos);
  EXPECT_EQ(r.summary["metrics"]["terminal_velocity"].get<double>(),
            clean.summary["metrics"]["terminal_velocity"].get<double>());
  EXPECT_EQ(r.summary["balance"]["cum_impulse_particles"],
            clean.summary["balance"]["cum_impulse_particles"]);
}

// A stranger already writing the run's topics when the nodes meet (here with the partition
// wildcard, so into every run): neither the nodes nor the coupler can tell it from a peer, and the
// run refuses to start, saying so, within the ready timeout rather than running beside it.
TEST(Faults, AStrangerWritingBeforeTheHandshakeStopsTheRunFromStarting) {
  runtime::SpawnOptions o;
  const std::string out = fresh_dir("faults-stranger-first");
  o.stdout_file = out + "-intruder.log";
  o.stderr_file = "=stdout";
  o.env = loopback_env();
  // Each run has its own DDS domain unless the user sets one (msgs/bus.hpp): here the user has,
  // and the stranger is in it.
  const std::string domain = std::to_string(1 + ::getpid() % 200);
  runtime::ChildProcess intruder({bin("intruder"), "--partition", "*", "--blind", "--count",
                                  "1000000", "--give-up-after", "30", "--domain", domain},
                                 o);
  std::this_thread::sleep_for(milliseconds(800));  // its writers are there
  auto insecure = kSettlingInRisingWater;
  insecure.push_back("--insecure");
  ::setenv("COFLUX_DDS_DOMAIN", domain.c_str(), 1);
  const auto r = run(insecure, out, seconds(60));
  ::unsetenv("COFLUX_DDS_DOMAIN");
  intruder.signal(SIGKILL);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary.value("status", ""), "error");
  const std::string why = r.summary.value("error", "");
  EXPECT_NE(why.find("participants write"), std::string::npos) << why;
  EXPECT_NE(why.find("another process has joined the run's bus"), std::string::npos) << why;
  EXPECT_EQ(r.summary.value("steps", -1), 0) << r.summary.dump(2);
}

TEST(Faults, NodeStuckPastTheStepDeadlineIsNamed) {
  // 1,500 beads on a lattice and the most substeps allowed: one coupling step of the DEM takes
  // well over a second on this machine, alive on the bus all along, far beyond a 0.3 s deadline.
  std::ostringstream positions;
  positions << "particles.positions=[";
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 15; ++k)
        positions << (i + j + k ? "," : "") << "[" << 0.005 + 0.01 * i << "," << 0.005 + 0.01 * j
                  << "," << 0.5 + 0.02 * k << "]";
  positions << "]";
  const std::string out = fresh_dir("faults-stuck");
  const auto started = steady_clock::now();
  const auto r = run({source("launch/scenes/settling_sphere.toml"), "--set", positions.str(),
                      "--set", "dem.substeps=100000", "--set", "coupling.step_deadline=0.3",
                      "--set", "output.record_every=0"},
                     out, seconds(60));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.summary.value("status", ""), "error");
  EXPECT_NE(r.summary.value("error", "")
                .find("dem_node did not finish step 0 within the step deadline of 0.3 s"),
            std::string::npos)
      << r.summary.dump(2);
  EXPECT_LT(duration<double>(steady_clock::now() - started).count(), 30.0);
}

// The settling sphere in rising water (the bead stays in the tank for the whole run), started
// and waited for until the coupler has both nodes ready and is stepping: a node stopped before
// its ready status was seen would only meet the ready timeout.
std::unique_ptr<runtime::ChildProcess> start_stepping_sphere(int duration_s,
                                                             const std::string& out) {
  auto launcher = start_run({source("launch/scenes/settling_sphere.toml"), "--set",
                             "scene.duration=" + std::to_string(duration_s), "--set",
                             "fluid.velocity=[0.0, 0.0, 0.25]", "--set", "output.record_every=0"},
                            out);
  const auto t0 = steady_clock::now();
  while (!std::filesystem::exists(out + "/processes.json") &&
         steady_clock::now() - t0 < seconds(20))
    std::this_thread::sleep_for(milliseconds(10));
  while (read_file(out + "/coupler.log").find("dem_node ready") == std::string::npos &&
         steady_clock::now() - t0 < seconds(40))
    std::this_thread::sleep_for(milliseconds(20));
  std::this_thread::sleep_for(milliseconds(500));
  return launcher;
}

TEST(Faults, StoppedNodeIsNoticedAndNamed) {
  // SIGSTOP freezes every thread of dem_node, its DDS lease too: the coupler learns of it by
  // the lapsed liveliness (0.5 s lease) before the step deadline, and names the node. (Rising
  // water keeps the bead in the tank for the 30 s the run would last.)
  const std::string out = fresh_dir("faults-sigstop");
  auto launcher = start_stepping_sphere(30, out);
  const auto procs = read_json(out + "/processes.json");
  const pid_t dem = procs["dem_node"].get<int>();
  ASSERT_EQ(::kill(dem, SIGSTOP), 0);
  const auto stopped_at = steady_clock::now();
  const pid_t coupler = procs["coupler"].get<int>();
  // The coupler is the launcher's child: it is reaped at once, so kill(pid, 0) fails once it ended.
  while (::kill(coupler, 0) == 0 && steady_clock::now() - stopped_at < seconds(15))
    std::this_thread::sleep_for(milliseconds(20));
  const double noticed_s = duration<double>(steady_clock::now() - stopped_at).count();
  ::kill(dem, SIGCONT);
  const auto r = finish_run(*launcher, out, seconds(30));
  EXPECT_LT(noticed_s, 5.0);
  EXPECT_EQ(r.summary.value("status", ""), "error");
  EXPECT_NE(r.summary.value("error", "").find("dem_node"), std::string::npos) << r.summary.dump(2);
  // The steps that ran before the stop are timed as a finished run's are: the loop's wall time
  // holds the solvers' critical path and the rest.
  const auto& t = r.summary["timing"];
  EXPECT_GT(t.value("loop_s", 0.0), 0.0) << t.dump(2);
  EXPECT_GE(t.value("overhead_s", -1.0), 0.0) << t.dump(2);
}

TEST(Faults, CtrlCStopsTheRunAndEveryNodeEndsOnTheCouplersStop) {
  // Ctrl-C reaches the launcher, which tells the coupler; the coupler stops the nodes, naming the
  // steps it saw done. A node already a step further must take that stop too, and end as a
  // finished run's nodes do (exit 0), not by finding the coupler gone.
  const std::string out = fresh_dir("faults-ctrl-c");
  auto launcher = start_stepping_sphere(30, out);
  const auto sent = steady_clock::now();
  ASSERT_EQ(::kill(launcher->pid(), SIGINT), 0);
  const auto r = finish_run(*launcher, out, seconds(30));
  EXPECT_LT(duration<double>(steady_clock::now() - sent).count(), 10.0);
  EXPECT_EQ(r.summary.value("status", ""), "error");
  EXPECT_EQ(r.summary.value("error", ""), "interrupted by the user") << r.summary.dump(2);
  EXPECT_EQ(r.summary["exit_codes"].value("fluid_node", -1), 0)
      << read_file(out + "/fluid_node.log");
  EXPECT_EQ(r.summary["exit_codes"].value("dem_node", -1), 0) << read_file(out + "/dem_node.log");
  EXPECT_GT(r.summary.value("steps", 0), 0);
}

TEST(Faults, ACouplerHeldOffTheCpuLongerThanItsLeaseIsWaitedFor) {
  // A niced run beside full-priority work can leave the coupler off the CPU for seconds: its DDS
  // lease (0.5 s) lapses and the nodes' grace (2 s) runs out. The nodes were started beside it by
  // `coflux run`, so they ask the kernel, find it alive, and wait; the run then completes as if
  // nothing had happened. (SIGSTOP holds it off the CPU for 4 s, as starvation would.)
  const std::string out = fresh_dir("faults-coupler-starved");
  auto launcher = start_stepping_sphere(20, out);
  const pid_t coupler = read_json(out + "/processes.json")["coupler"].get<int>();
  ASSERT_EQ(::kill(coupler, SIGSTOP), 0);
  std::this_thread::sleep_for(seconds(4));
  ASSERT_EQ(::kill(coupler, SIGCONT), 0);
  const auto r = finish_run(*launcher, out, seconds(120));
  EXPECT_EQ(r.exit_code, 0) << r.summary.dump(2);
  EXPECT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  // The nodes did see the lapse outlast their grace (the test held the coupler off long enough
  // to matter), and waited.
  for (const char* log : {"/fluid_node.log", "/dem_node.log"})
    EXPECT_NE(read_file(out + log).find("process " + std::to_string(coupler) + " is alive"),
              std::string::npos)
        << log;
}

// The same intruder against a run with DDS Security, the default (docs/security.md): it holds no
// identity of the run's authority, so it is never matched. It reads nothing (not the scene, kept
// for late joiners, not one command or field), injects nothing, and the run ends bit for bit as
// the undisturbed one, its nodes having had nothing to refuse.
TEST(Security, IntruderNeitherReadsNorSteersASecuredRun) {
  const std::string clean_dir = fresh_dir("security-clean");
  const auto clean = run(kSettlingInRisingWater, clean_dir);
  ASSERT_EQ(clean.exit_code, 0) << clean.output;

  const std::string out = fresh_dir("security-intruded");
  auto launcher = start_run(kSettlingInRisingWater, out);
  // Blind: it reads nothing to forge from, so it forges stops and error statuses for the first
  // steps, into the run's partition.
  const auto intruder = start_intruder(out, {"--blind", "--count", "200", "--give-up-after", "5"});
  ASSERT_TRUE(intruder);
  const auto ic = intruder->wait_for(seconds(20));
  const auto r = finish_run(*launcher, out, seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(ic.has_value());
  const std::string said = read_file(out + "/intruder.log");
  EXPECT_EQ(*ic, 0) << said;
  EXPECT_NE(said.find("intruder: runs seen 0, scenes seen 0 (0 bytes of scene text), commands "
                      "seen 0, fluid fields seen 0, forged 200, delivered 0"),
            std::string::npos)
      << said;
  EXPECT_EQ(r.summary["refused"].value("foreign_writer", -1), 0) << r.summary.dump(2);
  for (const char* node : {"dem_node", "fluid_node"}) {
    const std::string log = read_file(out + "/" + node + ".log");
    EXPECT_EQ(count_of(log, "refused"), 0u) << log;
    EXPECT_EQ(count_of(log, "UNSECURED"), 0u) << log;
  }
  EXPECT_EQ(r.summary["metrics"]["terminal_velocity"].get<double>(),
            clean.summary["metrics"]["terminal_velocity"].get<double>());
  EXPECT_EQ(r.summary["balance"]["cum_impulse_particles"],
            clean.summary["balance"]["cum_impulse_particles"]);
  // The run's credentials: its authority's key is gone once it has signed.
  EXPECT_TRUE(std::filesystem::exists(out + "/security/identity.pem"));
  EXPECT_FALSE(std::filesystem::exists(out + "/security/ca.key"));
}

}  // namespace
}  // namespace coflux::test
