#include "common/bed_correlations.hpp"

#include <cmath>
#include <limits>

namespace coflux {

double ergun_pressure_gradient(double porosity, double u, double diameter, double fluid_density,
                               double viscosity) {
  const double solid = 1.0 - porosity, e3 = porosity * porosity * porosity;
  return 150.0 * viscosity * solid * solid * u / (e3 * diameter * diameter) +
         1.75 * fluid_density * solid * u * u / (e3 * diameter);
}

double kozeny_carman_pressure_gradient(double porosity, double u, double diameter,
                                       double viscosity) {
  const double solid = 1.0 - porosity, e3 = porosity * porosity * porosity;
  return 180.0 * viscosity * solid * solid * u / (e3 * diameter * diameter);
}

double ergun_min_fluidization_velocity(double porosity, double diameter, double particle_density,
                                       double fluid_density, double viscosity, double gravity) {
  // a U^2 + b U = w, the positive root.
  const double solid = 1.0 - porosity, e3 = porosity * porosity * porosity;
  const double a = 1.75 * fluid_density * solid / (e3 * diameter);
  const double b = 150.0 * viscosity * solid * solid / (e3 * diameter * diameter);
  const double w = solid * (particle_density - fluid_density) * gravity;
  return 2.0 * w / (b + std::sqrt(b * b + 4.0 * a * w));
}

double kozeny_carman_min_fluidization_velocity(double porosity, double diameter,
                                               double particle_density, double fluid_density,
                                               double viscosity, double gravity) {
  const double solid = 1.0 - porosity;
  return solid * (particle_density - fluid_density) * gravity /
         kozeny_carman_pressure_gradient(porosity, 1.0, diameter, viscosity);
}

double poured_packing_porosity(double diameter, double column_diameter) {
  const double ratio = diameter / column_diameter;
  return 0.4 + 0.05 * ratio + 0.412 * ratio * ratio;
}

double richardson_zaki_exponent(double terminal_reynolds) {
  const double a = 0.1 * std::pow(terminal_reynolds, 0.9);
  return (5.1 + 2.7 * a) / (1.0 + a);
}

double richardson_zaki_intercept(double terminal_velocity, double diameter,
                                 double column_diameter) {
  if (!(column_diameter > 0.0)) return terminal_velocity;
  return std::pow(10.0, std::log10(terminal_velocity) - diameter / column_diameter);
}

double standard_drag_coefficient(double re) {
  if (!(re >= 0.01 && re <= 12000)) return std::numeric_limits<double>::quiet_NaN();
  const double w = std::log10(re);
  if (re < 20) return 24 / re * (1 + 0.1315 * std::pow(re, 0.82 - 0.05 * w));
  if (re < 260) return 24 / re * (1 + 0.1935 * std::pow(re, 0.6305));
  if (re < 1500) return std::pow(10.0, 1.6435 - 1.1242 * w + 0.1558 * w * w);
  return std::pow(10.0, -2.4571 + 2.5558 * w - 0.9295 * w * w + 0.1049 * w * w * w);
}

}  // namespace coflux
