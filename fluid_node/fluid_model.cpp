#include "fluid_node/fluid_model.hpp"

#include "common/scene.hpp"

namespace coflux::fluid {

std::unique_ptr<FluidModel> make_fluid_model(const scene::Scene& s) {
  try {
    return FluidModelRegistry::instance().make(s.get_string("fluid.model"), s);
  } catch (const std::invalid_argument& e) {
    s.fail("fluid.model", e.what());
  }
}

}  // namespace coflux::fluid
