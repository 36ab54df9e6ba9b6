#pragma once
// fluid_node's checkpoint (common/h5/checkpoint_file.hpp for the file): whatever state the fluid
// model exposes through FluidModel::save_state, between two coupling intervals, and the samples
// of the node's pressure-drop probe, which its averaged figures are taken from.
#include <cstdint>
#include <string>

#include "common/grid.hpp"
#include "common/scene.hpp"
#include "fluid_node/solver/fluid_model.hpp"
#include "fluid_node/solver/pressure_drop_probe.hpp"

namespace coflux::fluid {

// Writes STEP_DIR/fluid.h5 for the state after `step` coupling steps, at time `time`.
std::string write_checkpoint(const std::string& step_dir, const scene::Scene& scene,
                             const Grid& grid, const std::string& run_id, uint64_t step,
                             double time, const FluidModel& model, const PressureDropProbe& probe);

// Restores STEP_DIR/fluid.h5 into `model` and `probe` (built from the same scene); returns the
// step to run next.
uint64_t restore_checkpoint(const std::string& step_dir, const scene::Scene& scene,
                            const Grid& grid, FluidModel& model, PressureDropProbe& probe);

}  // namespace coflux::fluid
