#pragma once
// dem_node binds the particle solver to the bus: one class whose constructor wires the endpoints,
// and run() the step protocol (docs/protocol.md "One coupling step").
#include "common/exchanged_fields.hpp"
#include "common/grid.hpp"
#include "common/scene.hpp"
#include "dem_node/dem_solver.hpp"
#include "dem_node/particle_record_copy.hpp"
#include "dem_node/snapshot_worker.hpp"
#include "msgs/bus.hpp"
#include "msgs/node_link.hpp"
#include "msgs/node_options.hpp"
#include "msgs/threaded_publisher.hpp"

namespace coflux::dem {

class DemNode {
 public:
  DemNode(msgs::Bus& bus, const scene::Scene& scene, msgs::CheckpointOptions checkpoints = {});
  void run();

 private:
  const scene::Scene& scene_;
  Grid grid_;
  DemSolver solver_;
  msgs::NodeLink link_;
  msgs::CheckpointOptions checkpoints_;
  // The FluidFields of step `step`, checked; throws msgs::LinkError past the deadline, and returns
  // false on a stop when `stop_ends` (the run ended before that step).
  bool receive_fluid(uint64_t step, std::chrono::milliseconds deadline, msgs::FluidFields& in,
                     bool stop_ends = false);
  // The exchange of step `step`: the fluid forces at the particles from `in`, and the
  // ParticleFields (and snapshot, when recorded) out.
  void exchange(uint64_t step, double time, const msgs::FluidFields& in);
  // Fills snapshot_ with the particles as they are (not sent yet), or only its header when
  // snapshots_ has begun its arrays.
  void take_snapshot(uint64_t step, double time);
  // Hands the coupler's copies of the last exchange (ParticleFields and snapshot) to their
  // sender thread. Called once the DEM's step and the next exchange's preparation are done, when
  // the DEM waits for the fluid: sent right after the exchange, their 1.3 MB crossed the
  // loopback while the fluid was receiving its ParticleFields and starting its step
  // (bench/coupling_overhead, recorded every step: 5.2% against 6.5% outside the solvers, median
  // of three runs taken in turn).
  void post_record_copies();

  // Where the node's wall time goes (its report's "timing"), for the coupling-overhead bench.
  struct Timing {
    double solver_s = 0, couple_s = 0, advance_s = 0, prepare_s = 0, publish_s = 0, wait_s = 0;
    // Parts of publish_s (handing ParticleFields to their sender, taking the snapshot, handing
    // off the record copies) and of wait_s (for the coupler's command).
    double fields_write_s = 0, snapshot_s = 0, command_wait_s = 0, copies_s = 0;
  } timing_;
  uint64_t record_every_ = 0;
  bool recorded(uint64_t step) const { return record_every_ > 0 && step % record_every_ == 0; }
  bool copies_due_ = false;    // the last exchange's record copies are still to be posted
  ExchangedFields exchanged_;  // which optional arrays FluidFields and ParticleFields carry
  msgs::ParticleFields out_;

  // Its write (serialization and the loopback sends, ~0.25 ms a step for the 20,000-bead bench)
  // overlaps the DEM's next step: the fluid, which waits for it, has the other core then.
  msgs::ThreadedPublisher<msgs::ParticleFields> fields_out_;
  // The coupler's copies of the recorded steps (fields and particle snapshot); absent when the
  // scene records nothing.
  std::unique_ptr<ParticleRecordCopy> record_out_;
  // Taken as they arrive, during the DEM's advance: copying 384 KB a step out of DDS (the bench)
  // then lies off its path.
  msgs::Subscriber<msgs::FluidFields> fluid_in_;
  msgs::ParticleSnapshot snapshot_;
  std::unique_ptr<SnapshotWorker> snapshots_;  // after snapshot_, which it fills; when recording
  // The cells the next exchange reads from the fluid, asked for once the particles have moved
  // (explicit and one_way; semi_implicit reads u_f(t_k + dt) at two positions of the particles).
  // A request that comes too late costs nothing: the fluid then sends every cell.
  // Sent off the DEM's CPU too: a send wakes its receiver from the sender's CPU.
  msgs::ThreadedPublisher<msgs::FieldRequest> request_out_;
  msgs::FieldRequest request_;
  void request_fluid_cells(uint64_t step);
  msgs::CellRange needed(uint64_t step) const {
    return request_.header.step == step ? request_.cells : msgs::CellRange{};
  }
};

}  // namespace coflux::dem
