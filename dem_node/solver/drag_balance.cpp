#include "dem_node/solver/drag_balance.hpp"

#include <cmath>
#include <functional>
#include <numbers>

#include "common/exchanged_fields.hpp"
#include "common/scene.hpp"

namespace coflux::dem {
namespace {

// The root of f in [lo, hi] by bisection to the last bit of the interval; nothing without a sign
// change at the ends.
std::optional<double> bisect(const std::function<double(double)>& f, double lo, double hi) {
  const double flo = f(lo);
  if (flo * f(hi) > 0.0) return std::nullopt;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if ((f(mid) > 0.0) == (flo > 0.0))
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double BeadInFluid::buoyant_weight() const {
  return (particle_density - fluid_density) * gravity * std::numbers::pi * diameter * diameter *
         diameter / 6.0;
}

double BeadInFluid::weight_on_drag(double porosity) const {
  return (whole_pressure_gradient ? porosity : 1.0) * buoyant_weight();
}

BeadInFluid bead_in_fluid(const scene::Scene& s) {
  return {s.get_double("particles.diameter"),   s.get_double("particles.density"),
          s.get_double("fluid.density"),        s.get_double("fluid.viscosity"),
          std::abs(s.get_vec3("gravity.g")[2]), particles_take_whole_pressure_gradient(s)};
}

double drag_on_resting_bead(const DragLaw& law, const BeadInFluid& b, double porosity,
                            double slip) {
  return law.coefficient({b.diameter, slip, porosity, b.fluid_density, b.viscosity}) * slip;
}

std::optional<double> homogeneous_bed_porosity(const DragLaw& law, const BeadInFluid& b, double u) {
  if (!(u > 0.0)) return std::nullopt;
  return bisect(
      [&](double e) { return drag_on_resting_bead(law, b, e, u / e) - b.weight_on_drag(e); }, 0.2,
      0.999999);
}

std::optional<double> bed_velocity_at_porosity(const DragLaw& law, const BeadInFluid& b,
                                               double porosity) {
  const double weight = b.weight_on_drag(porosity);
  return bisect(
      [&](double u) { return drag_on_resting_bead(law, b, porosity, u / porosity) - weight; },
      1e-12, 100.0);
}

std::optional<double> terminal_velocity(const DragLaw& law, const BeadInFluid& b) {
  const double weight = b.buoyant_weight();
  return bisect([&](double v) { return drag_on_resting_bead(law, b, 1.0, v) - weight; }, 1e-9,
                100.0);
}

}  // namespace coflux::dem
