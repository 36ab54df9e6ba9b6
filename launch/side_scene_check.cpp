#include "launch/side_scene_check.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "runtime/child_process.hpp"

namespace coflux::launch {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

// A side's --check-scene, started at once so the sides check side by side.
struct SideCheck {
  std::string node;
  std::unique_ptr<runtime::ChildProcess> process;
  std::string output;  // everything it wrote, stdout and stderr
};

std::vector<std::string> metrics_of(SideCheck& c) {
  // Up to 30 s: loading a scene with a bed file of its own may read a large file.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::string last;
  while (std::chrono::steady_clock::now() < deadline) {
    auto line = c.process->read_line(milliseconds(200));
    if (line) {
      c.output += *line + "\n";
      last = *line;
    } else if (!c.process->running()) {
      break;
    }
  }
  const auto code = c.process->wait_for(milliseconds(2000));
  if (!code) throw std::runtime_error(c.node + " --check-scene did not answer within 30 s");
  std::string reason = c.output;
  while (!reason.empty() && reason.back() == '\n') reason.pop_back();
  if (*code != 0)
    throw std::runtime_error(reason.empty() ? c.node + " --check-scene failed with code " +
                                                  std::to_string(*code)
                                            : reason);
  try {
    return nlohmann::json::parse(last).at("metrics").get<std::vector<std::string>>();
  } catch (const std::exception&) {
    throw std::runtime_error(c.node + " --check-scene answered '" + last +
                             "' where its metrics were expected");
  }
}

}  // namespace

void check_scene_with_sides(const RunRequest& req, const scene::Scene& s) {
  std::vector<std::string> scene_args{"--check-scene"};
  if (!req.scene_file.empty())
    scene_args.insert(scene_args.end(), {"--scene", fs::absolute(req.scene_file).string()});
  for (const auto& o : req.overrides) scene_args.insert(scene_args.end(), {"--set", o});
  runtime::SpawnOptions opt;
  opt.capture_stdout = true;
  opt.stderr_file = "=stdout";
  std::vector<SideCheck> checks;
  for (const char* node : {"fluid_node", "dem_node"}) {
    if (req.stand_in && req.stand_in->node == node) continue;
    const std::string program =
        std::string(node) == "dem_node" ? particle_program(s) : fluid_program(s);
    std::vector<std::string> argv{(fs::path(req.bin_dir) / program).string()};
    argv.insert(argv.end(), scene_args.begin(), scene_args.end());
    checks.push_back({node, std::make_unique<runtime::ChildProcess>(argv, opt), ""});
  }
  std::vector<std::string> known;
  for (auto& c : checks)
    for (auto& m : metrics_of(c)) known.push_back(std::move(m));
  if (req.stand_in) return;
  for (const auto& m : s.get_strings("output.metrics"))
    if (std::find(known.begin(), known.end(), m) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      s.fail("output.metrics", "unknown metric '" + m + "' (known: " + list + ")");
    }
}

std::map<std::string, std::string> registered_styles(const std::string& bin_dir) {
  std::map<std::string, std::string> out;
  runtime::SpawnOptions opt;
  opt.capture_stdout = true;
  for (const char* node : {"fluid_node", "dem_node"}) {
    try {
      runtime::ChildProcess p({(fs::path(bin_dir) / node).string(), "--list-styles"}, opt);
      const auto line = p.read_line(std::chrono::seconds(10));
      p.wait_for(std::chrono::seconds(2));
      if (!line) continue;
      const auto listed = nlohmann::json::parse(*line);
      for (const auto& [key, names] : listed.items()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n.get<std::string>();
        out[key] = std::string("registered in ") + node + ": " + list;
      }
    } catch (const std::exception&) {
      // scene-keys still lists the keys
    }
  }
  return out;
}

std::string fluid_program(const scene::Scene& s) {
  return s.get_string("fluid.engine") == "code_saturne" ? "saturne_node" : "fluid_node";
}

std::string particle_program(const scene::Scene& s) {
  return s.get_string("dem.engine") == "liggghts" ? "liggghts_node" : "dem_node";
}

}  // namespace coflux::launch
