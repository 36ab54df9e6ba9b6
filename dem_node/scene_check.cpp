#include "dem_node/scene_check.hpp"

#include "common/scene.hpp"
#include "dem_node/drag_law.hpp"
#include "dem_node/effect.hpp"

namespace coflux::dem {

std::vector<std::string> metric_names() { return {"terminal_velocity", "particle_count", "kinetic_energy"}; }

void check_scene_names(const scene::Scene& s) {
  if (!s.has("particles.diameter")) return;  // no particles: no DEM
  const auto& effects = EffectRegistry::instance();
  for (const auto& name : s.get_strings("dem.effects"))
    if (!effects.has(name))
      s.fail("dem.effects", "unknown DEM effect '" + name + "' (known: " + effects.names_joined() + ")");
  const auto& laws = DragLawRegistry::instance();
  if (!laws.has(s.get_string("drag.law")))
    s.fail("drag.law", "unknown drag law '" + s.get_string("drag.law") + "' (known: " + laws.names_joined() + ")");
}

}  // namespace coflux::dem
