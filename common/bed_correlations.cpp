#include "common/bed_correlations.hpp"

#include <cmath>

namespace coflux {

double ergun_pressure_gradient(double porosity, double u, double diameter, double fluid_density,
                               double viscosity) {
  const double solid = 1.0 - porosity, e3 = porosity * porosity * porosity;
  return 150.0 * viscosity * solid * solid * u / (e3 * diameter * diameter) +
         1.75 * fluid_density * solid * u * u / (e3 * diameter);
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

}  // namespace coflux
