#include "launch/replay_launcher.hpp"

#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common/scene.hpp"
#include "launch/recording.hpp"
#include "launch/run_launcher.hpp"

namespace coflux::launch {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) return json();
  try {
    return json::parse(f);
  } catch (const std::exception&) {
    return json();
  }
}

std::string default_out_dir() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
  return std::string("runs/replay-") + buf;
}

}  // namespace

// The keys a replay may change: the live side's own (and what the record keeps). The grid, the
// clock, the scheme and the recorded side's keys are what the recording was made with.
void check_live_overrides(const std::vector<std::string>& overrides, const std::string& as) {
  const std::vector<std::string> live =
      as == "fluid"
          ? std::vector<std::string>{"dem.", "drag.", "contacts.", "particles.", "output."}
          : std::vector<std::string>{"fluid.", "output."};
  for (const auto& o : overrides) {
    const std::string key = o.substr(0, o.find('='));
    bool ok = false;
    for (const auto& prefix : live) ok = ok || key.rfind(prefix, 0) == 0;
    if (key == "fluid.model" || key == "fluid.vans_model" || key.rfind("output.record", 0) == 0 ||
        key == "output.snapshot_every")
      ok = false;
    if (!ok)
      throw std::runtime_error(
          "--set " + key + ": a replay as " + as + " may change only the live " +
          (as == "fluid" ? "particle side's keys (dem., drag., contacts., particles.)"
                         : "fluid's keys (fluid., not its model)") +
          " and the outputs; the grid, the clock, the scheme and the recorded side are the "
          "recording's");
  }
}

int replay_run(const ReplayRequest& req) {
  std::string out = req.out_dir.empty() ? default_out_dir() : req.out_dir;
  std::string scene_file;
  try {
    const Recording rec(req.recording);
    // Refused here, before any process starts. In the semi_implicit scheme the two sides take
    // turns within a step (the fluid publishes u_f(t_k + dt) during step k, the DEM refreshes its
    // forces from it), and replay_node speaks only the simultaneous exchange of explicit and
    // one_way; the record also ends without the u_f(t_n) the last step's DEM took.
    if (rec.scheme() == "semi_implicit")
      throw std::runtime_error(
          req.recording +
          ": a semi_implicit recording cannot be replayed (replay stands in for a side of the "
          "explicit and one_way schemes only: in semi_implicit the sides take turns within a "
          "step, and the record lacks the last step's u_f(t_n)); record the run with "
          "coupling.scheme = \"explicit\" or \"one_way\" to replay it");
    fs::create_directories(out);
    if (fs::exists(fs::path(out) / "run.h5") &&
        fs::equivalent(fs::path(out) / "run.h5", req.recording))
      throw std::runtime_error(
          "--out " + out + " holds the recording itself; the replay's record would overwrite it");
    // The recorded scene, as the coupler resolved it: every process of the replay reads this file.
    scene_file = (fs::path(out) / "scene.toml").string();
    std::ofstream(scene_file) << rec.scene_text();
    const auto sc = scene::Scene::load_file(scene_file);
    if (sc.hash() != rec.scene_hash())
      throw std::runtime_error(req.recording +
                               ": the recorded scene does not reproduce its recorded hash");
    check_live_overrides(req.overrides, req.as);
    scene::Scene::load_file(scene_file,
                            req.overrides);  // every key checked before a process starts
  } catch (const std::exception& e) {
    std::cerr << "coflux replay: " << e.what() << "\n";
    return 2;
  }

  const std::string verdict_file = (fs::path(out) / "replay.json").string();
  fs::remove(verdict_file);
  RunRequest run;
  run.scene_file = scene_file;
  run.out_dir = out;
  run.dds_config = req.dds_config;
  run.bin_dir = req.bin_dir;
  run.quiet = req.quiet;
  // The live side's overrides go to every process, so that their scenes agree; replay_node checks
  // that its side is the recording's all the same.
  run.overrides = req.overrides;
  if (!req.overrides.empty()) run.coupler_args.push_back("--audit-only");
  run.stand_in = StandIn{req.as == "fluid" ? "fluid_node" : "dem_node",
                         "replay_node",
                         {"--recording", fs::absolute(req.recording).string(), "--as", req.as,
                          "--verdict", fs::absolute(verdict_file).string()}};
  const int rc = run_scene(run);

  json summary = read_json(out + "/summary.json");
  const json verdict = read_json(verdict_file);
  summary["replay"] = verdict;
  const bool identical = verdict.is_object() && verdict.value("identical", false);
  std::ofstream(out + "/summary.json") << summary.dump(2) << "\n";
  if (rc != 0) return rc;
  if (!verdict.is_object()) {
    std::cerr << "coflux replay: replay_node wrote no verdict; see " << out << "/replay_node.log\n";
    return 1;
  }
  const std::string live = req.as == "fluid" ? "dem_node" : "fluid_node";
  if (identical) {
    if (!req.quiet)
      std::cerr << "coflux replay: " << live << " reproduced the recording bit for bit over "
                << verdict.value("steps_compared", 0) << " steps\n";
    return 0;
  }
  const json& d = verdict["first_difference"];
  std::cerr << "coflux replay: live " << live << " differs from the recording: first at step "
            << d.value("step", 0) << ", field " << d.value("field", std::string()) << "["
            << d.value("index", 0) << "]: live " << d.value("live", std::string()) << ", recorded "
            << d.value("recorded", std::string()) << "\n";
  return req.verify ? 3 : 0;
}

}  // namespace coflux::launch
