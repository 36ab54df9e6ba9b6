#pragma once
// Reads a run record (run.h5, layout in coupler/record_layout.hpp) back: the scene it ran, and
// the samples each side published at every step, as the bus carried them. Used by replay_node
// and `coflux replay`.
#include <cstdint>
#include <string>

#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"
#include "msgs/messages.hpp"

namespace coflux::launch {

class Recording {
 public:
  // Throws h5::Error for a file that is not a coflux record.
  explicit Recording(const std::string& path);

  const std::string& path() const { return path_; }
  std::string scene_text() const;  // canonical
  uint64_t scene_hash() const;
  std::string scheme() const;
  uint64_t record_every() const;
  uint64_t grid_hash() const;
  // Recorded rows (complete steps) and coupling steps with a balance.
  uint64_t rows() const;
  uint64_t balance_rows() const;
  bool has_particles() const;

  // Row `row`'s samples, their headers' step and time filled from the record (the caller sets
  // the run id and hashes of the run it publishes in).
  void fluid(uint64_t row, msgs::FluidFields& out) const;
  void particle_fields(uint64_t row, msgs::ParticleFields& out) const;
  void snapshot(uint64_t row, msgs::ParticleSnapshot& out) const;
  // The snapshot of coupling step `step` into `out`; false when the record kept none of it
  // (snapshots have their own cadence, output.snapshot_every).
  bool snapshot_of_step(uint64_t step, msgs::ParticleSnapshot& out) const;
  // The impulses each side reported for coupling step `step` (N s).
  msgs::AppliedImpulse impulse_fluid(uint64_t step) const;
  msgs::AppliedImpulse impulse_particles(uint64_t step) const;

 private:
  // Step and time of recorded row `row`, shared by every sample read back.
  void read_step(uint64_t row, msgs::Header& h) const;
  // `extent` cut to the complete_rows attribute's entry `which` (0 steps, 1 balance).
  uint64_t complete_rows(size_t which, uint64_t extent) const;
  // Row `step` of the 3-vector dataset /balance/`name`.
  msgs::Vec3 balance_row(const char* name, uint64_t step) const;

  std::string path_;
  h5::File file_;
};

}  // namespace coflux::launch
