#include "runtime/default_scene.hpp"

#include "runtime/default_scene_text.hpp"

namespace coflux::runtime {

scene::Scene default_scene(const std::vector<std::string>& overrides) {
  return scene::Scene::load_text(kDefaultSceneText, "<default scene>", overrides);
}

}  // namespace coflux::runtime
