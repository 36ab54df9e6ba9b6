#pragma once
// One side's checkpoint as a self-describing HDF5 file (docs/protocol.md "Checkpoint"), written by
// fluid_node, dem_node and the coupler into RUN_DIR/checkpoints/step_<K>/<role>.h5:
//
//   /          attributes format ("coflux-checkpoint 2"), role ("fluid", "dem", "coupler"),
//              step K (u64: coupling steps done; the run continues with step K), time t_K (s),
//              scene_hash, grid_hash (u64), scene (canonical TOML), run_id (of the run that wrote
//              it), real_keys and count_keys (the state's f64 and u64 array names, one a
//              line), what (a sentence for a reader), checksum (u64: FNV-1a of the header and
//              every array, checked on every read)
//   /state/<key>  one 1-D dataset per state array (f64 or u64), e.g. /state/particles.x
//
// A file is written beside its final name and renamed into place after an fsync, so a process
// killed while writing leaves a *.tmp, never a truncated checkpoint under the final name.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/state_block.hpp"

namespace coflux::checkpoint {

inline constexpr const char* kFormat = "coflux-checkpoint 2";
inline const std::vector<std::string> kRoles{"fluid", "dem", "coupler"};

struct Header {
  std::string role;
  uint64_t step = 0;
  double time = 0.0;
  uint64_t scene_hash = 0;
  uint64_t grid_hash = 0;
  std::string scene_text;
  std::string run_id;
};

// "step_000000100": zero-padded so the folders sort by step.
std::string step_dir_name(uint64_t step);
// DIR/<role>.h5
std::string file_in(const std::string& step_dir, const std::string& role);

// Writes DIR/<header.role>.h5 atomically (DIR is created); returns its path.
std::string write(const std::string& step_dir, const Header& header, const StateBlock& state);

struct Contents {
  Header header;
  StateBlock state;
};
// Reads a checkpoint file; throws (h5::Error, StateError) naming the file when it is not one, or
// when what it holds does not give its checksum (a damaged file).
Contents read(const std::string& file);

// Refuses (StateError naming the file and what differs) a checkpoint of another role, scene or
// grid than the process that restores it.
void check_matches(const std::string& file, const Header& h, const std::string& role,
                   uint64_t scene_hash, uint64_t grid_hash);

// The checkpoints under ROOT (RUN_DIR/checkpoints) whose three files are all in place, by step
// ascending. A folder missing a file (a run killed while checkpointing) is left out.
std::vector<std::pair<uint64_t, std::string>> complete_checkpoints(const std::string& root);

// The newest complete checkpoint whose three files all read back intact (format, checksum, role
// and step); the reason each newer one was passed over goes to `skipped`.
std::optional<std::pair<uint64_t, std::string>> newest_intact_checkpoint(
    const std::string& root, std::vector<std::string>* skipped = nullptr);

}  // namespace coflux::checkpoint
