// coupling_overhead: the share of a coupled run's wall time spent outside the two solvers (the
// exchange over DDS, waiting, recording, checkpoints), for the 20,000-bead, 8,000-cell two-way run
// (bench/scenes/two_way_20k.toml); its target and the figures measured are in
// bench-results/coupling_overhead.txt.
//
// It runs `coflux run` (the real launcher, three processes on loopback DDS) and reads the split the
// coupler writes into summary.json["timing"]: per step, the wall time from releasing the step to
// having recorded it, less the solvers' time on that step's critical path. When the two advance at
// once (explicit, one_way) that path is the DEM's exchange (the fluid forces: the fluid's step
// needs them first) and then the longer of the fluid's step and the rest of the DEM's; in the
// semi_implicit scheme, where they take turns, it is their sum. The nodes time their solvers
// themselves (NodeStatus.solver_s and exchange_solver_s), so the figure needs no guess about what a
// solver costs. A 2-core machine under three processes is noisy: the run is repeated (--repeat,
// default 3) and the median share is the figure.
//
//   build/bin/coupling_overhead [--scene FILE] [--set key=value]... [--out DIR] [--repeat N]
//                               [--insecure]
// (the launcher it runs puts every process on launch/cyclonedds-loopback.xml)
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "runtime/child_process.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"Coupling overhead of a coflux run: the share of wall time outside the solvers"};
  std::string scene = std::string(COFLUX_SOURCE_DIR) + "/bench/scenes/two_way_20k.toml";
  std::vector<std::string> sets;
  std::string out = (fs::temp_directory_path() / "coflux-coupling-overhead").string();
  double target = 0.05;
  int repeat = 3;
  app.add_option("--scene", scene, "Scene to run")->check(CLI::ExistingFile);
  app.add_option("--set", sets, "Scene overrides, as for coflux run")->take_all();
  app.add_option("--out", out, "Run folder (replaced)");
  app.add_option("--target", target, "Share to compare against");
  app.add_option("--repeat", repeat, "Runs; the median share is reported")
      ->check(CLI::Range(1, 99));
  bool insecure = false;
  app.add_flag("--insecure", insecure,
               "Run without DDS Security (coflux run --insecure), to measure what it costs");
  CLI11_PARSE(app, argc, argv);

  const std::string bin = fs::read_symlink("/proc/self/exe").parent_path().string();
  std::vector<double> shares;
  for (int r = 0; r < repeat; ++r) {
    fs::remove_all(out);
    fs::create_directories(out);
    std::vector<std::string> args{bin + "/coflux", "run", scene, "--out", out, "--quiet"};
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    if (insecure) args.push_back("--insecure");
    coflux::runtime::SpawnOptions o;
    o.stdout_file = out + "/launcher.out";
    o.stderr_file = "=stdout";
    coflux::runtime::ChildProcess run(args, o);
    const auto rc = run.wait_for(std::chrono::hours(2));
    std::ifstream f(out + "/summary.json");
    const auto s = nlohmann::json::parse(f, nullptr, false);
    if (!rc || *rc != 0 || s.is_discarded() || s.value("status", "") != "ok") {
      std::fprintf(stderr, "coupling_overhead: the run failed (%s); see %s\n",
                   s.is_discarded() ? "no summary" : s.value("error", std::string()).c_str(),
                   out.c_str());
      return 1;
    }
    const auto& t = s["timing"];
    const double loop = t["loop_s"], overhead = t["overhead_s"], share = t["overhead_share"];
    const double fluid = s["solver_s"].value("fluid", 0.0), dem = s["solver_s"].value("dem", 0.0);
    if (r == 0) {
      std::printf(
          "scene %s (%s), scheme %s, %llu steps, record every %s, OMP_NUM_THREADS %s\n",
          s.value("scene", std::string()).c_str(), scene.c_str(),
          s.value("scheme", std::string()).c_str(),
          static_cast<unsigned long long>(s.value("steps", uint64_t(0))),
          s.contains("record") ? s["record"]["every"].dump().c_str() : "(none)",
          std::getenv("OMP_NUM_THREADS") ? std::getenv("OMP_NUM_THREADS") : "(launcher: cores/2)");
      std::printf("  %s particles\n",
                  s["counters"]["dem"].value("particles", nlohmann::json(0)).dump().c_str());
    }
    auto phase = [&](const char* side, const char* what) {
      return t.contains(side) ? t[side].value(what, 0.0) : 0.0;
    };
    std::printf("run %d\n", r + 1);
    std::printf("  coupled loop        %8.3f s\n", loop);
    std::printf(
        "  solver fluid        %8.3f s   dem %8.3f s (of which exchange %.3f s)   "
        "critical path %8.3f s\n",
        fluid, dem, phase("dem", "couple_s"), double(t["solver_critical_s"]));
    std::printf(
        "  node waits          fluid %6.3f s   dem %6.3f s;  publishing fluid %6.3f s   "
        "dem %6.3f s\n",
        phase("fluid", "wait_s"), phase("dem", "wait_s"), phase("fluid", "publish_s"),
        phase("dem", "publish_s"));
    // The DEM's share of the two: its path is the longer one in this bench.
    std::printf(
        "  dem's path          handing off its fields %6.3f s, snapshot %6.3f s, record copies "
        "%6.3f s; waiting for the command %6.3f s, for the fluid's fields %6.3f s\n",
        phase("dem", "fields_write_s"), phase("dem", "snapshot_s"), phase("dem", "copies_s"),
        phase("dem", "command_wait_s"), phase("dem", "wait_s") - phase("dem", "command_wait_s"));
    // FieldRequest: the fluid's fields carried only the cells the DEM's exchange reads when its
    // request was there in time.
    std::printf("  fluid fields sent   %.0f of %llu steps as the %.0f cells the DEM asked for\n",
                phase("fluid", "requested_sends"),
                static_cast<unsigned long long>(s.value("steps", uint64_t(0))),
                phase("fluid", "mean_cells_requested"));
    // The record is written on a thread of its own: "waiting for the record" is what it cost the
    // loop, the thread's busy time what it cost the machine.
    const double record_busy = s.contains("record") ? s["record"].value("thread_busy_s", 0.0) : 0.0;
    std::printf(
        "  coupler waits       %8.3f s   for the record %6.3f s (of which its tail after the last "
        "step %.3f s; its thread busy %.3f s)   checkpoints %6.3f s\n",
        double(t["wait_s"]), double(t["record_s"]), t.value("record_drain_s", 0.0), record_busy,
        double(t["checkpoint_s"]));
    std::printf("  outside the solvers %8.3f s = %.2f %% of the loop\n", overhead, 100 * share);
    shares.push_back(share);
  }
  std::sort(shares.begin(), shares.end());
  const double median = shares[shares.size() / 2];
  std::printf("median share outside the solvers over %d runs: %.2f %% (target < %.1f %%: %s)\n",
              repeat, 100 * median, 100 * target, median < target ? "met" : "NOT met");
  return 0;
}
