#include "fluid_node/solver/fluid_model.hpp"

#include "common/scene.hpp"
#include "fluid_node/solver/scene_check.hpp"

namespace coflux::fluid {

std::unique_ptr<FluidModel> make_fluid_model(const scene::Scene& s) {
  check_scene_names(s);
  return FluidModelRegistry::instance().make(s.get_string("fluid.model"), s);
}

}  // namespace coflux::fluid
