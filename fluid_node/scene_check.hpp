#pragma once
// The checks of a scene that need the fluid's registries: fluid.model names a registered model.
namespace coflux::scene {
class Scene;
}

namespace coflux::fluid {

void check_scene_names(const scene::Scene& scene);

}  // namespace coflux::fluid
