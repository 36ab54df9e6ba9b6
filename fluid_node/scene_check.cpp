#include "fluid_node/scene_check.hpp"

#include "common/scene.hpp"
#include "fluid_node/fluid_model.hpp"
#include "fluid_node/models/vans/fluid_effect.hpp"

namespace coflux::fluid {

std::vector<std::string> metric_names() { return {}; }

void check_scene_names(const scene::Scene& s) {
  if (!s.has("fluid.density")) return;  // no fluid section
  const auto& models = FluidModelRegistry::instance();
  const std::string m = s.get_string("fluid.model");
  if (!models.has(m))
    s.fail("fluid.model", "unknown fluid model '" + m + "' (known: " + models.names_joined() + ")");
  const auto& effects = vans::FluidEffectRegistry::instance();
  for (const auto& e : s.get_strings("fluid.effects"))
    if (!effects.has(e))
      s.fail("fluid.effects",
             "unknown fluid effect '" + e + "' (known: " + effects.names_joined() + ")");
}

}  // namespace coflux::fluid
