#pragma once
// The coupler owns the clock. It publishes the scene, refuses to start nodes whose grid or scene
// differ from its own, releases each coupling step, audits and enforces Newton's third law on the
// exchanged momentum, and ends the run with an error naming the node when one fails or dies.
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "common/scene.hpp"
#include "coupler/balance_audit.hpp"
#include "msgs/bus.hpp"

namespace coflux::coupler {

struct CouplerOptions {
  std::string out_dir;    // where coupler.json goes; empty: nowhere
  bool progress = false;  // progress lines on stdout for the launcher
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
  void step(uint64_t k, double t, double dt, const Eigen::Vector3d& source, Eigen::Vector3d& on_particles,
            Eigen::Vector3d& on_fluid);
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
  msgs::Publisher<msgs::Scene> scene_out_;
  msgs::Publisher<msgs::StepCommand> commands_;
  msgs::Publisher<msgs::Balance> balance_out_;
  msgs::Subscriber<msgs::NodeStatus> status_in_;
  std::map<uint64_t, msgs::Role> instance_role_;
  std::map<msgs::Role, nlohmann::json> reports_;
  std::map<msgs::Role, double> node_wall_;
  BalanceAudit audit_;
  uint64_t steps_done_ = 0;
  double sim_time_ = 0.0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_progress_{};
};

}  // namespace coflux::coupler
