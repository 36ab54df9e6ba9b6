#include "dem_node/solver/scene_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "common/bead_sizes.hpp"
#include "common/exchanged_fields.hpp"
#include "common/initial_bed_porosity.hpp"
#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/solver/bed_figures.hpp"
#include "dem_node/solver/contact_model.hpp"
#include "dem_node/solver/contacts.hpp"
#include "dem_node/solver/drag_balance.hpp"
#include "dem_node/solver/drag_law.hpp"
#include "dem_node/solver/effect.hpp"
#include "dem_node/solver/insertion.hpp"
#include "dem_node/solver/nscd.hpp"
#include "dem_node/solver/periodic_box.hpp"
#include "dem_node/solver/porosity_model.hpp"
#include "dem_node/solver/walls.hpp"

namespace coflux::dem {
namespace {
std::string fmt_jump(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}
}  // namespace

std::vector<std::string> metric_names() {
  auto names = BedFigures::metric_names();
  names.insert(names.begin(), {"terminal_velocity", "particle_count", "kinetic_energy"});
  return names;
}

// The centre model puts a particle's whole volume in the cell of its centre, so eps jumps by
// V_p / V_cell the instant a centre crosses a face (a whole lattice plane at once when the plane
// sits on a face). A two-way fluid turns that jump into a continuity source V dEps / dt and an
// interstitial velocity spike of about dEps h / (eps dt); the drag of the spike kicks the
// particles back by an amount independent of the interval, so shrinking the interval does not
// help. One-way coupling never feeds eps back and keeps the paper's centre model.
static void check_porosity_feedback(const scene::Scene& s) {
  if (s.get_string("dem.porosity_model") != "centre") return;
  if (s.get_string("fluid.model") == "reservoir" || s.get_string("coupling.scheme") == "one_way")
    return;
  const auto effects = s.get_strings("fluid.effects");
  if (std::find(effects.begin(), effects.end(), "particle_coupling") == effects.end()) return;
  const Grid g = grid_from_scene(s);
  const double d = s.get_double("particles.diameter");
  const double jump = M_PI / 6.0 * d * d * d / g.cell_volume();
  s.fail("dem.porosity_model",
         "'centre' cannot feed a two-way fluid: eps jumps by V_p/V_cell = " + fmt_jump(jump) +
             " each time a particle centre crosses a cell face, and the fluid's continuity turns "
             "that into a velocity spike whose drag kick does not shrink with the interval; use "
             "'kernel' (smooth) or 'divided' (or coupling.scheme = \"one_way\")");
}

// A periodic axis (the fluid's fluid.boundary_<a>_lo = "periodic") has no walls, no column across
// it, and room for three neighbour bins of a pair's reach.
static void check_periodic(const scene::Scene& s) {
  const PeriodicBox box = PeriodicBox::from_scene(s, grid_from_scene(s));
  if (!box.any()) return;
  for (const auto& plane : s.get_strings("walls.planes"))
    if (plane.size() > 1 && box.periodic(plane[0] - 'x'))
      s.fail("walls.planes", "wall '" + plane + "' stands on a periodic axis (fluid.boundary_" +
                                 plane.substr(0, 1) + "_lo = \"periodic\"); drop it");
  if (s.has("walls.cylinder_radius") && (box.periodic(0) || box.periodic(1)))
    s.fail("walls.cylinder_radius", "a column cannot stand in a bed with periodic sides");
  const double reach =
      s.get_double("particles.diameter") +
      (s.get_string("contacts.model") == "none" ? 0.0 : s.get_double("contacts.neighbour_skin"));
  for (int a = 0; a < 3; ++a)
    if (box.periodic(a) && box.length[a] < 3 * reach)
      s.fail("domain.hi", std::string("the periodic length along ") + char('x' + a) + " (" +
                              fmt_jump(box.length[a]) + " m) is under three pair reaches, 3 (d + " +
                              "skin) = " + fmt_jump(3 * reach) + " m");
}

// Discs move in the mid-plane of a slab at least a bead thick, with no wall across the plane and
// no column (a 2-D scene's walls are the plane's edges).
static void check_discs(const scene::Scene& s) {
  if (s.get_string("particles.shape") != "disc") return;
  const Grid g = grid_from_scene(s);
  const std::string n = s.get_string("particles.plane_normal");
  const int a = n[0] - 'x';
  const double thickness = g.hi[a] - g.lo[a], d = s.get_double("particles.diameter");
  if (thickness < d)
    s.fail("domain.hi", "the discs' slab across " + n + " is " + fmt_jump(thickness) +
                            " m thick, thinner than a bead (" + fmt_jump(d) + " m)");
  if (g.n[a] != 1)
    s.fail("domain.cells", "a 2-D scene of discs has one cell across " + n +
                               " (particles.plane_normal), not " + std::to_string(g.n[a]));
  for (const auto& plane : s.get_strings("walls.planes"))
    if (plane[0] == n[0])
      s.fail("walls.planes", "wall '" + plane + "' lies parallel to the discs' plane; discs " +
                                 "never touch it, drop it");
  if (s.has("walls.cylinder_radius"))
    s.fail("walls.cylinder_radius", "discs move in a plane, which a column does not bound; use " +
                                        std::string("walls.planes"));
}

// Several sizes: the references that are one bead's (its terminal velocity) or one size's (the
// 1-D balance in which every bead's drag carries its weight at one porosity) have no value for a
// mixture, whose sizes each balance at a porosity of their own (docs/polydisperse.md).
static void check_sizes(const scene::Scene& s) {
  if (!BeadSizes::from_scene(s).several()) return;
  for (const char* key : {"checks.bed_height", "checks.bed_height_uniform",
                          "checks.bed_core_porosity", "checks.terminal_velocity"})
    if (s.has(key))
      s.fail(key,
             "has no reference for a bed of several sizes (particles.diameters): each size "
             "has its own 1-D balance and terminal velocity; check pressure_drop = "
             "\"buoyant_weight\" or \"ergun\" (at the Sauter mean diameter) instead");
}

// The DEM holds each bead's fluid force at its value of the interval's start, v(t_k), through
// every substep: over the interval dt a slip w = u_f - v near a steady one relaxes as
//   (m + m_a) (w^{k+1} - w^k) / dt = -F'(w) w^k   =>   w^{k+1} = (1 - dt / tau) w^k,
// tau = (m + m_a) / F'(w), F(w) = c(w) w the drag law's force: the slip overshoots once dt > tau
// and grows, alternating, once dt > 2 tau. F' is taken where a bead settles, at two slips: alone at
// its terminal velocity (where F' exceeds c by the law's growth with Re), and at zero slip in the
// bed's initial porosity (common/initial_bed_porosity.hpp, at least 0.36), where c is largest for a
// packed bed; the
// smaller tau of the two, for the smallest bead (tau goes as d^2). m_a is the added mass when
// virtual_mass is on (the DEM takes it implicitly). The paper's 2 mm beads have tau of 0.028 s
// alone and 0.04 s in a bed packed to 0.42; beads of some tens of microns, below a millisecond.
static void check_drag_relaxation(const scene::Scene& s) {
  if (s.get_bool("dem.fixed") || !s.has("fluid.density")) return;
  const auto effects = s.get_strings("dem.effects");
  if (std::find(effects.begin(), effects.end(), "drag") == effects.end()) return;
  const auto law = DragLawRegistry::instance().make(s.get_string("drag.law"), s);
  BeadInFluid bead = bead_in_fluid(s);
  bead.diameter = BeadSizes::from_scene(s).smallest();
  const double d = bead.diameter, rho_f = bead.fluid_density, mu = bead.viscosity;
  const double vp = std::numbers::pi * d * d * d / 6.0;
  double mass = bead.particle_density * vp;
  if (std::find(effects.begin(), effects.end(), "virtual_mass") != effects.end())
    mass += s.get_double("virtual_mass.coefficient") * rho_f * vp;
  auto slope = [&](double w, double eps) {  // dF/dw
    if (w <= 0.0) return law->coefficient({d, 0.0, eps, rho_f, mu});
    auto force = [&](double x) { return law->coefficient({d, x, eps, rho_f, mu}) * x; };
    return (force(1.001 * w) - force(0.999 * w)) / (0.002 * w);
  };
  // No bed is denser than the densest random packings (0.36, an fcc lattice at 1.05 d): a list's
  // fullest cell may count beads that reach into its neighbours.
  const double eps = std::max(initial_bed_porosity(s), 0.36);
  double tau = mass / slope(0.0, eps);
  std::string where = "at zero slip in porosity " + fmt_jump(eps);
  if (const auto vt = bead.gravity > 0.0 ? terminal_velocity(*law, bead) : std::nullopt) {
    const double alone = mass / slope(*vt, 1.0);
    if (alone < tau) tau = alone, where = "settling alone at " + fmt_jump(*vt) + " m/s";
  }
  const double dt = s.get_double("coupling.interval");
  if (!(tau > 0.0) || dt < 2.0 * tau) return;
  char msg[700];
  std::snprintf(msg, sizeof msg,
                "%.3g s is %.3g times the particles' drag relaxation limit dt < 2 tau = %.3g s "
                "(tau = (m + m_a) / F' for a %.3g m bead %s under %s): the DEM holds each bead's "
                "drag at its velocity of the interval's start, and over a longer interval the "
                "slip would overshoot and grow; use an interval below %.3g s (and dem.substeps "
                "to keep the DEM step)",
                dt, dt / (2.0 * tau), 2.0 * tau, d, where.c_str(), law->name(), 2.0 * tau);
  s.fail("coupling.interval", msg);
}

void check_scene_names(const scene::Scene& s) {
  if (!s.has("particles.diameter")) return;  // no particles: no DEM
  check_sizes(s);
  check_periodic(s);
  check_discs(s);
  if (s.get_string("dem.drag_update") == "substep" && exchanged_fields(s).implicit_drag)
    s.fail("dem.drag_update",
           "\"substep\" moves the drag's reaction to the next exchange, and semi_implicit hands "
           "the fluid the drag as beta to take at its new velocity: use one or the other");
  if (s.has("insertion.count") && s.get_int("insertion.count") > 0) {
    if (s.get_bool("dem.fixed"))
      s.fail("insertion.count", "a held bed (dem.fixed) takes no beads while it runs");
    Insertion::check_scene(s, grid_from_scene(s));  // its regions and sizes, named when wrong
  }
  const auto listed = s.get_strings("dem.effects");
  if (std::find(listed.begin(), listed.end(), "viscous_damping") != listed.end()) {
    const double ch = s.get_double("viscous_damping.rate") * s.get_double("coupling.interval") /
                      double(s.get_int("dem.substeps"));
    if (ch > 0.1)
      s.fail("viscous_damping.rate", "c h = " + fmt_jump(ch) +
                                         " per DEM step; the explicit damping needs c h <= 0.1 " +
                                         "(lower the rate or raise dem.substeps)");
  }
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
  check_porosity_feedback(s);
  check_drag_relaxation(s);  // after the drag law's name is known good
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
    // Held beads never step, so no contact step can be unstable.
    if (!s.get_bool("dem.fixed")) {
      if (model == "nscd")
        check_nscd_step(s);
      else
        check_contact_step(s);
    }
  } else if (!s.get_strings("walls.planes").empty() || s.has("walls.cylinder_radius")) {
    s.fail(s.get_strings("walls.planes").empty() ? "walls.cylinder_radius" : "walls.planes",
           "walls need a contact model, and contacts.model is none (known: nscd, " +
               models.names_joined() + ")");
  }
}

}  // namespace coflux::dem
