#include "dem_node/solver/check_references.hpp"

#include <numbers>
#include <optional>

#include "common/bed_correlations.hpp"
#include "common/reported_figure.hpp"
#include "dem_node/solver/drag_balance.hpp"
#include "dem_node/solver/drag_law.hpp"

namespace coflux::dem {

namespace {

using nlohmann::json;

// The porosities that bound random packings of equal spheres (docs/validation.md, "A poured
// bed"): random close packing (solid fraction 0.64) and the loosest packing that holds under
// gravity (0.555).
constexpr double kRandomClosePacking = 0.36, kRandomLoosePacking = 0.445;

// The bed's cross-section: the column's where there is one, else the domain's.
double bed_area(const scene::Scene& s) {
  if (s.has("walls.cylinder_radius")) {
    const double r = s.get_double("walls.cylinder_radius");
    return std::numbers::pi * r * r;
  }
  const auto lo = s.get_vec3("domain.lo"), hi = s.get_vec3("domain.hi");
  return (hi.x() - lo.x()) * (hi.y() - lo.y());
}

// The superficial velocity at the inlet at the end of the run, m/s.
std::optional<double> inlet_velocity(const scene::Scene& s) {
  if (s.has("fluid.inlet_table")) {
    const auto t = s.get_doubles("fluid.inlet_table");  // t0, U0, t1, U1, ...
    if (t.size() >= 2) return t.back();
  }
  if (s.has("fluid.inlet_velocity")) return s.get_double("fluid.inlet_velocity");
  return std::nullopt;
}

json value(std::optional<double> v, const char* unit, const std::string& what) {
  return {{"value", v ? json(*v) : json(nullptr)}, {"unit", unit}, {"what", what}};
}

}  // namespace

json check_references(const scene::Scene& s, const BedCount& bed, const json& metrics) {
  json out = json::object();
  const bool height = s.has("checks.bed_height") || s.has("checks.bed_height_uniform");
  const bool any = s.has("checks.pressure_drop") || s.has("checks.dp_fluidized") || height ||
                   s.has("checks.terminal_velocity") || s.has("checks.bed_core_porosity");
  if (!any) return out;
  const auto law = DragLawRegistry::instance().make(s.get_string("drag.law"), s);
  const BeadInFluid b = bead_in_fluid(s);
  const double area = bed_area(s), d = bed.diameter;
  const double solid = bed.solid_volume > 0
                           ? bed.solid_volume
                           : double(bed.particles) * std::numbers::pi * d * d * d / 6.0;

  const bool weight =
      (s.has("checks.pressure_drop") && s.get_string("checks.pressure_drop") == "buoyant_weight") ||
      s.has("checks.dp_fluidized");
  if (weight)
    out["buoyant_weight"] =
        value(solid * (b.particle_density - b.fluid_density) * b.gravity / area, "Pa",
              std::to_string(bed.particles) + " beads' buoyant weight over " +
                  std::to_string(area) + " m^2");
  if (s.has("checks.pressure_drop") && s.get_string("checks.pressure_drop") == "ergun") {
    std::optional<double> u = inlet_velocity(s);
    const auto eps = reported_figure(metrics, "bed_porosity", &u);
    const auto h = reported_figure(metrics, "bed_height", &u);
    if (eps && h && u)
      out["ergun"] =
          value(ergun_pressure_gradient(*eps, *u, d, b.fluid_density, b.viscosity) * *h, "Pa",
                "Ergun at the bed's porosity " + std::to_string(*eps) + " and height " +
                    std::to_string(*h) + " m, U = " + std::to_string(*u) + " m/s" +
                    (s.has("particles.diameters")
                         ? ", at the beads' Sauter mean diameter " + std::to_string(d) + " m"
                         : std::string()));
    else
      out["ergun"] = value(std::nullopt, "Pa",
                           "needs metrics bed_porosity and bed_height and an inlet velocity");
  }
  auto asks = [&](const char* reference) {
    for (const char* k : {"checks.bed_height", "checks.bed_height_uniform"})
      if (s.has(k) && s.get_string(k) == reference) return true;
    return false;
  };
  if (asks("poured_packing")) {
    if (s.has("walls.cylinder_radius")) {
      const double column = 2.0 * s.get_double("walls.cylinder_radius");
      const double eps = poured_packing_porosity(d, column);
      out["poured_packing"] =
          value(solid / (area * (1.0 - eps)), "m",
                std::to_string(bed.particles) + " beads poured into a column of D/d = " +
                    std::to_string(column / d) + ": Dixon's porosity " + std::to_string(eps));
    } else {
      out["poured_packing"] =
          value(std::nullopt, "m", "needs a column (walls.cylinder_radius), which the law is of");
    }
  }
  if (asks("drag_balance")) {
    std::optional<double> u = inlet_velocity(s);
    reported_figure(metrics, "bed_height", &u);
    const auto eps = u ? homogeneous_bed_porosity(*law, b, *u) : std::nullopt;
    out["drag_balance"] =
        eps ? value(solid / (area * (1.0 - *eps)), "m",
                    std::string(law->name()) + "'s 1-D bed at U = " + std::to_string(*u) +
                        " m/s: porosity " + std::to_string(*eps))
            : value(std::nullopt, "m",
                    u ? "no uniform bed at this velocity (packed below, carried out above)"
                      : "no inlet velocity");
  }
  if (s.has("checks.bed_core_porosity"))
    out["random_packing"] =
        value(0.5 * (kRandomClosePacking + kRandomLoosePacking), "",
              "equal spheres packed at random: porosity " + std::to_string(kRandomClosePacking) +
                  " (close) to " + std::to_string(kRandomLoosePacking) + " (loose), the middle");
  if (s.has("checks.terminal_velocity"))
    out["drag_law"] = value(terminal_velocity(*law, b), "m/s",
                            "one bead settling alone under " + std::string(law->name()));
  return out;
}

void add_check_references(json& report, const scene::Scene& s) {
  const json counters = report.value("counters", json::object());
  // The bed's own sizes where the side counts them (dem_node), else the scene's one size.
  const json refs =
      check_references(s,
                       {counters.value("particles", size_t(0)),
                        counters.value("sauter_diameter", s.get_double("particles.diameter")),
                        counters.value("solid_volume", 0.0)},
                       report.value("metrics", json::object()));
  if (!refs.empty()) report["references"] = refs;
}

}  // namespace coflux::dem
