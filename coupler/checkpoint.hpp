#pragma once
// The coupler's checkpoint (common/h5/checkpoint_file.hpp for the file): the momentum audit (its
// cumulative figures and the source it hands the fluid next) and the length of every dataset of
// run.h5 at the checkpoint. It is written last, once both nodes have reported the step for which
// they wrote theirs, so a folder with coupler.h5 in it is a complete checkpoint.
#include <string>

#include "common/h5/checkpoint_file.hpp"
#include "common/scene.hpp"
#include "coupler/balance_audit.hpp"
#include "coupler/recorder.hpp"

namespace coflux::coupler {

std::string write_checkpoint(const std::string& step_dir, const checkpoint::Header& header,
                             const BalanceAudit& audit, const Recorder* recorder);

// Reads STEP_DIR/coupler.h5 and checks it against the scene and grid of this run.
checkpoint::Contents read_checkpoint(const std::string& step_dir, const scene::Scene& scene,
                                     uint64_t grid_hash);

}  // namespace coflux::coupler
