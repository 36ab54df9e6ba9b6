// liggghts_node: the particle side of a coflux run with LIGGGHTS moving the beads
// (dem.engine = "liggghts", docs/liggghts.md). Started by `coflux run`, or by hand on any host:
//   liggghts_node --run-id RUN --scene SCENE.toml [--set key=value]...
//   mpirun -np 2 liggghts_node --run-id RUN --scene SCENE.toml
// Rank 0 is the side on the bus (participant/side_main.hpp); it hands the scene and the
// checkpoint folders to the other ranks, which join LIGGGHTS's decomposition and the coupling's
// reductions without touching the bus.
#include <mpi.h>
#include <spdlog/spdlog.h>

#include <cstring>
#include <exception>

#include "dem_node/solver/drag_law.hpp"
#include "dem_node/solver/effect.hpp"
#include "dem_node/solver/porosity_model.hpp"
#include "dem_node/solver/scene_check.hpp"
#include "liggghts_node/node/liggghts_node.hpp"
#include "liggghts_node/solver/liggghts_engine.hpp"
#include "liggghts_node/solver/liggghts_input.hpp"
#include "participant/side_main.hpp"

namespace {

using coflux::liggghts::LiggghtsOptions;

// What rank 0 hands the others before the run: empty scene text when there is no run.
struct Launch {
  std::string scene_text, scene_name, checkpoint_dir, resume, log_file, work_dir;
};

void broadcast(std::string& s, MPI_Comm comm) {
  unsigned long long n = s.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  s.resize(n);
  if (n) MPI_Bcast(s.data(), int(n), MPI_CHAR, 0, comm);
}

void broadcast(Launch& l, MPI_Comm comm) {
  for (auto* s :
       {&l.scene_text, &l.scene_name, &l.checkpoint_dir, &l.resume, &l.log_file, &l.work_dir})
    broadcast(*s, comm);
}

bool g_launched = false;  // rank 0 has handed the run to the others

int leader_main(int argc, char** argv) {
  LiggghtsOptions lo;
  return coflux::participant::side_main(
      argc, argv, "liggghts_node",
      "coflux liggghts_node: LIGGGHTS moves the particles, in lockstep with the coupler",
      coflux::msgs::Role::dem,
      [&](auto& bus, const coflux::scene::Scene& scene, const auto& checkpoints) {
        Launch l{scene.canonical_text(), scene.source_name(), checkpoints.dir,
                 checkpoints.resume,     lo.log_file,         lo.work_dir};
        broadcast(l, MPI_COMM_WORLD);
        g_launched = true;
        coflux::liggghts::LiggghtsNode node(MPI_COMM_WORLD, &bus, scene, checkpoints, lo);
        node.run();
      },
      [](const coflux::scene::Scene& scene) {
        coflux::dem::check_scene_names(scene);
        coflux::liggghts::check_liggghts_scene(scene);
        return coflux::dem::metric_names();
      },
      [] {
        using namespace coflux::dem;
        return std::map<std::string, std::vector<std::string>>{
            {"dem.effects", EffectRegistry::instance().names()},
            {"drag.law", DragLawRegistry::instance().names()},
            {"contacts.model", {"hertz_mindlin", "none"}},
            {"dem.porosity_model", PorosityModelRegistry::instance().names()}};
      },
      [&](CLI::App& app) {
        app.add_option("--liggghts-log", lo.log_file,
                       "LIGGGHTS's own log and screen output (its error messages are there)")
            ->capture_default_str();
        app.add_option("--liggghts-work-dir", lo.work_dir,
                       "where the beads' LIGGGHTS data file is written (default: a fresh folder "
                       "under /tmp, removed at the end)");
      });
}

int follower_main() {
  Launch l;
  broadcast(l, MPI_COMM_WORLD);
  if (l.scene_text.empty()) return 0;  // rank 0 ran no co-simulation
  try {
    const auto scene = coflux::scene::Scene::load_text(l.scene_text, l.scene_name, {});
    coflux::runtime::CheckpointOptions ck{l.checkpoint_dir, l.resume};
    coflux::liggghts::LiggghtsNode node(MPI_COMM_WORLD, nullptr, scene, ck,
                                        LiggghtsOptions{l.log_file, l.work_dir});
    node.run();
  } catch (const std::exception& e) {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    spdlog::error("liggghts_node rank {}: {}", rank, e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int rc = 0;
  if (rank == 0) {
    rc = leader_main(argc, argv);
    if (!g_launched) {  // the others wait for a run that will not come
      Launch none;
      broadcast(none, MPI_COMM_WORLD);
    }
  } else {
    rc = follower_main();
  }
  coflux::liggghts::disarm_log_tail();
  // A rank that failed mid-run leaves the others in a collective call: only an abort ends them.
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (rc != 0 && ranks > 1 && (rank != 0 || g_launched)) MPI_Abort(MPI_COMM_WORLD, rc);
  MPI_Finalize();
  return rc;
}
