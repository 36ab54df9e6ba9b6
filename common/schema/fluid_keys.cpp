// Keys of the fluid side that no one style owns (fluid_node and its models). The names in
// fluid.effects are checked against the fluid-effect registry (fluid_node/solver/scene_check.cpp);
// an effect's own keys are declared beside its code (common/scene_keys.hpp).
#include <string>

#include "common/schema/key_builder.hpp"

namespace coflux::scene::schema {

void add_fluid_keys(std::vector<SectionSpec>& sections, std::vector<KeySpec>& keys) {
  using K = Kind;
  sections.push_back({"fluid", false, "the continuous phase"});
  keys.insert(
      keys.end(),
      {
          // The launcher starts the fluid side this names (docs/saturne.md).
          Key("fluid.engine", K::String,
              "the CFD code that solves the fluid: coflux (fluid_node) or code_saturne "
              "(saturne_node)")
              .one_of({"coflux", "code_saturne"})
              .or_default(R"("coflux")"),
          Key("fluid.model", K::String,
              "fluid solver: prescribed reservoir or volume-averaged Navier-Stokes")
              .or_default(R"("reservoir")"),
          Key("fluid.density", K::Double, "fluid density").gt(0).mandatory().in("kg/m^3"),
          Key("fluid.viscosity", K::Double, "dynamic viscosity of the fluid")
              .gt(0)
              .mandatory()
              .in("Pa s"),
          Key("fluid.velocity", K::Vec3,
              "the reservoir's prescribed interstitial velocity (vans: the initial one)")
              .or_default("[0.0, 0.0, 0.0]")
              .in("m/s"),

          // vans: the volume-averaged Navier-Stokes solver.
          Key("fluid.effects", K::StringList,
              "terms of the fluid momentum equation (names of fluid effects; vans)")
              .or_default(R"(["advection", "viscosity", "gravity", "particle_coupling"])")
              .no_repeats(),
          Key("fluid.vans_model", K::String,
              "Zhou et al. (2010) formulation: A (particles feel the whole grad p) or B "
              "(hydrostatic part only; the paper's drag law)")
              .one_of({"A", "B"})
              .or_default(R"("B")"),
          Key("fluid.inlet_velocity", K::Double,
              "superficial velocity into the domain through every inlet face")
              .ge(0)
              .or_default("0.0")
              .in("m/s"),
          Key("fluid.inlet_table", K::DoubleList,
              "inlet superficial velocity in time as t0, U0, t1, U1, ... (linear between, held "
              "outside); replaces "
              "fluid.inlet_velocity")
              .in("s, m/s"),

      });
  for (const char* face : {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"}) {
    keys.push_back(
        Key(std::string("fluid.boundary_") + face, K::String,
            std::string("boundary on the ") + face + " face (an axis with one cell is periodic)")
            .one_of({"wall", "slip", "inlet", "outlet", "periodic"})
            .or_default(R"("wall")"));
    keys.push_back(Key(std::string("fluid.wall_velocity_") + face, K::Vec3,
                       std::string("velocity of the ") + face + " wall, along the wall")
                       .or_default("[0.0, 0.0, 0.0]")
                       .in("m/s"));
  }
}

}  // namespace coflux::scene::schema
