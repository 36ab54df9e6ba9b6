#pragma once
// The coupler's account of a run, OUT_DIR/coupler.json, written when the run ends, well or not:
// its status and error, the steps done, the momentum balance, the record and the checkpoints,
// where the loop's wall time went, and the nodes' own reports (their metrics, effects, counters).
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "coupler/balance_audit.hpp"
#include "coupler/loop_timing.hpp"
#include "msgs/messages.hpp"

namespace coflux::coupler {

struct RunSummary {
  struct Record {
    std::string file;
    uint64_t every;
    double thread_busy_s;
  };
  struct Checkpoints {
    uint64_t every;
    std::string dir;
    uint64_t written;
    std::optional<std::string> resumed_from;
    uint64_t first_step;
  };

  std::string scene, scene_file, run_id, status, error, scheme;
  uint64_t steps;
  double sim_time;
  double coupler_wall_s;
  const std::map<msgs::Role, double>& node_wall;
  const BalanceAudit& audit;
  std::optional<Record> record;  // absent when the run kept none
  Checkpoints checkpoints;
  const LoopTiming& timing;
  uint64_t wakeups;  // the coupler's, from its bus
  const std::map<msgs::Role, nlohmann::json>& reports;
  // The run's verdict (coupler/run_checks.hpp); an empty array when the scene asks none.
  nlohmann::json checks;
  // Samples the coupler refused (docs/protocol.md "Who may write").
  struct Refused {
    uint64_t foreign_writer = 0, malformed = 0;
  } refused;

  nlohmann::json to_json() const;
  // Writes OUT_DIR/coupler.json; logs an error when it cannot.
  void write(const std::string& out_dir) const;
};

}  // namespace coflux::coupler
