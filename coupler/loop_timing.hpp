#pragma once
// Where the coupled loop's wall time goes (bench/coupling_overhead), for coupler.json: waiting for
// the nodes' step, recording, checkpointing, and the nodes' solver time on the step's critical
// path. When they advance at once (explicit, one_way) that is the DEM's exchange (its fluid forces,
// which the fluid's step needs first) and then the longer of the fluid's step and the rest of the
// DEM's; in the semi-implicit scheme, where they take turns, the sum of the two.
#include <algorithm>
#include <map>

#include "msgs/messages.hpp"

namespace coflux::coupler {

struct LoopTiming {
  explicit LoopTiming(bool takes_turns) : semi_implicit(takes_turns) {}

  // A step's reports start.
  void begin_step() {
    step_solver_s.clear();
    step_exchange_s.clear();
  }
  // A node reported its step, with its cumulative solver time and that time's exchange part.
  void node_stepped(msgs::Role role, double cum_solver_s, double cum_exchange_s) {
    step_solver_s[role] = cum_solver_s - solver_s[role];
    solver_s[role] = cum_solver_s;
    step_exchange_s[role] = cum_exchange_s - exchange_solver_s[role];
    exchange_solver_s[role] = cum_exchange_s;
  }
  // Both nodes reported: the step's critical path counts.
  void end_step() {
    const double f = step_solver_s[msgs::Role::fluid], d = step_solver_s[msgs::Role::dem];
    const double x = step_exchange_s[msgs::Role::dem];  // the fluid's step starts once this is done
    solver_critical_s += semi_implicit ? f + d : std::max(x + f, d);
  }

  bool semi_implicit;
  double loop_s = 0, wait_s = 0, record_s = 0, checkpoint_s = 0, solver_critical_s = 0;
  double record_drain_s = 0;  // the part of record_s after the last step: the record's tail
  // The nodes' cumulative solver time and its exchange part, as last reported.
  std::map<msgs::Role, double> solver_s, exchange_solver_s;

 private:
  // The current step's share of each, per node.
  std::map<msgs::Role, double> step_solver_s, step_exchange_s;
};

}  // namespace coflux::coupler
