#pragma once
// The main() of a side: its command line (the options every process of a run shares, and the
// checkpoint folders), its logging, Ctrl-C, the bus and the scene; `body` then runs the side. A
// failure is told to the coupler (runtime::run_node) and ends the process with a non-zero code.
// With --check-scene it joins no bus: it checks the scene against this side's styles (`check`),
// prints {"metrics": [the figures of merit this side computes]} and exits, 0 for a good scene and
// 2 with the reason on stderr for a bad one. The launcher asks each side so before a run
// (docs/architecture.md), instead of linking the solvers itself.
//
//   int main(int argc, char** argv) {
//     return coflux::participant::side_main(argc, argv, "my_dem", "what it is", Role::dem,
//                                            [](auto& bus, auto& scene, auto& checkpoints) {...});
//   }
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "common/scene.hpp"
#include "msgs/bus.hpp"
#include "msgs/messages.hpp"
#include "runtime/node_options.hpp"

namespace coflux::participant {

using SideBody =
    std::function<void(msgs::Bus&, const scene::Scene&, const runtime::CheckpointOptions&)>;

// Throws naming the file, line and key of what this side refuses; returns the names of the figures
// of merit (output.metrics) this side computes. Empty: the scene need only load.
using SceneCheck = std::function<std::vector<std::string>(const scene::Scene&)>;
// The styles this side has registered, per scene key that names them ("drag.law" -> the drag
// laws): `--list-styles` prints them as JSON, and `coflux scene-keys` shows them by their keys.
using StyleList = std::function<std::map<std::string, std::vector<std::string>>()>;

// Options of the side's own beyond those every side takes (liggghts_node's --liggghts-log).
using ExtraOptions = std::function<void(CLI::App&)>;

int side_main(int argc, char** argv, const char* name, const char* description, msgs::Role role,
              const SideBody& body, const SceneCheck& check = {}, const StyleList& styles = {},
              const ExtraOptions& extra = {});

}  // namespace coflux::participant
