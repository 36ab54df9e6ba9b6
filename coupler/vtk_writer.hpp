#pragma once
// VTK files of a run on request (output.vtk_every = N): at every N-th step, RUN_DIR/vtk/ gets the
// fields on the coupling grid (fields_<k>.vtr, a RectilinearGrid on the cells' faces, one value
// per cell) and the particles (particles_<k>.vtp, PolyData points with id, diameter, velocity,
// spin and fluid force), and RUN_DIR/run.pvd lists them as ParaView's time series, one part each,
// as LIGGGHTS users get from `dump custom/vtk`. XML VTK with the arrays appended raw, little
// endian: ParaView, VisIt and meshio read it without HDF5. The series is rewritten atomically
// after every step it gains, so a run that dies leaves a readable one.
#include <cstdint>
#include <string>
#include <vector>

#include "common/grid.hpp"
#include "common/scene.hpp"
#include "msgs/messages.hpp"

namespace coflux::coupler {

class VtkWriter {
 public:
  // `open_share`: the column's mask, one value per cell, or empty without a column.
  VtkWriter(const std::string& out_dir, const scene::Scene& scene, const Grid& grid,
            std::vector<double> open_share);

  uint64_t every() const { return every_; }
  bool writes(uint64_t step) const { return every_ > 0 && step % every_ == 0; }
  // Step k's files (writes(k)); `snapshot` may be absent (a particle side without snapshots).
  void write(const msgs::FluidFields& fluid, const msgs::ParticleFields& particles,
             const msgs::ParticleSnapshot* snapshot);
  // The steps written so far, a resumed run's included (the series is read back from run.pvd).
  size_t steps_written() const { return series_.size(); }

 private:
  struct Entry {
    double time;
    std::string fields, particles;  // relative to RUN_DIR; particles empty when none
  };
  void write_series() const;

  std::string out_dir_;
  Grid grid_;
  std::vector<double> open_share_;
  uint64_t every_ = 0;
  std::vector<Entry> series_;
};

}  // namespace coflux::coupler
