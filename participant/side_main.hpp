#pragma once
// The main() of a side: its command line (the options every process of a run shares, and the
// checkpoint folders), its logging, Ctrl-C, the bus and the scene; `body` then runs the side. A
// failure is told to the coupler (runtime::run_node) and ends the process with a non-zero code.
//
//   int main(int argc, char** argv) {
//     return coflux::participant::side_main(argc, argv, "my_dem", "what it is", Role::dem,
//                                            [](auto& bus, auto& scene, auto& checkpoints) {...});
//   }
#include <functional>

#include "common/scene.hpp"
#include "msgs/bus.hpp"
#include "msgs/messages.hpp"
#include "runtime/node_options.hpp"

namespace coflux::participant {

using SideBody =
    std::function<void(msgs::Bus&, const scene::Scene&, const runtime::CheckpointOptions&)>;

int side_main(int argc, char** argv, const char* name, const char* description, msgs::Role role,
              const SideBody& body);

}  // namespace coflux::participant
