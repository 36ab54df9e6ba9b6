#pragma once
// dem_node binds the particle solver to the bus: one class whose constructor wires the endpoints,
// and run() the step protocol (DESIGN.md "One coupling step", explicit scheme).
#include "common/grid.hpp"
#include "common/scene.hpp"
#include "dem_node/dem_solver.hpp"
#include "msgs/bus.hpp"
#include "msgs/node_link.hpp"
#include "msgs/node_options.hpp"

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
  // The FluidFields of step `step`, checked; throws msgs::LinkError past the deadline.
  void receive_fluid(uint64_t step, std::chrono::milliseconds deadline, msgs::FluidFields& in);
  void publish_snapshot(uint64_t step, double time);

  msgs::Publisher<msgs::ParticleFields> fields_out_;
  msgs::Publisher<msgs::ParticleSnapshot> snapshot_out_;
  msgs::Subscriber<msgs::FluidFields> fluid_in_;
  msgs::ParticleSnapshot snapshot_;
};

}  // namespace coflux::dem
