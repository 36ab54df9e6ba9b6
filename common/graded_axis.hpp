#pragma once
// A stretched grid axis for resolved flows (domain.core_lo, domain.core_hi, domain.core_cells):
// uniform cells inside the core, where the flow needs them (a sphere's boundary layer and near
// wake), and cells that grow geometrically away from it on each side, so that the far field costs
// few cells. The total is domain.cells exactly: each side's growth ratio is solved for, and the
// split of the outer cells between the two sides is the one with the gentlest growth. A ratio
// above kMaxGrowth is refused: the central differences of the fluid solver keep second order only
// while neighbouring cells differ by a few tens of per cent (Ferziger & Peric, 3rd ed., 3.3.4).
#include <string>
#include <vector>

namespace coflux {

inline constexpr double kMaxGrowth = 1.3;

struct GradedAxis {
  std::vector<double> faces;                // cells + 1 coordinates, from lo to hi, m
  double growth_lo = 1.0, growth_hi = 1.0;  // width ratio of neighbouring cells on each side
};

// Throws std::invalid_argument with what is wrong (the caller names the key).
GradedAxis graded_axis(double lo, double hi, double core_lo, double core_hi, int core_cells,
                       int cells);

}  // namespace coflux
