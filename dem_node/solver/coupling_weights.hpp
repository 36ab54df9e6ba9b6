#pragma once
// How each particle is spread over the coupling grid (the porosity model). Stored as a sparse
// particle -> cells table (CSR) so that the cell sums and the interpolation of the fluid to the
// particles use the very same weights: then sum over cells of F_pf = -(sum of particle forces)
// to round-off, whatever the model.
#include <cstdint>
#include <vector>

#include "common/column_cells.hpp"
#include "common/grid.hpp"
#include "dem_node/solver/particles.hpp"

namespace coflux::dem {

struct CouplingWeights {
  std::vector<uint32_t> offset;  // particle i owns entries offset[i] .. offset[i+1]-1
  std::vector<uint32_t> cell;
  std::vector<double> weight;  // sums to 1 over a particle's entries inside the domain
};

// `centre`: the whole particle in the cell that holds its centre. Throws std::runtime_error
// naming the particle when one has left the domain.
void centre_weights(const Particles& p, const Grid& g, CouplingWeights& w);

// The weights with every entry in a cell the column masks spilled into the open cells that
// took its sliver (common/column_cells.hpp): a particle's weights still sum to 1, and the fluid
// sees all of its volume and force. `out` keeps its capacity from call to call.
void spill_into_column(const ColumnCells& column, const CouplingWeights& in, CouplingWeights& out);

}  // namespace coflux::dem
