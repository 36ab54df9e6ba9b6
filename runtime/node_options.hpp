#pragma once
// Command-line options every process of a run shares (coupler, fluid_node, dem_node, replay), so
// that a user who starts the nodes by hand, on different hosts, passes the same few flags.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "common/scene.hpp"
#include "msgs/bus.hpp"

namespace coflux::runtime {

using namespace coflux::msgs;  // the runtime speaks the wire's types

struct NodeOptions {
  std::string run_id;
  std::string scene_file;  // required unless scene_from_bus
  std::vector<std::string> overrides;
  bool scene_from_bus = false;
  std::string log_level = "info";
  double bus_timeout_s = 30.0;
};

void add_node_options(CLI::App& app, NodeOptions& o, bool allow_scene_from_bus);

// Checkpoints and resume (docs/running.md "Checkpoints and resume"): where this process writes its
// checkpoint files when the coupler asks (output.checkpoint_every), and the checkpoint folder
// (RUN_DIR/checkpoints/step_<K>) it starts from instead of the scene's initial state.
struct CheckpointOptions {
  std::string dir;
  std::string resume;
  // Throws when the scene asks for checkpoints and no folder was given, so the process fails at
  // start rather than at its first checkpoint.
  void check(const scene::Scene& s, const char* process) const;
};
void add_checkpoint_options(CLI::App& app, CheckpointOptions& o);

// Whether the coupler asks for a checkpoint before `step` (output.checkpoint_every = `every`) in a
// run that started at `first_step`; the nodes ask it too, to keep a checkpoint's state from work
// done ahead of the step.
inline bool checkpoint_due(uint64_t step, uint64_t first_step, uint64_t every) {
  return every > 0 && step > first_step && step % every == 0;
}

// The run's number of coupling steps, scene.duration / coupling.interval rounded: the coupler
// releases steps 0 .. n - 1, and no node works ahead past them.
uint64_t coupling_steps(const scene::Scene& s);

// Large field samples: keep glibc from handing out fresh pages for every DDS buffer and from
// returning them between steps (docs/protocol.md: first-touch page faults dominated 32 MiB round
// trips). Call before the first Bus.
void tune_allocator_for_large_samples();

// Whether the Cyclone DDS configuration (CYCLONEDDS_URI: files or inline XML, comma-separated)
// turns DDS Security on.
bool dds_config_is_secured();

// Sets spdlog's level and a pattern that names the process, and marks every line [UNSECURED] on a
// bus without DDS Security.
void setup_logging(const std::string& process, const std::string& level);

// The scene from --scene/--set; throws naming what to give when there is none.
scene::Scene load_given_scene(const NodeOptions& o);
// The scene from --scene/--set, or from the coupler's Scene topic with --scene-from-bus.
scene::Scene obtain_scene(Bus& bus, const NodeOptions& o);

}  // namespace coflux::runtime

#include <functional>

namespace coflux::runtime {

// The body of a node's main: joins the bus, obtains the scene, runs `body`; on any failure logs
// it, tells the coupler through a NodeStatus in state error (so the run ends naming this node and
// the reason) and returns a non-zero exit code (2 for a bad scene, 1 otherwise).
int run_node(const NodeOptions& o, Role role,
             const std::function<void(Bus&, const scene::Scene&)>& body);

}  // namespace coflux::runtime
