#pragma once
// `coflux run`: a run as a declaration (a scene, its overrides, an output folder). Starts the
// coupler, fluid_node and dem_node as separate processes in a fresh run id (the DDS partition)
// on the loopback DDS configuration, shows progress, forwards Ctrl-C, collects the exit codes and
// writes DIR/summary.json.
#include <optional>
#include <string>
#include <vector>

namespace coflux::launch {

// A program that takes a node's place in the run (replay_node for `coflux replay`): it gets the
// same --run-id and scene arguments as the node, then `args`.
struct StandIn {
  std::string node;     // "fluid_node" or "dem_node"
  std::string program;  // in bin_dir, or a path
  std::vector<std::string> args;
  // A side of the user's own (coflux run --fluid-program): it also gets the node's checkpoint
  // arguments, as the node would.
  bool as_node = false;
};

struct RunRequest {
  std::string scene_file;  // empty: the default scene (launch/default_scene.hpp)
  std::vector<std::string> overrides;
  std::string out_dir;     // empty: runs/<scene name>-<date>-<time>
  std::string dds_config;  // empty: the loopback configuration beside the launcher
  std::string bin_dir;     // where coupler, fluid_node and dem_node are
  bool quiet = false;
  std::optional<StandIn> stand_in;
  std::vector<std::string> coupler_args;  // more arguments for the coupler (--audit-only)
  // A checkpoint folder (RUN_DIR/checkpoints/step_<K>) every process starts from; set by
  // resume_run.
  std::string resume_step_dir;
  // No DDS Security (docs/security.md): no authentication, access control or encryption. Every
  // process of the run then says so in each log line.
  bool insecure = false;
  bool require_checks = false;  // --require-checks: a failed check makes the exit code 3
  // MPI ranks of the particle side when LIGGGHTS moves the beads (mpirun -np; docs/liggghts.md).
  int dem_ranks = 1;
  int fluid_ranks = 1;  // code_Saturne's MPI ranks (fluid.engine = "code_saturne")
};

// Returns the launcher's exit code: 0 when the run finished with status ok.
int run_scene(const RunRequest& req);

// `coflux run --resume RUN_DIR`: continues the run in RUN_DIR from its latest complete checkpoint,
// with the scene stored in it, into the same folder (run.h5 is cut back to the checkpoint and
// appended to; the logs of the run that stopped are kept as *.log.before-step-<K>). `req` gives the
// DDS configuration, bin folder and quiet flag; a scene file or --set is refused.
int resume_run(const std::string& run_dir, RunRequest req);

// The Cyclone DDS configuration a run uses unless told otherwise (loopback only).
std::string default_dds_config();

}  // namespace coflux::launch
