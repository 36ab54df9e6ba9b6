#pragma once
// The checks of a scene that need the fluid's registries: fluid.model, fluid.effects and
// fluid.pressure_solver name registered styles.
#include <string>
#include <vector>

namespace coflux::scene {
class Scene;
}

namespace coflux::fluid {

void check_scene_names(const scene::Scene& scene);
// The figures of merit the fluid side can report (names for output.metrics).
std::vector<std::string> metric_names();

}  // namespace coflux::fluid
