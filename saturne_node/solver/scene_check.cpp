#include "saturne_node/solver/scene_check.hpp"

#include <algorithm>

#include "common/scene_grid.hpp"

namespace coflux::saturne {

void check_scene(const scene::Scene& s) {
  if (s.get_string("fluid.model") != "vans")
    s.fail("fluid.model",
           "fluid.engine = \"code_saturne\" solves the volume-averaged equations: "
           "set fluid.model = \"vans\"");
  const std::string scheme = s.get_string("coupling.scheme");
  if (scheme == "semi_implicit")
    s.fail("coupling.scheme",
           "the code_Saturne side takes the particles' force explicitly: use "
           "\"explicit\" or \"one_way\"");
  // code_Saturne's porous model solves eps rho Du/Dt = -eps grad p + ...: model A's form.
  if (scheme == "explicit" && s.get_string("fluid.vans_model") != "A")
    s.fail("fluid.vans_model",
           "code_Saturne's porous equations put the porosity on the pressure gradient (model A): "
           "two-way coupling with it needs fluid.vans_model = \"A\" (a model-B drag law runs with "
           "coupling.scheme = \"one_way\")");
  if (s.has("walls.cylinder_radius"))
    s.fail("walls.cylinder_radius",
           "the code_Saturne side meshes the domain's box; a column's wall is not meshed yet");
  const auto metrics = s.get_strings("output.metrics");
  const bool reads_dp = std::any_of(metrics.begin(), metrics.end(), [](const std::string& m) {
    return m == "pressure_drop" || m == "v_mf" || m == "dp_fluidized" ||
           m == "pressure_drop_fluctuation";
  });
  if (reads_dp && (s.get_string("fluid.boundary_z_lo") != "inlet" ||
                   s.get_string("fluid.boundary_z_hi") != "outlet"))
    s.fail("output.metrics",
           "the code_Saturne side reads the pressure drop between an inlet at "
           "z_lo and an outlet at z_hi");
  if (reads_dp && grid_from_scene(s).n[2] < 2)
    s.fail("domain.cells", "the pressure drop needs at least two cells along z");
  if (s.get_int("output.checkpoint_every") > 0)
    s.fail("output.checkpoint_every", "the code_Saturne side writes no checkpoints (set it to 0)");
  const auto effects = s.get_strings("fluid.effects");
  for (const char* e : {"advection", "viscosity", "gravity"})
    if (std::find(effects.begin(), effects.end(), e) == effects.end())
      s.fail("fluid.effects", std::string("code_Saturne always solves the full equations; "
                                          "fluid.effects must hold \"") +
                                  e + "\"");
  for (const char* face : {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"}) {
    const std::string key = std::string("fluid.wall_velocity_") + face;
    if (s.has(key) && s.get_vec3(key).squaredNorm() > 0.0)
      s.fail(key, "moving walls are not set on the code_Saturne side");
  }
}

}  // namespace coflux::saturne
