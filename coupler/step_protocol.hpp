#pragma once
// The coupler's side of the step protocol (docs/protocol.md, "Handshake", "One coupling step",
// "Stop and finish"): it publishes the scene, greets the nodes until both are ready and refuses
// those whose protocol, scene, grid or first step differ from its own, releases each step, takes
// the nodes' statuses, publishes each step's Balance, and stops the nodes at the end.
#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/scene.hpp"
#include "coupler/balance_audit.hpp"
#include "coupler/loop_timing.hpp"
#include "coupler/node_liveness.hpp"
#include "msgs/bus.hpp"

namespace coflux::coupler {

// A scene key in seconds, as milliseconds.
std::chrono::milliseconds seconds_setting(const scene::Scene& s, const char* key);

class StepProtocol {
 public:
  StepProtocol(msgs::Bus& bus, const scene::Scene& scene, uint64_t grid_hash);

  // Publishes the scene: once every reader the nodes wait for before they say ready is there.
  void announce_scene();
  // Until both nodes are ready to start at `first_step` (time t); refuses them otherwise.
  void handshake(uint64_t first_step, double t);
  // Sends step k's command (checkpoint: asking both nodes for a checkpoint first).
  void release(uint64_t k, double t, double dt, const Eigen::Vector3d& source, bool checkpoint);
  // Until both nodes have reported step k; their solver times go to `timing`. `between` runs at
  // every look at the statuses.
  BalanceAudit::Interval await(uint64_t k, LoopTiming& timing,
                               const std::function<void()>& between);
  // Publishes step k's Balance, as the audit now stands, and returns it.
  msgs::Balance publish_balance(uint64_t k, double t, const BalanceAudit::Interval& got,
                                const BalanceAudit& audit);
  // Takes the statuses that arrived, for the next await().
  void hold_statuses();
  // While the nodes step, a node process on this host that is gone fails the run.
  void watch_processes(bool on) { liveness_.watch_processes(on); }
  // Tells the nodes to stop after step k (time t).
  void stop(uint64_t k, double t);
  // Stops the nodes after the last step and waits for their reports.
  void finish(uint64_t k, double t);

  // The nodes' final reports and wall times, as far as they came.
  const std::map<msgs::Role, nlohmann::json>& reports() const { return reports_; }
  const std::map<msgs::Role, double>& node_wall() const { return node_wall_; }
  // Each node's participant, as matched at the handshake: the only writer accepted from then on.
  const std::map<msgs::Role, msgs::ParticipantId>& node_participants() const {
    return participants_;
  }
  // NodeStatus samples refused: of writers that are not the run's nodes, and malformed ones.
  uint64_t refused_foreign() const { return status_in_.refused_writers(); }
  uint64_t refused_malformed() const { return refused_malformed_; }

 private:
  // Stops both nodes, including one that matches the command topic a moment later, and throws
  // RunFailure(why).
  [[noreturn]] void refuse(const std::string& why, uint64_t first_step, double t);
  // Takes NodeStatus samples; fails the run on an error state, a node whose liveliness lapsed
  // (NodeLiveness) or an interrupt.
  std::vector<msgs::NodeStatus> take_status();

  msgs::Bus& bus_;
  const scene::Scene& scene_;
  uint64_t grid_hash_;
  msgs::Publisher<msgs::Scene> scene_out_;
  msgs::Publisher<msgs::StepCommand> commands_;
  msgs::Publisher<msgs::Balance> balance_out_;
  msgs::Subscriber<msgs::NodeStatus> status_in_;
  NodeLiveness liveness_;
  // Statuses taken while waiting for something else (the record), for the next await().
  std::vector<msgs::NodeStatus> status_backlog_;
  std::map<msgs::Role, nlohmann::json> reports_;
  std::map<msgs::Role, double> node_wall_;
  std::map<msgs::Role, uint64_t> last_writer_;  // of each role's last status
  std::map<msgs::Role, msgs::ParticipantId> participants_;
  uint64_t refused_malformed_ = 0, refused_seen_ = 0;
};

}  // namespace coflux::coupler
