#include "fluid_node/solver/checkpoint.hpp"

#include <spdlog/spdlog.h>

#include "common/h5/checkpoint_file.hpp"
#include "common/state_block.hpp"

namespace coflux::fluid {

void FluidModel::save_state(StateBlock&) const {
  throw StateError(std::string("fluid model '") + name() + "' cannot write checkpoints");
}

void FluidModel::load_state(const StateBlock&) {
  throw StateError(std::string("fluid model '") + name() + "' cannot resume from checkpoints");
}

std::string write_checkpoint(const std::string& step_dir, const scene::Scene& scene,
                             const Grid& grid, const std::string& run_id, uint64_t step,
                             double time, const FluidModel& model, const PressureDropProbe& probe) {
  StateBlock s;
  model.save_state(s);
  probe.save_state(s);
  s.put_real("fluid.density", model.density());
  s.put_real("fluid.viscosity", model.viscosity());
  return checkpoint::write(
      step_dir, {"fluid", step, time, scene.hash(), grid.hash(), scene.canonical_text(), run_id},
      s);
}

uint64_t restore_checkpoint(const std::string& step_dir, const scene::Scene& scene,
                            const Grid& grid, FluidModel& model, PressureDropProbe& probe) {
  const std::string file = checkpoint::file_in(step_dir, "fluid");
  const auto c = checkpoint::read(file);
  checkpoint::check_matches(file, c.header, "fluid", scene.hash(), grid.hash());
  try {
    model.load_state(c.state);
    if (!probe.load_state(c.state))
      spdlog::warn(
          "{} holds no pressure-drop samples (written before checkpoints kept them): "
          "metrics.pressure_drop and v_mf average only the steps after step {}",
          file, c.header.step);
  } catch (const StateError& e) {
    throw StateError(file + ": " + e.what());
  }
  return c.header.step;
}

}  // namespace coflux::fluid
