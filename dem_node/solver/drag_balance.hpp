#pragma once
// What a drag law implies where a run can be checked by hand: a bead at rest in a uniform bed, the
// 1-D homogeneous bed whose drag carries the buoyant weight, and one sphere falling at its terminal
// velocity (docs/reference.md, "Drag laws" and "Correlations"). The plots draw these beside a run
// from this code (`coflux eval`), so a law is written once.
#include <optional>

#include "dem_node/solver/drag_law.hpp"

namespace coflux::dem {

struct BeadInFluid {
  double diameter = 0.0;          // m
  double particle_density = 0.0;  // kg/m^3
  double fluid_density = 0.0;     // kg/m^3
  double viscosity = 0.0;         // Pa s
  double gravity = 0.0;           // |g_z|, m/s^2
  // Model A (fluid.vans_model): the bead takes the whole pressure gradient, which in a bed at rest
  // carries (1 - eps) of its buoyant weight, so its drag carries only eps of it.
  bool whole_pressure_gradient = false;

  double buoyant_weight() const;  // (rho_p - rho_f) |g| pi d^3 / 6, N
  // The part of the buoyant weight the drag carries in a uniform bed of `porosity` at rest, N.
  double weight_on_drag(double porosity) const;
};

// The scene's particles, fluid and gravity.
BeadInFluid bead_in_fluid(const scene::Scene& s);

// The drag on a bead at rest among neighbours at `porosity` in fluid moving at the interstitial
// velocity `slip` past it, N.
double drag_on_resting_bead(const DragLaw& law, const BeadInFluid& b, double porosity, double slip);

// The porosity at which a uniform bed at superficial velocity `u` holds each bead up by its drag
// alone (interstitial slip u / eps); nothing when no porosity in [0.2, 1) does (a packed bed
// below, or a bed carried out above).
std::optional<double> homogeneous_bed_porosity(const DragLaw& law, const BeadInFluid& b, double u);

// The superficial velocity at which a uniform bed of `porosity` holds each bead up by its drag: the
// law's own minimum fluidization velocity at that packing; nothing above 100 m/s.
std::optional<double> bed_velocity_at_porosity(const DragLaw& law, const BeadInFluid& b,
                                               double porosity);

// The settling velocity of one bead alone (porosity 1) under `law`, m/s.
std::optional<double> terminal_velocity(const DragLaw& law, const BeadInFluid& b);

}  // namespace coflux::dem
