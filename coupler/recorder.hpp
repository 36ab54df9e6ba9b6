#pragma once
// The run record (docs/running.md "What a run writes"): every exchanged field at every recorded
// step, the momentum balance of every step, the scene and the grid, the particle snapshots, in
// run.h5 (layout in record_layout.hpp), with run.xdmf beside it for ParaView. Like rosbag2, it
// stores what went over the bus without interpreting it; the coupler hands it samples it has
// validated.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/grid.hpp"
#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"
#include "common/record_cadence.hpp"
#include "common/scene.hpp"
#include "common/state_block.hpp"
#include "coupler/vtk_writer.hpp"
#include "coupler/xdmf_writer.hpp"
#include "msgs/messages.hpp"

namespace coflux::coupler {

class Recorder {
 public:
  // Creates DIR/run.h5 (truncating an old one) and writes the scene and the grid. With `resume`
  // (a coupler checkpoint's state), opens the existing DIR/run.h5 instead and cuts every dataset
  // back to its length at the checkpoint, so the resumed run appends where the checkpoint was.
  Recorder(const std::string& out_dir, const scene::Scene& scene, const Grid& grid,
           const std::string& run_id, const StateBlock* resume = nullptr);

  // The length of every dataset, for a checkpoint taken before the next step is recorded.
  void save_state(StateBlock& s) const;

  uint64_t every() const { return every_; }
  bool records(uint64_t step) const { return every_ > 0 && step % every_ == 0; }
  // The record keeps step k's particle snapshot too (common/record_cadence.hpp).
  bool records_snapshot(uint64_t step) const { return cadence_.snapshot_at(step); }

  // Step k's exchanged samples (records(k) must hold); `snapshot` may be absent only when the DEM
  // side publishes none (a replayed DEM without snapshots in its recording).
  void add_fields(const msgs::FluidFields& fluid, const msgs::ParticleFields& particles,
                  const msgs::ParticleSnapshot* snapshot);
  // Step k's balance, every step; then the file is flushed.
  void add_balance(const msgs::Balance& b);

  // Rewrites run.xdmf for the steps recorded so far, and adds to run.h5 the views it reads
  // (coupler/xdmf_writer.hpp).
  void write_xdmf();
  const std::string& path() const { return path_; }

 private:
  // Datasets by path ("/fields/fluid/velocity"); the particle ones are made at the first snapshot,
  // when the particle count is known.
  h5::Dataset& set(const std::string& path);
  // `bead_size`: the first particle's diameter, the value most of a diameter row holds.
  void create_particle_sets(uint64_t particles, double bead_size, bool fluid_force);
  void reopen(const scene::Scene& scene, const std::string& run_id, const StateBlock& resume);
  // The fluid's pressure of the step being recorded (FluidFields.pressure, possibly empty).
  void add_pressure(const std::vector<double>& pressure);
  // Recorded row `row`'s fields as datasets of their own, for run.xdmf (coupler/xdmf_writer.hpp),
  // made as the row is recorded so the end of a long run does not wait for them.
  void add_views(uint64_t row);
  // What the record holds, for run.xdmf: the name and the flags, not the rows.
  XdmfRecord xdmf_flags() const;

  std::string out_dir_, path_;
  Grid grid_;
  uint64_t every_;
  uint64_t inserted_beads_;  // insertion.count: the beads added while the run goes
  double bead_size_;         // particles.diameter, the diameter rows' common value
  RecordCadence cadence_;
  // run.xdmf's fields are shown at the recorded steps that are multiples of this: the snapshots'
  // cadence (the record's without snapshots), times the stride that keeps a run to at most
  // kMaxXdmfFrames frames. Each frame costs six virtual datasets, 2 to 3 ms to make.
  uint64_t frame_every_ = 1;
  std::vector<uint64_t> frame_rows_;  // the recorded rows shown
  // How the fields of every cell or particle are stored (output.compression). Deflate costs the
  // record thread much time on dense doubles (positions, velocities, the fluid's fields) for a
  // small gain in size, so only "all" deflates them. The sparse ones (porosity, solid velocity,
  // forces, beta, diameter) are mostly one value: the pieces of a row that hold only it are not
  // written (h5::Group::create_rows_double's `empty`), which costs nothing where deflating them
  // cost time too, and the rest deflates poorly.
  h5::Compression compression_;
  bool skip_empty_;
  std::optional<double> empty(double value) const {
    return skip_empty_ ? std::optional<double>(value) : std::nullopt;
  }
  h5::File file_;
  std::map<std::string, h5::Dataset> sets_;
  std::vector<double> recorded_times_;
  uint64_t particle_count_ = 0;
  bool particles_recorded_ = false;
  bool open_share_ = false;                // /grid/open_share: the column's mask
  std::vector<uint64_t> ids_;              // a snapshot's ids as the record stores them
  std::vector<uint64_t> recorded_counts_;  // particles in each recorded row
  std::vector<double> particle_times_;     // t_k of each snapshot row
  std::vector<float> pad_;                 // a short snapshot's row, padded
  std::vector<double> nan_row_;            // a step the fluid gave no pressure for
  std::optional<VtkWriter> vtk_;           // output.vtk_every > 0
};

}  // namespace coflux::coupler
