// The scene checks of the vans model (vans_scene_check.hpp), apart from the solver they guard.
#include "fluid_node/solver/models/vans/vans_scene_check.hpp"

#include <algorithm>

#include "common/scene.hpp"
#include "fluid_node/solver/scene_check.hpp"

namespace coflux::fluid::vans {

std::vector<std::unique_ptr<FluidEffect>> make_effects(const scene::Scene& s) {
  std::vector<std::unique_ptr<FluidEffect>> effects;
  const auto& registry = FluidEffectRegistry::instance();
  for (const auto& name : s.get_strings("fluid.effects")) {
    if (!registry.has(name))
      s.fail("fluid.effects",
             "unknown fluid effect '" + name + "' (known: " + registry.names_joined() + ")");
    effects.push_back(registry.make(name, s));
  }
  return effects;
}

void check_column_boundaries(const scene::Scene& s, const Boundaries& bc) {
  for (int a = 0; a < 2; ++a)
    for (int side = 0; side < 2; ++side)
      if (bc.face(a, side).kind == BoundaryKind::Inlet)
        s.fail(std::string("fluid.boundary_") + Boundaries::face_name(a, side),
               "an inlet through the side of a vertical column: only z faces may be inlets");
}

void check_resolved_flow(const scene::Scene& s, bool uniform_grid, bool implicit_viscosity,
                         bool reads_particles, bool column) {
  const std::string what =
      column ? "a column (walls.cylinder_radius)" : "particle_coupling in fluid.effects";
  // The particles' porosity, forces and the column's cut cells are on equal cells.
  if (!uniform_grid && (reads_particles || column))
    s.fail("domain.core_cells",
           "a stretched grid is for resolved flows without particles or column: this scene has " +
               what);
  if (implicit_viscosity && (reads_particles || column))
    s.fail("fluid.viscous_scheme",
           "the implicit viscous step is for resolved flows without particles or column (its "
           "diagonal is taken once, for a fixed porosity): this scene has " +
               what);
}

std::vector<std::string> fluid_metrics(const scene::Scene& s,
                                       const std::vector<std::unique_ptr<FluidEffect>>& effects) {
  // The figures the scene asks of the fluid side come from the effect that computes them.
  std::vector<std::string> out;
  for (const auto& m : s.get_strings("output.metrics")) {
    const auto names = metric_names();
    if (std::find(names.begin(), names.end(), m) == names.end()) continue;
    bool found = false;
    for (const auto& e : effects) found = found || e->metrics().contains(m);
    if (!found)
      s.fail("output.metrics", "metric '" + m + "' needs the immersed_sphere fluid effect");
    out.push_back(m);
  }
  return out;
}

}  // namespace coflux::fluid::vans
