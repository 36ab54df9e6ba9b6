#pragma once
// run.xdmf: an XDMF 2 description of run.h5 so that ParaView (or VisIt) opens the record as two
// time series: the fields on the coupling grid (3DCoRectMesh, one value per cell) and the
// particles (Polyvertex points carrying velocity and diameter). Each time step selects its row of
// the [S, ...] datasets with a HyperSlab, so nothing is copied out of run.h5.
#include <cstdint>
#include <string>
#include <vector>

#include "common/grid.hpp"

namespace coflux::coupler {

struct XdmfRecord {
  std::string h5_name;  // run.h5, relative to the .xdmf file
  Grid grid;
  std::vector<double> times;  // t_k of each recorded row
  uint64_t particles = 0;     // 0: the record has no particle snapshots; else a row's width
  std::vector<uint64_t> particle_counts;  // particles in each row (the first ones of the row)
  std::vector<double> particle_times;     // t_k of each snapshot row (their own cadence)
  // Bytes per value of the particle datasets: 4 (msgs/coflux.idl), 8 in records written before.
  int particle_precision = 4;
  // The optional field arrays the run's exchange carried (common/exchanged_fields.hpp).
  bool pressure_gradient = true, implicit_drag = true;
  // /grid/open_share, one value per cell for the whole run: the column's mask.
  bool open_share = false;
  // /particles/id and spin (protocol 4), and fluid_force when the particle side gave it.
  bool particle_ids = false, particle_fluid_force = false;
};

std::string xdmf_text(const XdmfRecord& r);
// Writes xdmf_text(r) to `path` through a temporary file and a rename, so a reader never sees
// half a file.
void write_xdmf_file(const std::string& path, const XdmfRecord& r);

}  // namespace coflux::coupler
