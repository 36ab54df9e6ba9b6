#include "launch/default_scene.hpp"

#include "launch/default_scene_text.hpp"

namespace coflux::launch {

scene::Scene default_scene(const std::vector<std::string>& overrides) {
  return scene::Scene::load_text(kDefaultSceneText, "<default scene>", overrides);
}

std::string_view default_scene_text() { return kDefaultSceneText; }

}  // namespace coflux::launch
