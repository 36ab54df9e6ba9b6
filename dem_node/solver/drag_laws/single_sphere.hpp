#pragma once
// The single-sphere drag coefficients the porosity-corrected laws build on, each as C_D |slip|,
// which stays finite as the slip goes to zero (drag_law.hpp writes every law as a coefficient of
// the slip). Re = eps rho_f d |u_f - v| / mu_f, the Reynolds number of the superficial slip
// (docs/reference.md, "Drag laws").
#include <cmath>

#include "dem_node/solver/drag_law.hpp"

namespace coflux::dem {

// Schiller & Naumann: C_D = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above.
inline double schiller_naumann_cd_slip(const DragInput& in) {
  const double re = in.porosity * in.density * in.diameter * in.slip / in.viscosity;
  return re < 1000.0 ? 24.0 * in.viscosity / (in.porosity * in.density * in.diameter) *
                           (1.0 + 0.15 * std::pow(re, 0.687))
                     : 0.44 * in.slip;
}

// Dallavalle: C_D = (0.63 + 4.8 / sqrt(Re))^2, so C_D |slip| = (0.63 sqrt|slip| +
// 4.8 sqrt(mu / (eps rho d)))^2.
inline double dallavalle_cd_slip(const DragInput& in) {
  const double root = 0.63 * std::sqrt(in.slip) +
                      4.8 * std::sqrt(in.viscosity / (in.porosity * in.density * in.diameter));
  return root * root;
}

}  // namespace coflux::dem
