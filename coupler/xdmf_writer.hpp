#pragma once
// run.xdmf: an XDMF 3 description of run.h5 that ParaView (or VisIt) and meshio's
// TimeSeriesReader open: two time series, the particles (Polyvertex points carrying velocity,
// diameter, id, spin, fluid force) and the fields on the coupling grid (hexahedra, one value per
// cell). meshio reads only whole HDF5 datasets and the last temporal collection, so the fields
// come last, their mesh is /xdmf/mesh (points and hexahedra, written once), and each step's field
// is a virtual dataset /xdmf/steps/<s>/<name> that reads row s of the recorded [S, ...] dataset:
// nothing is copied out of the record. The fields are shown at the rows the recorder picks (the
// snapshots' steps, at most 200: coupler/recorder.hpp). The particles select their rows
// with a HyperSlab, which ParaView reads, at every snapshot.
#include <cstdint>
#include <string>
#include <vector>

#include "common/grid.hpp"
#include "common/h5/file.hpp"

namespace coflux::coupler {

struct XdmfRecord {
  std::string h5_name;  // run.h5, relative to the .xdmf file
  Grid grid;
  std::vector<double> times;  // t_k of each recorded row
  // The recorded rows the fields' series shows (each has its views in /xdmf/steps).
  std::vector<uint64_t> field_rows;
  uint64_t particles = 0;  // 0: the record has no particle snapshots; else a row's width
  std::vector<uint64_t> particle_counts;  // particles in each row (the first ones of the row)
  std::vector<double> particle_times;     // t_k of each snapshot row (their own cadence)
  // Bytes per value of the particle datasets: 4 (msgs/coflux.idl), 8 in records written before.
  int particle_precision = 4;
  // The optional field arrays the run's exchange carried (common/exchanged_fields.hpp).
  bool pressure_gradient = true, implicit_drag = true;
  // /fields/fluid/pressure: the fluid gave its pressure to the record.
  bool pressure = false;
  // /grid/open_share, one value per cell for the whole run: the column's mask.
  bool open_share = false;
  // /particles/id and spin (protocol 4), and fluid_force when the particle side gave it.
  bool particle_ids = false, particle_fluid_force = false;
};

// A cell field of the fields' series: its name in run.xdmf and the recorded dataset it views.
struct XdmfField {
  const char* name;
  const char* path;
  bool vector;
};
// The recorded fields the series shows, as the record's flags say.
std::vector<XdmfField> xdmf_fields(const XdmfRecord& r);

// /xdmf/mesh in `xdmf`: the grid's points ((nx+1)(ny+1)(nz+1) x 3, m) and hexahedra (cells x 8,
// VTK's corner order), in the cells' order (x fastest).
void write_xdmf_mesh(h5::Group& xdmf, const Grid& grid);

std::string xdmf_text(const XdmfRecord& r);
// Writes xdmf_text(r) to `path` through a temporary file and a rename, so a reader never sees
// half a file.
void write_xdmf_file(const std::string& path, const XdmfRecord& r);

}  // namespace coflux::coupler
