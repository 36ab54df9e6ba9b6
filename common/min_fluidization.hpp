#pragma once
// Minimum fluidization velocity from a pressure-drop curve, as the paper and Kunii & Levenspiel
// take it: the packed bed's pressure drop grows in proportion to U (Darcy, at these Re), the
// fluidized bed's stays at its buoyant weight per area; v_mf is where the two lines cross. The
// split between packed and fluidized points is the one that fits the two lines best (least
// squares over every split), so no threshold has to be guessed.
#include <optional>
#include <vector>

namespace coflux {

struct CurvePoint {
  double velocity;       // superficial, m/s
  double pressure_drop;  // Pa
};

struct MinFluidization {
  double v_mf;          // m/s
  double dp_fluidized;  // the plateau, Pa
  double slope;         // packed-bed line, Pa s/m
  size_t packed_points;
};

// Needs at least two packed points with U > 0 and one fluidized point; nullopt otherwise.
std::optional<MinFluidization> min_fluidization(std::vector<CurvePoint> curve);

}  // namespace coflux
