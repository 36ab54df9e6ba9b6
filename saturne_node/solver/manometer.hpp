#pragma once
// The bed's pressure drop as a manometer reads it from code_Saturne's own pressure: the pressure at
// the inlet plane less that at the outlet plane (code_Saturne's pressure has the hydrostatic part
// removed), each plane's value the cell pressures next to it extrapolated linearly over half a
// cell, averaged over the cross-section. code_Saturne's gradient in a boundary cell is
// reconstructed with the boundary's value and holds half the bed's there (docs/saturne.md), so the
// cell gradient is not summed as fluid_node's probe does.
#include <vector>

#include "common/grid.hpp"

namespace coflux::saturne {

// pressure: 1 per cell, Pa; the grid's z_lo and z_hi faces the inlet and outlet; nz >= 2.
double manometer_pressure_drop(const Grid& g, const std::vector<double>& pressure);

}  // namespace coflux::saturne
