#pragma once
// fluid_node binds a fluid model to the bus through the participant library: one class whose
// constructor builds the model, and run() the fluid's side of each coupling step
// (docs/protocol.md "One coupling step").
#include <memory>

#include "common/grid.hpp"
#include "common/scene.hpp"
#include "fluid_node/solver/fluid_model.hpp"
#include "fluid_node/solver/pressure_drop_probe.hpp"
#include "msgs/bus.hpp"
#include "participant/participant.hpp"
#include "runtime/node_options.hpp"

namespace coflux::fluid {

class FluidNode {
 public:
  FluidNode(msgs::Bus& bus, const scene::Scene& scene, runtime::CheckpointOptions checkpoints = {});
  // Runs until the coupler says stop; throws runtime::LinkError or std::exception on failure.
  void run();

 private:
  const scene::Scene& scene_;
  Grid grid_;
  std::unique_ptr<FluidModel> model_;
  runtime::CheckpointOptions checkpoints_;
  participant::Participant<msgs::Role::fluid> participant_;
  PressureDropProbe pressure_drop_;
};

}  // namespace coflux::fluid
