#include "fluid_node/solver/scene_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "common/bead_sizes.hpp"
#include "common/initial_bed_porosity.hpp"
#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "fluid_node/solver/fluid_model.hpp"
#include "fluid_node/solver/models/vans/fluid_effect.hpp"
#include "fluid_node/solver/models/vans/pressure_solver.hpp"

namespace coflux::fluid {

// Computed by the immersed_sphere effect (vans); a scene asking for them without it is refused.
std::vector<std::string> metric_names() { return {"drag_force", "drag_coefficient", "reynolds"}; }

namespace {

// Stability of explicit drag on the fluid side. With coupling.scheme = explicit the DEM sums the
// drag at u_f(t_k) and the fluid carries that force unchanged through the whole interval dt, so
// in a bed at rest the fluid's slip obeys
//   rho_f eps (u^{k+1} - u^k) / dt = -beta u^k   =>   u^{k+1} = (1 - dt beta / (rho_f eps)) u^k,
// which grows (and alternates in sign) once dt beta / (rho_f eps) > 2: the limit is
//   dt < 2 rho_f eps / beta.
// beta is estimated before any particle moves, from the initial bed
// (common/initial_bed_porosity.hpp: the lattice pitch, or a list's fullest cell), and from Ergun's
// viscous term 150 mu (1 - eps)^2 / (eps d^2), the zero-slip limit to which the registered laws
// reduce within some tens of per cent; any slip only raises beta, so a scene refused here is
// unstable, and one accepted close to the limit may still be. semi_implicit takes beta on the
// diagonal and has no such limit.
void check_explicit_drag_interval(const scene::Scene& s) {
  if (s.get_string("fluid.model") != "vans" || s.get_string("coupling.scheme") != "explicit")
    return;
  if (!s.has("particles.diameter")) return;
  const auto effects = s.get_strings("fluid.effects");
  if (std::find(effects.begin(), effects.end(), "particle_coupling") == effects.end()) return;
  // Several sizes: beta is Ergun's at the Sauter mean diameter, the one his law takes for a
  // mixture (docs/polydisperse.md).
  const double d = BeadSizes::from_scene(s).sauter_mean();
  double eps = initial_bed_porosity(s);
  eps = std::max(eps, s.get_double("dem.min_porosity"));
  if (eps >= 1.0) return;
  const double mu = s.get_double("fluid.viscosity"), rho = s.get_double("fluid.density");
  const double beta = 150.0 * mu * (1 - eps) * (1 - eps) / (eps * d * d);
  const double limit = 2.0 * rho * eps / beta, dt = s.get_double("coupling.interval");
  if (dt < limit) return;
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "%.3g s is %.3g times the explicit-drag stability limit dt < 2 rho_f eps / beta = "
                "%.3g s (bed porosity eps = %.3f, beta = %.3g kg/(m^3 s) from Ergun's viscous "
                "term at d = %.3g m): the fluid's drag feedback would grow each interval; use an "
                "interval below %.3g s or coupling.scheme = \"semi_implicit\"",
                dt, dt / limit, limit, eps, beta, d, limit);
  s.fail("coupling.interval", msg);
}

}  // namespace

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
  const auto& solvers = vans::PressureSolverRegistry::instance();
  const std::string p = s.get_string("fluid.pressure_solver");
  if (!solvers.has(p))
    s.fail("fluid.pressure_solver",
           "unknown pressure solver '" + p + "' (known: " + solvers.names_joined() + ")");
  check_explicit_drag_interval(s);
}

}  // namespace coflux::fluid
