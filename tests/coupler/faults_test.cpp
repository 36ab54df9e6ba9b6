// Faults over the real bus: malformed samples injected into a running settling sphere (by
// bus_injector) are refused by the nodes with their reason and never used, so the run's result
// is bit for bit that of an undisturbed run; a node that is alive but stuck past
// coupling.step_deadline ends the run with an error naming it.
#include <gtest/gtest.h>
#include <signal.h>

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

// bus_injector against the run the launcher is starting into `out`, once its processes are named:
// on the loopback bus alone, without the run's credentials.
std::unique_ptr<runtime::ChildProcess> start_injector(const std::string& out,
                                                      const std::vector<std::string>& extra) {
  const auto t0 = steady_clock::now();
  while (!std::filesystem::exists(out + "/processes.json") &&
         steady_clock::now() - t0 < seconds(20))
    std::this_thread::sleep_for(milliseconds(10));
  const auto procs = read_json(out + "/processes.json");
  if (!procs.contains("run_id")) return nullptr;
  runtime::SpawnOptions o;
  o.stdout_file = out + "/injector.log";
  o.stderr_file = "=stdout";
  o.env = loopback_env();
  std::vector<std::string> argv{bin("bus_injector"), "--run-id", procs["run_id"].get<std::string>(),
                                "--scene", source("launch/scenes/settling_sphere.toml")};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return std::make_unique<runtime::ChildProcess>(argv, o);
}

TEST(Faults, MalformedSamplesAreRefusedWithAReasonAndNotUsed) {
  // 40 s (40,000 steps, about 8 s of wall time) gives the injector time to join and inject 40
  // steps' worth; water rising at 0.25 m/s, just below v_t, keeps the bead from reaching the
  // bottom in that time.
  const std::vector<std::string> scene{source("launch/scenes/settling_sphere.toml"),
                                       "--set",
                                       "scene.duration=40",
                                       "--set",
                                       "fluid.velocity=[0.0, 0.0, 0.25]",
                                       "--set",
                                       "output.record_every=0"};
  const std::string clean_dir = fresh_dir("faults-clean");
  const auto clean = run(scene, clean_dir);
  ASSERT_EQ(clean.exit_code, 0) << clean.output;

  // Without DDS Security, as `coflux run --insecure` runs it: the nodes' own checks are then the
  // only guard, and this is what they must catch (with security the injector does not even join,
  // Security.IntruderNeitherReadsNorSteersASecuredRun).
  const std::string out = fresh_dir("faults-injected");
  auto insecure = scene;
  insecure.push_back("--insecure");
  auto launcher = start_run(insecure, out);
  const auto injector = start_injector(out, {"--count", "40"});
  ASSERT_TRUE(injector);
  const auto r = finish_run(*launcher, out, seconds(60));
  const auto ic = injector->wait_for(seconds(10));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(ic.has_value());
  ASSERT_EQ(*ic, 0) << "the injector did not inject everything before the run ended: "
                    << read_file(out + "/injector.log");

  const std::string dem = read_file(out + "/dem_node.log"),
                    fluid = read_file(out + "/fluid_node.log");
  // Each kind was injected ten times into each node; each refusal names its reason (the checks
  // look at a sample's content before its step, so the reason does not depend on timing).
  EXPECT_EQ(count_of(dem, "refused FluidFields: velocity has 3 values, expected 3750"), 10u) << dem;
  EXPECT_EQ(count_of(dem, "refused FluidFields: velocity[1875] is not finite (nan)"), 10u) << dem;
  EXPECT_EQ(count_of(dem, "refused FluidFields: stale step"), 10u) << dem;
  EXPECT_EQ(count_of(dem, "refused FluidFields: foreign run id 'intruder-run'"), 10u) << dem;
  EXPECT_EQ(count_of(fluid, "refused ParticleFields: porosity has 3 values, expected 1250"), 10u)
      << fluid;
  EXPECT_EQ(count_of(fluid, "refused ParticleFields: porosity[625] is not finite (nan)"), 10u)
      << fluid;
  EXPECT_EQ(count_of(fluid, "refused ParticleFields: stale step"), 10u) << fluid;
  EXPECT_EQ(count_of(fluid, "refused ParticleFields: foreign run id 'intruder-run'"), 10u) << fluid;
  EXPECT_EQ(count_of(dem, "refused FluidFields"), 40u) << dem;
  EXPECT_EQ(count_of(fluid, "refused ParticleFields"), 40u) << fluid;
  // None was used: the bead settled exactly as in the undisturbed run (the injected fluid moved
  // up at 10 m/s, which would have changed every later digit).
  EXPECT_EQ(r.summary["metrics"]["terminal_velocity"].get<double>(),
            clean.summary["metrics"]["terminal_velocity"].get<double>());
  EXPECT_EQ(r.summary["balance"]["cum_impulse_particles"],
            clean.summary["balance"]["cum_impulse_particles"]);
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
  const std::vector<std::string> scene{source("launch/scenes/settling_sphere.toml"),
                                       "--set",
                                       "scene.duration=20",
                                       "--set",
                                       "fluid.velocity=[0.0, 0.0, 0.25]",
                                       "--set",
                                       "output.record_every=0"};
  const std::string clean_dir = fresh_dir("security-clean");
  const auto clean = run(scene, clean_dir);
  ASSERT_EQ(clean.exit_code, 0) << clean.output;

  const std::string out = fresh_dir("security-intruded");
  auto launcher = start_run(scene, out);
  const auto injector = start_injector(out, {"--count", "40", "--give-up-after", "3"});
  ASSERT_TRUE(injector);
  const auto ic = injector->wait_for(seconds(20));
  const auto r = finish_run(*launcher, out, seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(ic.has_value());
  const std::string said = read_file(out + "/injector.log");
  EXPECT_EQ(*ic, 1) << said;  // it could not inject
  EXPECT_NE(said.find("intruder: matched readers 0 0, commands seen 0, scenes seen 0, fluid "
                      "fields seen 0, injected 0"),
            std::string::npos)
      << said;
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
