#pragma once
// The coupler owns the clock. It publishes the scene, refuses to start nodes whose grid or scene
// differ from its own, releases each coupling step, audits and enforces Newton's third law on the
// exchanged momentum, and ends the run with an error naming the node when one fails or dies.
// Its parts: the step protocol (step_protocol.hpp) with the nodes' liveness (node_liveness.hpp),
// the record's pace (record_pacing.hpp), the progress lines (progress_report.hpp) and coupler.json
// (run_summary.hpp); this class runs the loop, the audit and the checkpoints.
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "common/h5/checkpoint_file.hpp"
#include "common/scene.hpp"
#include "coupler/balance_audit.hpp"
#include "coupler/loop_timing.hpp"
#include "coupler/progress_report.hpp"
#include "coupler/record_pacing.hpp"
#include "coupler/run_failure.hpp"
#include "coupler/step_protocol.hpp"
#include "msgs/bus.hpp"

namespace coflux::coupler {

struct CouplerOptions {
  std::string out_dir;    // where coupler.json and the record (run.h5, run.xdmf) go; empty: nowhere
  bool progress = false;  // progress lines on stdout for the launcher
  std::string checkpoint_dir;  // empty: OUT_DIR/checkpoints
  std::string resume;          // a checkpoint folder (.../step_<K>) to continue from
  // The audit reports and hands nothing back, and never ends the run: a replay whose live side
  // was changed (coflux replay --set), where the recorded side cannot answer the live one.
  bool audit_only = false;
};

class Coupler {
 public:
  Coupler(msgs::Bus& bus, const scene::Scene& scene, CouplerOptions options);
  // Runs the whole co-simulation; returns 0 on success. Writes coupler.json either way.
  int run();

 private:
  // Ends the run (RunFailure) when the audit's last interval or its cumulative exchange is beyond
  // coupling.balance_tolerance, naming the step and the impulses.
  void check_balance(uint64_t k) const;
  void write_checkpoint_file(uint64_t k, double t);
  // Until at most `left` done steps wait for their record, taking the nodes' statuses meanwhile.
  void wait_records(size_t left);
  void write_result(const std::string& status, const std::string& error);
  // The scene's checks against the nodes' reports (coupler/run_checks.hpp).
  nlohmann::json checks() const;

  msgs::Bus& bus_;
  const scene::Scene& scene_;
  CouplerOptions opt_;
  uint64_t grid_hash_;
  std::string scheme_;
  StepProtocol protocol_;
  BalanceAudit audit_;
  // The record; absent without --out or with output.record_every = 0.
  std::unique_ptr<RecordPacing> record_;
  uint64_t steps_done_ = 0;
  double sim_time_ = 0.0;
  // Checkpoints: the folder, every how many steps (0: never), the step this run starts at (not 0
  // when resumed) and the checkpoint it was resumed from.
  std::string checkpoint_dir_;
  uint64_t checkpoint_every_ = 0, first_step_ = 0;
  std::optional<checkpoint::Contents> resumed_;
  uint64_t checkpoints_written_ = 0;
  LoopTiming timing_;
  ProgressReport progress_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace coflux::coupler
