#pragma once
// `coflux replay RUN.h5 --as fluid|dem [--out DIR] [--verify]`: a replay as a declaration (a
// recording and the side it stands in for). Runs the recorded scene with a live coupler and the
// live other node, replay_node in place of the recorded side, and writes DIR/summary.json (with
// the comparison under "replay") and DIR/run.h5, the record of the replay.
#include <string>
#include <vector>

namespace coflux::launch {

struct ReplayRequest {
  std::string recording;
  std::string as;       // "fluid" or "dem": the side the recording stands in for
  std::string out_dir;  // empty: runs/replay-<scene>-<date>-<time>
  bool verify = false;  // exit non-zero when a live field differs from the recording
  // --set for the live side (its own keys only: a replay cannot change the recorded side).
  std::vector<std::string> overrides;
  std::string dds_config;  // empty: the loopback configuration
  std::string bin_dir;
  bool quiet = false;
};

// 0: the replay ran (and, with verify, reproduced the recording bit for bit); 1: the run failed;
// 2: the recording or request is unusable; 3: verify found a difference.
int replay_run(const ReplayRequest& req);

}  // namespace coflux::launch
