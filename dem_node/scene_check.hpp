#pragma once
// The checks of a scene that need the DEM's registries: every name in dem.effects is a
// registered effect and drag.law a registered drag law. The launcher runs them before it starts
// any process, so a misspelt name fails at once with its file, line and key.
namespace coflux::scene {
class Scene;
}

namespace coflux::dem {

void check_scene_names(const scene::Scene& scene);

}  // namespace coflux::dem
