#pragma once
// The coupler owns the clock. It publishes the scene, refuses to start nodes whose grid or scene
// differ from its own, releases each coupling step, audits and enforces Newton's third law on the
// exchanged momentum, and ends the run with an error naming the node when one fails or dies.
#include <deque>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "common/exchanged_fields.hpp"
#include "common/h5/checkpoint_file.hpp"
#include "common/scene.hpp"
#include "coupler/balance_audit.hpp"
#include "coupler/record_writer.hpp"
#include "msgs/bus.hpp"
#include "runtime/local_process.hpp"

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

class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Coupler {
 public:
  Coupler(msgs::Bus& bus, const scene::Scene& scene, CouplerOptions options);
  // Runs the whole co-simulation; returns 0 on success. Writes coupler.json either way.
  int run();

 private:
  void handshake();
  // Stops both nodes, including one that matches the command topic within the next 2 s, and
  // throws RunFailure(why).
  [[noreturn]] void refuse(const std::string& why);
  // Sends step k's command (checkpoint: asking both nodes for a checkpoint first).
  void release(uint64_t k, double t, double dt, const Eigen::Vector3d& source, bool checkpoint);
  // Until both nodes have reported step k and its fields for the record are in.
  BalanceAudit::Interval await(uint64_t k);
  // Ends the run (RunFailure) when the audit's last interval or its cumulative exchange is beyond
  // coupling.balance_tolerance, naming the step and the impulses.
  void check_balance(uint64_t k) const;
  void write_checkpoint_file(uint64_t k, double t);
  // Takes the nodes' copies of the recorded samples, validated like the nodes do: of a step the
  // record still waits for, up to the one after the last step done.
  void take_fields();
  bool have_fields(uint64_t k) const;
  // Hands every pending step whose fields are in, in order, to the record.
  void flush_records();
  // Until at most `left` steps wait for their fields; a node that died meanwhile fails the run,
  // fields missing past the step deadline too.
  void wait_records(size_t left);
  void record(uint64_t k, const msgs::Balance& b);
  void finish();
  void stop_nodes(uint64_t k);
  // Takes NodeStatus samples; fails the run on an error state or a node whose liveliness lapsed.
  std::vector<msgs::NodeStatus> take_status();
  void progress(uint64_t k, uint64_t n, double t, bool last);
  void write_result(const std::string& status, const std::string& error);

  msgs::Bus& bus_;
  const scene::Scene& scene_;
  CouplerOptions opt_;
  uint64_t grid_hash_;
  uint32_t grid_cells_;
  ExchangedFields exchanged_;  // which optional arrays the fields samples carry
  msgs::Publisher<msgs::Scene> scene_out_;
  msgs::Publisher<msgs::StepCommand> commands_;
  msgs::Publisher<msgs::Balance> balance_out_;
  msgs::Subscriber<msgs::NodeStatus> status_in_;
  std::map<uint64_t, msgs::Role> instance_role_;
  // A node on a loaded machine can miss its 0.5 s DDS lease and come back. Its lapse counts as a
  // death once it has lasted kNodeGrace: a killed node is still named within lease + grace, about
  // 1.3 s, inside the 2 s the issue allows; a node that reported an error says why instead.
  static constexpr std::chrono::milliseconds kNodeGrace{800}, kLapseSettle{100};
  std::map<msgs::Role, std::chrono::steady_clock::time_point> lapsed_since_;
  // Each node's host and pid, from its status: a lapse of a node on this host is judged by its
  // process (runtime/local_process.hpp).
  std::map<msgs::Role, std::pair<std::string, int>> node_process_;
  std::string host_ = runtime::this_host();
  // While the nodes step, a node process on this host that is gone is dead whatever DDS says: it
  // is looked up every kProcessCheck and named once it has been gone for kProcessGrace (time
  // for an error status written just before a failing node exits to arrive first). This does
  // not wait for a lapse to reach the status reader, which under load has once not come.
  bool watch_processes_ = false;
  static constexpr std::chrono::milliseconds kProcessCheck{200}, kProcessGrace{500};
  std::chrono::steady_clock::time_point processes_checked_{};
  std::map<msgs::Role, std::chrono::steady_clock::time_point> gone_since_;
  void check_local_processes(std::chrono::steady_clock::time_point now);
  std::map<msgs::Role, nlohmann::json> reports_;
  std::map<msgs::Role, double> node_wall_;
  std::string scheme_;
  BalanceAudit audit_;
  // The record, written on its own thread; absent without --out or with output.record_every = 0.
  std::unique_ptr<RecordWriter> record_;
  std::unique_ptr<msgs::Subscriber<msgs::FluidFields>> fluid_in_;
  std::unique_ptr<msgs::Subscriber<msgs::ParticleFields>> particles_in_;
  std::unique_ptr<msgs::Subscriber<msgs::ParticleSnapshot>> snapshots_in_;
  std::map<uint64_t, msgs::FluidFields> fluid_by_step_;
  std::map<uint64_t, msgs::ParticleFields> particles_by_step_;
  std::map<uint64_t, msgs::ParticleSnapshot> snapshot_by_step_;
  // Steps done whose record waits for the nodes' copies of their fields, which the nodes send
  // after the peer has its own: the next step is released without them, and the record follows
  // at most kRecordLag steps behind.
  struct PendingRecord {
    uint64_t step;
    msgs::Balance balance;
  };
  std::deque<PendingRecord> pending_;
  static constexpr size_t kRecordLag = 8;
  // Statuses taken while waiting for the record, for the next await().
  std::vector<msgs::NodeStatus> status_backlog_;
  uint64_t steps_done_ = 0;
  double sim_time_ = 0.0;
  // Checkpoints: the folder, every how many steps (0: never), the step this run starts at (not 0
  // when resumed) and the checkpoint it was resumed from.
  std::string checkpoint_dir_;
  uint64_t checkpoint_every_ = 0, first_step_ = 0;
  std::optional<checkpoint::Contents> resumed_;
  uint64_t checkpoints_written_ = 0;
  // Where the coupled loop's wall time goes (bench/coupling_overhead): waiting for the nodes'
  // step, recording, checkpointing, and the nodes' solver time on the step's critical path. When
  // they advance at once (explicit, one_way) that is the DEM's exchange (its fluid forces, which
  // the fluid's step needs first) and then the longer of the fluid's step and the rest of the
  // DEM's; in the semi-implicit scheme, where they take turns, the sum of the two.
  struct Timing {
    double loop_s = 0, wait_s = 0, record_s = 0, checkpoint_s = 0, solver_critical_s = 0;
    double record_drain_s = 0;  // the part of record_s after the last step: the record's tail
    // The nodes' cumulative solver time and its exchange part, as last reported.
    std::map<msgs::Role, double> solver_s, exchange_solver_s;
  } timing_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_progress_{};
};

}  // namespace coflux::coupler
