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
          Key("fluid.advection_scheme", K::String, "reconstruction of the advected velocity")
              .one_of({"upwind", "van_leer"})
              .or_default(R"("van_leer")"),
          Key("fluid.cfl", K::Double,
              "bound on the explicit advective plus viscous number of one substep")
              .gt(0)
              .le(1)
              .or_default("0.5"),
          // Implicit: backward Euler for the viscous term (Jacobi sweeps with the exact diagonal),
          // so the substep is bound by advection alone; for resolved flows at low Re, whose
          // explicit step is the viscous limit h^2 / (12 nu). Not with particles or a column.
          Key("fluid.viscous_scheme", K::String,
              "time stepping of the viscous term: explicit, or implicit (backward Euler; resolved "
              "flows without particles or column)")
              .one_of({"explicit", "implicit"})
              .or_default(R"("explicit")"),
          Key("fluid.pressure_solver", K::String,
              "pressure Poisson solver (a registered name: cg, cg_jacobi, multigrid; checked by "
              "fluid_node)")
              .or_default(R"("cg")"),
          Key("fluid.pressure_tolerance", K::Double,
              "relative residual at which the pressure solve stops")
              .gt(0)
              .le(1e-2)
              .or_default("1e-10"),
          Key("fluid.pressure_max_iterations", K::Int, "iteration cap of the pressure solve")
              .ge(1)
              .or_default("10000"),
          Key("fluid.body_force", K::Vec3,
              "uniform driving force density (a mean pressure gradient for periodic channels)")
              .or_default("[0.0, 0.0, 0.0]")
              .in("N/m^3"),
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
          Key("fluid.outlet_pressure", K::Double, "pressure at every outlet face")
              .or_default("0.0")
              .in("Pa"),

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
