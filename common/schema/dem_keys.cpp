// Keys of the particle side (dem_node: particles, integrator, effects, drag, contacts). Names of
// effects and drag laws are checked against their registries (dem_node/scene_check.cpp), so a
// new one is registered in its own file and needs no line here.
#include "common/schema/key_builder.hpp"

namespace coflux::scene::schema {

void add_dem_keys(std::vector<SectionSpec>& sections, std::vector<KeySpec>& keys) {
  using K = Kind;
  sections.insert(sections.end(), {
                                      {"particles", false, "the particles' properties and initial state"},
                                      {"dem", false, "the DEM integrator and the forces it applies"},
                                      {"drag", false, "fluid-particle drag law"},
                                      {"contacts", false, "particle-particle contact model"},
                                  });
  keys.insert(keys.end(), {
      Key("particles.diameter", K::Double, "particle diameter").gt(0).le(1).mandatory().in("m"),
      Key("particles.density", K::Double, "particle material density").gt(0).mandatory().in("kg/m^3"),
      Key("particles.positions", K::Vec3List, "initial particle centres").mandatory().in("m"),
      Key("particles.velocities", K::Vec3List, "initial particle velocities, one per position (at rest if absent)")
          .in("m/s"),

      Key("dem.substeps", K::Int, "DEM steps per coupling interval").ge(1).le(100000).or_default("10"),
      Key("dem.effects", K::StringList, "forces the DEM applies to the particles (names of DEM effects)")
          .or_default(R"(["gravity", "pressure_gradient", "drag"])")
          .no_repeats(),

      Key("drag.law", K::String, "drag correlation (name of a drag law)").or_default(R"("paper")"),
      Key("drag.mn", K::Double, "exponent m*n of the porosity function eps^(-m*n)").gt(0).le(10).or_default("3.0"),

      Key("contacts.model", K::String, "particle-particle contact model")
          .one_of({"none", "linear_spring_dashpot", "hertz_mindlin", "nscd"})
          .or_default(R"("none")"),
      Key("contacts.restitution", K::Double, "normal coefficient of restitution").ge(0).le(1).or_default("0.9"),
      Key("contacts.friction", K::Double, "Coulomb friction coefficient").ge(0).le(10).or_default("0.3"),
  });
}

}  // namespace coflux::scene::schema
