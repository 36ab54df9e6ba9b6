#include "dem_node/scene_check.hpp"

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/contact_model.hpp"
#include "dem_node/contacts.hpp"
#include "dem_node/drag_law.hpp"
#include "dem_node/effect.hpp"
#include "dem_node/nscd.hpp"
#include "dem_node/porosity_model.hpp"
#include "dem_node/walls.hpp"

namespace coflux::dem {

std::vector<std::string> metric_names() {
  return {"terminal_velocity", "particle_count", "kinetic_energy"};
}

void check_scene_names(const scene::Scene& s) {
  if (!s.has("particles.diameter")) return;  // no particles: no DEM
  const auto& effects = EffectRegistry::instance();
  for (const auto& name : s.get_strings("dem.effects"))
    if (!effects.has(name))
      s.fail("dem.effects",
             "unknown DEM effect '" + name + "' (known: " + effects.names_joined() + ")");
  const auto& laws = DragLawRegistry::instance();
  if (!laws.has(s.get_string("drag.law")))
    s.fail("drag.law", "unknown drag law '" + s.get_string("drag.law") +
                           "' (known: " + laws.names_joined() + ")");
  const auto& porosity = PorosityModelRegistry::instance();
  if (!porosity.has(s.get_string("dem.porosity_model")))
    s.fail("dem.porosity_model", "unknown porosity model '" + s.get_string("dem.porosity_model") +
                                     "' (known: " + porosity.names_joined() + ")");
  const auto& models = ContactModelRegistry::instance();
  const std::string model = s.get_string("contacts.model");
  // nscd is not a force law but an impulse solver of its own (nscd.hpp), hence not in the registry.
  if (model != "none" && model != "nscd" && !models.has(model))
    s.fail("contacts.model", "unknown contact model '" + model + "' (known: none, nscd, " +
                                 models.names_joined() + ")");
  if (model != "none") {
    for (const Wall& w : walls_from_scene(s, grid_from_scene(s)))
      if (w.shape == Wall::Shape::kCylinder && w.radius <= s.get_double("particles.diameter"))
        s.fail("walls.cylinder_radius", "must be larger than a particle's diameter");
    if (model == "nscd")
      check_nscd_step(s);
    else
      check_contact_step(s);
  } else if (!s.get_strings("walls.planes").empty() || s.has("walls.cylinder_radius")) {
    s.fail(s.get_strings("walls.planes").empty() ? "walls.cylinder_radius" : "walls.planes",
           "walls need a contact model, and contacts.model is none (known: nscd, " +
               models.names_joined() + ")");
  }
}

}  // namespace coflux::dem
