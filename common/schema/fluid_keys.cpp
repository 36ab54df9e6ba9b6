// Keys of the fluid side (fluid_node and its models).
#include "common/schema/key_builder.hpp"

namespace coflux::scene::schema {

void add_fluid_keys(std::vector<SectionSpec>& sections, std::vector<KeySpec>& keys) {
  using K = Kind;
  sections.push_back({"fluid", false, "the continuous phase"});
  keys.insert(keys.end(), {
      Key("fluid.model", K::String, "fluid solver: prescribed reservoir or volume-averaged Navier-Stokes")
          .or_default(R"("reservoir")"),
      Key("fluid.density", K::Double, "fluid density").gt(0).mandatory().in("kg/m^3"),
      Key("fluid.viscosity", K::Double, "dynamic viscosity of the fluid").gt(0).mandatory().in("Pa s"),
      Key("fluid.velocity", K::Vec3, "the reservoir's prescribed interstitial velocity")
          .or_default("[0.0, 0.0, 0.0]")
          .in("m/s"),
  });
}

}  // namespace coflux::scene::schema
