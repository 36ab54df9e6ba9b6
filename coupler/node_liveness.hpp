#pragma once
// Whether the nodes are still alive (docs/protocol.md, "Lost peers"): from the liveliness of their
// NodeStatus writers and, for a node on this host, from its process. Ends the run (RunFailure)
// naming a node that died or was stopped.
#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "msgs/bus.hpp"

namespace coflux::coupler {

class NodeLiveness {
 public:
  using Clock = std::chrono::steady_clock;

  NodeLiveness();

  // A NodeStatus instance lost its last writer (an invalid sample): the node's process is gone, or
  // starved of CPU past its lease; only a lapse that lasts (check) is taken as its death.
  void lost_writer(uint64_t instance, Clock::time_point now);
  // A status the node wrote on `instance`; `instance_alive` false: its writer lapsed while the
  // sample was still unread.
  void wrote(uint64_t instance, const msgs::NodeStatus& status, bool instance_alive,
             Clock::time_point now);
  // The node reported done: it now exits, and its lapse is no death.
  void node_finished(msgs::Role role) { finished_.insert(role); }
  // While the nodes step, a node process on this host that is gone is dead whatever DDS says.
  void watch_processes(bool on) { watch_processes_ = on; }

  // Throws RunFailure for a node whose process is gone, or whose lapse lasted past the grace;
  // `status_in` tells whether every node's writer is alive again.
  void check(Clock::time_point now, const msgs::Subscriber<msgs::NodeStatus>& status_in);

 private:
  bool has_finished(msgs::Role role) const { return finished_.count(role) > 0; }
  void check_local_processes(Clock::time_point now);

  std::map<uint64_t, msgs::Role> instance_role_;
  std::set<msgs::Role> finished_;
  // A node on a loaded machine can miss its DDS lease and come back. Its lapse counts as a death
  // once it has lasted kNodeGrace: long enough to ride out a stall, short enough that a killed
  // node is still named soon after its lease ends; a node that reported an error says why
  // instead.
  static constexpr std::chrono::milliseconds kNodeGrace{800}, kLapseSettle{100};
  std::map<msgs::Role, Clock::time_point> lapsed_since_;
  // Each node's host and pid, from its status: a lapse of a node on this host is judged by its
  // process (runtime/local_process.hpp).
  std::map<msgs::Role, std::pair<std::string, int>> node_process_;
  std::string host_;
  // A node process on this host is looked up every kProcessCheck and named once it has been gone
  // for kProcessGrace (time for an error status written just before a failing node exits to
  // arrive first). This does not wait for a lapse to reach the status reader, which under load
  // may never come.
  bool watch_processes_ = false;
  static constexpr std::chrono::milliseconds kProcessCheck{200}, kProcessGrace{500};
  Clock::time_point processes_checked_{};
  std::map<msgs::Role, Clock::time_point> gone_since_;
};

}  // namespace coflux::coupler
