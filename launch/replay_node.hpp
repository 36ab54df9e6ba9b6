#pragma once
// replay_node stands in for fluid_node or dem_node on the bus: it publishes what that side
// published in a recorded run, step by step in lockstep with a live coupler and the live other
// node, and reports the impulses that side reported, so the coupler's audit runs as it did. With
// verification it compares every sample the live node sends with the record, bit for bit: the
// solvers are deterministic, so a live node fed the recorded inputs must reproduce its own
// recorded outputs exactly.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "common/scene.hpp"
#include "launch/recording.hpp"
#include "msgs/bus.hpp"
#include "runtime/node_link.hpp"

namespace coflux::launch {

struct FirstDifference {
  uint64_t step = 0;
  std::string field;
  size_t index = 0;
  double live = 0, recorded = 0;
};

class ReplayNode {
 public:
  // `as` is the side replayed: msgs::Role::fluid or msgs::Role::dem.
  ReplayNode(msgs::Bus& bus, const scene::Scene& scene, const Recording& rec, msgs::Role as);
  void run();
  // What the comparison found: steps compared and the first difference, if any.
  nlohmann::json verdict() const;

 private:
  template <class Live>
  void compare(uint64_t k, const Live& live, const Live& recorded);
  void note(uint64_t k, const std::string& field, const std::vector<double>& live,
            const std::vector<double>& rec);
  // The replayed side's loop, on the participant library as every side's.
  void run_as_fluid(msgs::Bus& bus);
  void run_as_dem(msgs::Bus& bus);
  void check_recorded(uint64_t k) const;

  const scene::Scene& scene_;
  const Recording& rec_;
  msgs::Role as_;
  msgs::Bus& bus_;
  uint64_t compared_ = 0;
  std::optional<FirstDifference> first_;
};

}  // namespace coflux::launch
