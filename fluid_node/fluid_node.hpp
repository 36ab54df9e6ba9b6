#pragma once
// fluid_node binds a fluid model to the bus: one class whose constructor wires the endpoints, and
// run() the step protocol of the scene's coupling.scheme (docs/protocol.md "One coupling step").
#include <memory>

#include "common/grid.hpp"
#include "common/scene.hpp"
#include "fluid_node/fluid_model.hpp"
#include "fluid_node/pressure_drop_probe.hpp"
#include "msgs/bus.hpp"
#include "msgs/node_link.hpp"
#include "msgs/node_options.hpp"
#include "msgs/record_copy.hpp"

namespace coflux::fluid {

class FluidNode {
 public:
  FluidNode(msgs::Bus& bus, const scene::Scene& scene, msgs::CheckpointOptions checkpoints = {});
  // Runs until the coupler says stop; throws msgs::LinkError or std::exception on failure.
  void run();
  msgs::NodeLink& link() { return link_; }

 private:
  const scene::Scene& scene_;
  Grid grid_;
  std::unique_ptr<FluidModel> model_;
  msgs::NodeLink link_;
  msgs::CheckpointOptions checkpoints_;
  msgs::Publisher<msgs::FluidFields> fields_out_;
  // The coupler's copy of the recorded steps' fields; absent when the scene records nothing.
  std::unique_ptr<msgs::RecordCopy<msgs::FluidFields>> record_out_;
  msgs::Subscriber<msgs::ParticleFields> particles_in_;
  // The DEM's FieldRequest: the cells its next exchange reads, the only ones FluidFields then
  // carries to it (the coupler's record copy carries every cell).
  msgs::Subscriber<msgs::FieldRequest> requests_in_;
  msgs::CellRange requested_cells(uint64_t step);
  PressureDropProbe pressure_drop_;
};

}  // namespace coflux::fluid
