#pragma once
// The fluid side with code_Saturne solving the fluid (fluid.engine = "code_saturne",
// docs/saturne.md): writes the scene's case, has code_saturne compile and start it on the asked
// ranks, and relays each coupling step between the bus and code_Saturne's user routines over the
// link (saturne_node/solver/saturne_link.hpp).
#include <string>

#include "common/grid.hpp"
#include "common/scene.hpp"
#include "msgs/bus.hpp"
#include "runtime/node_options.hpp"

namespace coflux::saturne {

struct SaturneOptions {
  std::string case_root;  // where the case is written (default: a folder next to the checkpoints)
  int ranks = 1;          // MPI ranks of code_Saturne
};

class SaturneNode {
 public:
  SaturneNode(msgs::Bus& bus, const scene::Scene& scene, runtime::CheckpointOptions checkpoints,
              SaturneOptions options);
  void run();

 private:
  msgs::Bus& bus_;
  const scene::Scene& scene_;
  runtime::CheckpointOptions checkpoints_;
  SaturneOptions options_;
  Grid grid_;
};

}  // namespace coflux::saturne
