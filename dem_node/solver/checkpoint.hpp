#pragma once
// dem_node's checkpoint (common/h5/checkpoint_file.hpp for the file): the particles, their spins,
// the contact springs and neighbour lists, the walls' springs and the work counters, between two
// coupling intervals. The solver classes expose their state through save_state/load_state, whose
// bodies live in checkpoint.cpp beside this.
#include <cstdint>
#include <string>

#include "common/scene.hpp"
#include "dem_node/solver/dem_solver.hpp"

namespace coflux::dem {

// Writes STEP_DIR/dem.h5 for the state after `step` coupling steps, at time `time`.
std::string write_checkpoint(const std::string& step_dir, const scene::Scene& scene,
                             const Grid& grid, const std::string& run_id, uint64_t step,
                             double time, const DemSolver& solver);

// Restores STEP_DIR/dem.h5 into `solver` (built from the same scene); returns the step to run next.
uint64_t restore_checkpoint(const std::string& step_dir, const scene::Scene& scene,
                            const Grid& grid, DemSolver& solver);

}  // namespace coflux::dem
