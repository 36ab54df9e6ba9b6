#pragma once
// dem_node binds the particle solver to the bus through the participant library: one class whose
// constructor builds the solver, and run() the particle side of each coupling step
// (docs/protocol.md "One coupling step").
#include "common/exchanged_fields.hpp"
#include "common/grid.hpp"
#include "common/scene.hpp"
#include "dem_node/node/snapshot_worker.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "msgs/bus.hpp"
#include "participant/participant.hpp"
#include "runtime/node_options.hpp"

namespace coflux::dem {

class DemNode {
 public:
  DemNode(msgs::Bus& bus, const scene::Scene& scene, runtime::CheckpointOptions checkpoints = {});
  void run();

 private:
  const scene::Scene& scene_;
  Grid grid_;
  DemSolver solver_;
  runtime::CheckpointOptions checkpoints_;
  participant::Participant<msgs::Role::dem> participant_;
  // The FluidFields of step `step`, checked; throws runtime::LinkError past the deadline, and
  // returns false on a stop when `stop_ends` (the run ended before that step).
  bool receive_fluid(uint64_t step, msgs::FluidFields& in, bool stop_ends = false);
  // The exchange of step `step`: the fluid forces at the particles from `in`, and the
  // ParticleFields (and snapshot, when recorded) out.
  void exchange(uint64_t step, double time, const msgs::FluidFields& in);
  // Fills snapshot_ with the particles as they are (not sent yet), or only its header when
  // snapshots_ has begun its arrays.
  void take_snapshot(uint64_t step, double time);
  // Hands the coupler's copies of the last exchange (ParticleFields and snapshot) to their
  // sender thread. Called once the DEM's step and the next exchange's preparation are done, when
  // the DEM waits for the fluid: sent right after the exchange, their 1.3 MB would cross the
  // loopback while the fluid receives its ParticleFields and starts its step.
  void post_record_copies();

  // Where the node's wall time goes (its report's "timing"), for the coupling-overhead bench.
  struct Timing {
    double solver_s = 0, couple_s = 0, advance_s = 0, prepare_s = 0, publish_s = 0, wait_s = 0;
    // Parts of publish_s (handing ParticleFields to their sender, taking the snapshot, handing
    // off the record copies) and of wait_s (for the coupler's command).
    double fields_write_s = 0, snapshot_s = 0, command_wait_s = 0, copies_s = 0;
  } timing_;
  bool copies_due_ = false;  // the last exchange's record copies are still to be posted
  uint64_t copies_step_ = 0;
  double copies_time_ = 0.0;
  msgs::ParticleFields out_;
  msgs::ParticleSnapshot snapshot_;
  std::unique_ptr<SnapshotWorker> snapshots_;  // after snapshot_, which it fills; when recording
  // The cells the next exchange reads from the fluid, asked for once the particles have moved
  // (explicit and one_way; semi_implicit reads u_f(t_k + dt) at two positions of the particles).
  // A request that comes too late costs nothing: the fluid then sends every cell.
  void request_fluid_cells(uint64_t step);
};

}  // namespace coflux::dem
