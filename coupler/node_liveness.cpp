// How the coupler tells a node that lapsed from one that died (node_liveness.hpp).
#include "coupler/node_liveness.hpp"

#include <algorithm>

#include "coupler/run_failure.hpp"
#include "runtime/local_process.hpp"

namespace coflux::coupler {

using msgs::Role;

NodeLiveness::NodeLiveness() : host_(runtime::this_host()) {}

void NodeLiveness::lost_writer(uint64_t instance, Clock::time_point now) {
  auto it = instance_role_.find(instance);
  if (it != instance_role_.end() && !has_finished(it->second))
    lapsed_since_.emplace(it->second, now);
}

void NodeLiveness::wrote(uint64_t instance, const msgs::NodeStatus& status, bool instance_alive,
                         Clock::time_point now) {
  instance_role_[instance] = status.role;
  node_process_[status.role] = {status.host, status.pid};
  lapsed_since_.erase(status.role);  // it wrote: whatever lapsed is back
  // ...unless its writer lapsed while this sample was still unread (a coupler busy for longer
  // than the lease): then the sample carries the lapse, and no invalid sample follows.
  if (!instance_alive && !has_finished(status.role)) lapsed_since_.emplace(status.role, now);
}

void NodeLiveness::check_local_processes(Clock::time_point now) {
  if (now - processes_checked_ < kProcessCheck) return;
  processes_checked_ = now;
  for (const auto& [role, proc] : node_process_) {
    if (has_finished(role) || host_.empty() || proc.first != host_) continue;
    if (runtime::local_process_state(proc.second) != runtime::ProcessState::gone) {
      gone_since_.erase(role);
      continue;
    }
    const auto since = gone_since_.emplace(role, now).first->second;
    if (now - since > kProcessGrace)
      throw RunFailure(std::string(msgs::role_name(role)) + " died: process " +
                       std::to_string(proc.second) + " is gone (killed or crashed?)");
  }
}

void NodeLiveness::check(Clock::time_point now,
                         const msgs::Subscriber<msgs::NodeStatus>& status_in) {
  if (watch_processes_) check_local_processes(now);
  if (lapsed_since_.empty()) return;
  // Every node's writer alive again: the lapse was a stall, not a death. Asked only once every
  // lapse is kLapseSettle old: Cyclone marks the lapsed instance (the invalid sample) before it
  // lowers the reader's count of alive writers, so a count read at once can still hold the
  // lapsed writer, and a stopped node would be taken for a stall and never named.
  const bool settled = std::all_of(lapsed_since_.begin(), lapsed_since_.end(),
                                   [&](const auto& l) { return now - l.second >= kLapseSettle; });
  if (settled && status_in.alive_writers() >= instance_role_.size()) lapsed_since_.clear();
  for (const auto& [role, since] : lapsed_since_) {
    if (now - since <= kNodeGrace || has_finished(role)) continue;
    const char* who = msgs::role_name(role);
    const auto proc = node_process_.find(role);
    if (proc != node_process_.end() && !host_.empty() && proc->second.first == host_) {
      // On this host the kernel knows better than the lease: a starved node runs on (a stuck
      // one meets the step deadline), a stopped or dead one is named now.
      const int pid = proc->second.second;
      switch (runtime::local_process_state(pid)) {
        case runtime::ProcessState::running:
          continue;
        case runtime::ProcessState::stopped:
          throw RunFailure(std::string(who) + " is stopped (process " + std::to_string(pid) +
                           " in state T, by SIGSTOP or a debugger) and its DDS liveliness "
                           "lapsed");
        case runtime::ProcessState::gone:
          throw RunFailure(std::string(who) + " died: process " + std::to_string(pid) +
                           " is gone and its DDS liveliness lapsed (killed or crashed?)");
      }
    }
    throw RunFailure(std::string(who) +
                     " died: its DDS liveliness lapsed and did not come back (process killed "
                     "or crashed?)");
  }
}

}  // namespace coflux::coupler
