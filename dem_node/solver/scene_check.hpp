#pragma once
// The checks of a scene that need the DEM's registries: every name in dem.effects is a
// registered effect and drag.law a registered drag law. The launcher runs them before it starts
// any process, so a misspelt name fails at once with its file, line and key.
#include <string>
#include <vector>

namespace coflux::scene {
class Scene;
}

namespace coflux::dem {

void check_scene_names(const scene::Scene& scene);
// The figures of merit the DEM side can report (names for output.metrics).
std::vector<std::string> metric_names();

}  // namespace coflux::dem
