#include "runtime/node_options.hpp"

#include <malloc.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "common/run_bounds.hpp"

namespace coflux::runtime {

void add_node_options(CLI::App& app, NodeOptions& o, bool allow_scene_from_bus) {
  if (const char* env = std::getenv("COFLUX_RUN_ID")) o.run_id = env;
  app.add_option("--run-id", o.run_id,
                 "Run id shared by every process of one run; it is also the DDS partition "
                 "(default: $COFLUX_RUN_ID)")
      ->required(o.run_id.empty());
  app.add_option("--scene", o.scene_file,
                 "Scene file (TOML); required unless the scene comes from the bus");
  app.add_option("--set", o.overrides,
                 "Override a scene key: --set particles.diameter=3e-3 (repeatable)")
      ->take_all();
  if (allow_scene_from_bus)
    app.add_flag("--scene-from-bus", o.scene_from_bus,
                 "Take the scene the coupler publishes instead of reading a file");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_option("--bus-timeout", o.bus_timeout_s, "Seconds to wait for the scene from the bus")
      ->check(CLI::PositiveNumber);
}

void add_checkpoint_options(CLI::App& app, CheckpointOptions& o) {
  app.add_option("--checkpoint-dir", o.dir,
                 "Folder for checkpoints (DIR/step_<K>/<side>.h5) when the scene asks for them "
                 "(output.checkpoint_every)");
  app.add_option("--resume", o.resume,
                 "Continue from this checkpoint folder (RUN_DIR/checkpoints/step_<K>) instead of "
                 "the scene's initial state")
      ->check(CLI::ExistingDirectory);
}

void CheckpointOptions::check(const scene::Scene& s, const char* process) const {
  if (s.get_int("output.checkpoint_every") > 0 && dir.empty())
    throw std::runtime_error(std::string(process) + ": output.checkpoint_every = " +
                             std::to_string(s.get_int("output.checkpoint_every")) +
                             " asks for checkpoints but no --checkpoint-dir was given");
}

void tune_allocator_for_large_samples() {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_ARENA_MAX, 1);
}

bool dds_config_is_secured() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (!uri) return false;
  std::istringstream parts(uri);
  for (std::string part; std::getline(parts, part, ',');) {
    part.erase(0, part.find_first_not_of(" \t\n"));
    std::string text = part;
    if (part.rfind("file://", 0) == 0) {
      std::ifstream f(part.substr(7));
      std::stringstream s;
      s << f.rdbuf();
      text = s.str();
    }
    if (text.find("<Security>") != std::string::npos) return true;
  }
  return false;
}

void setup_logging(const std::string& process, const std::string& level) {
  // Logs go to stderr: stdout is kept for machine-readable output (the coupler's progress).
  spdlog::set_default_logger(spdlog::stderr_color_mt(process));
  // A process on a bus without DDS Security says so in every line (docs/security.md).
  const bool secured = dds_config_is_secured();
  spdlog::set_pattern("[%H:%M:%S.%e] [" + process + "] " + (secured ? "" : "[UNSECURED] ") +
                      "[%^%l%$] %v");
  spdlog::set_level(spdlog::level::from_str(level));
  if (!secured)
    spdlog::warn(
        "the bus has no DDS Security (CYCLONEDDS_URI names no <Security>): any process that can "
        "reach it can read and steer this run");
}

scene::Scene load_given_scene(const NodeOptions& o) {
  if (o.scene_file.empty())
    throw std::runtime_error(
        "no scene: give --scene FILE (a node may take the coupler's with --scene-from-bus; "
        "`coflux run` gives every process its scene)");
  return scene::Scene::load_file(o.scene_file, o.overrides);
}

scene::Scene obtain_scene(Bus& bus, const NodeOptions& o) {
  if (!o.scene_from_bus) return load_given_scene(o);
  Subscriber<Scene> sub(bus);
  std::optional<Scene> got;
  wait_until(bus, std::chrono::milliseconds(int64_t(o.bus_timeout_s * 1000)), [&] {
    for (auto& s : sub.take())
      if (s.valid && s.data.run_id == bus.run_id()) got = std::move(s.data);
    return got.has_value();
  });
  if (!got) throw BusError("no scene on the bus within " + std::to_string(o.bus_timeout_s) + " s");
  // The scene only the coupler writes: from two participants, one is not the run's, and which
  // is cannot be told (docs/protocol.md "Who may write").
  if (const auto writers = sub.writer_participants(); writers.size() > 1)
    throw BusError(std::to_string(writers.size()) +
                   " participants write a Scene in this run's partition, where only its coupler "
                   "does: another process has joined the run's bus; refusing to take it");
  auto sc = scene::Scene::load_text(got->text, got->source + " (from the bus)", o.overrides);
  if (o.overrides.empty() && sc.hash() != got->hash)
    throw BusError("the scene from the bus does not match its hash");
  return sc;
}

}  // namespace coflux::runtime

namespace coflux::runtime {

int run_node(const NodeOptions& o, Role role,
             const std::function<void(Bus&, const scene::Scene&)>& body) {
  std::unique_ptr<Bus> bus;
  int code = 1;
  std::string message;
  tune_allocator_for_large_samples();
  try {
    bus = std::make_unique<Bus>(o.run_id);
    const scene::Scene s = obtain_scene(*bus, o);
    spdlog::info("run {} scene '{}' (hash {:016x})", o.run_id, s.source_name(), s.hash());
    body(*bus, s);
    return 0;
  } catch (const scene::SceneError& e) {
    code = 2;
    message = e.what();
  } catch (const std::exception& e) {
    message = e.what();
  }
  spdlog::error("{}", message);
  if (bus) {
    try {
      Publisher<NodeStatus> status(*bus);
      wait_until(*bus, std::chrono::milliseconds(1000),
                 [&] { return status.matched_readers() > 0; });
      NodeStatus st;
      st.run_id = bus->run_id();
      st.role = role;
      st.state = NodeState::error;
      st.message = message;
      status.write(st);
      // Give the reliable protocol a moment to deliver before the participant goes away.
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    } catch (const std::exception& e) {
      spdlog::error("could not report the error on the bus: {}", e.what());
    }
  }
  return code;
}

uint64_t coupling_steps(const scene::Scene& s) { return bounded_coupling_steps(s); }

}  // namespace coflux::runtime
