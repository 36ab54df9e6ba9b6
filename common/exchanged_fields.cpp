#include "common/exchanged_fields.hpp"

#include <algorithm>

namespace coflux {

bool particles_take_whole_pressure_gradient(const scene::Scene& s) {
  return s.get_string("fluid.vans_model") == "A";
}

ExchangedFields exchanged_fields(const scene::Scene& s) {
  // dem_node checks at start that its pipeline reads no array this leaves out
  // (DemNode::DemNode), so an effect added later that reads one fails loudly, not on zeros.
  const auto effects = s.get_strings("dem.effects");
  const bool pressure_force =
      std::find(effects.begin(), effects.end(), "pressure_gradient") != effects.end();
  ExchangedFields x;
  x.pressure_gradient = pressure_force && particles_take_whole_pressure_gradient(s);
  x.implicit_drag = s.get_string("coupling.scheme") == "semi_implicit";
  return x;
}

}  // namespace coflux
