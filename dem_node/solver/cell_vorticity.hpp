#pragma once
// The fluid's vorticity w = curl u at the cell centres of the coupling grid, from the cell-centred
// velocity the fluid publishes: central differences inside, one-sided at a non-periodic domain
// face, wrapped across a periodic one. Second order where the field is smooth; exact for a
// linear field. The Saffman lift is the only effect that needs it, so only it pays for it.
#include <vector>

#include "common/grid.hpp"
#include "dem_node/solver/periodic_box.hpp"

namespace coflux::dem {

// velocity: 3 per cell (x, y, z), flattened as the grid; out: the same layout, resized.
void cell_vorticity(const Grid& g, const PeriodicBox& box, const double* velocity,
                    std::vector<double>& out);

}  // namespace coflux::dem
