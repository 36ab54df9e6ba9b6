#pragma once
// The scene every process of a run takes when none is named: launch/scenes/fluidized_bed_small.toml
// compiled in at configure time (runtime/CMakeLists.txt), so `coflux run` without a file, the nodes
// and the tests see exactly that file. Source name "<default scene>".
#include <string>
#include <vector>

#include "common/scene.hpp"

namespace coflux::runtime {

scene::Scene default_scene(const std::vector<std::string>& overrides = {});

}  // namespace coflux::runtime
