#pragma once
// The scene `coflux run` runs when none is named: launch/scenes/fluidized_bed_small.toml compiled
// in at configure time (launch/CMakeLists.txt). The launcher checks it as "<default scene>" and
// hands it to the processes of the run as a file of the run (RUN_DIR/default_scene.toml): a node is
// always given its scene.
#include <string>
#include <string_view>
#include <vector>

#include "common/scene.hpp"

namespace coflux::launch {

scene::Scene default_scene(const std::vector<std::string>& overrides = {});
// Its text, byte for byte the file's.
std::string_view default_scene_text();

}  // namespace coflux::launch
