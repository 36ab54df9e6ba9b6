#pragma once
// The coupler owns the clock. It publishes the scene, refuses to start nodes whose grid or scene
// differ from its own, releases each coupling step, audits and enforces Newton's third law on the
// exchanged momentum, and ends the run with an error naming the node when one fails or dies.
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "common/scene.hpp"
#include "coupler/balance_audit.hpp"
#include "coupler/recorder.hpp"
#include "msgs/bus.hpp"

namespace coflux::coupler {

struct CouplerOptions {
  std::string out_dir;    // where coupler.json and the record (run.h5, run.xdmf) go; empty: nowhere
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
  void step(uint64_t k, double t, double dt, const Eigen::Vector3d& source,
            Eigen::Vector3d& on_particles, Eigen::Vector3d& on_fluid);
  // Takes the exchanged samples the record needs, validated like the nodes do.
  void take_fields(uint64_t k);
  bool have_fields(uint64_t k) const;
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
  msgs::Publisher<msgs::Scene> scene_out_;
  msgs::Publisher<msgs::StepCommand> commands_;
  msgs::Publisher<msgs::Balance> balance_out_;
  msgs::Subscriber<msgs::NodeStatus> status_in_;
  std::map<uint64_t, msgs::Role> instance_role_;
  std::map<msgs::Role, nlohmann::json> reports_;
  std::map<msgs::Role, double> node_wall_;
  std::string scheme_;
  BalanceAudit audit_;
  // The record; absent without --out or with output.record_every = 0.
  std::unique_ptr<Recorder> recorder_;
  std::unique_ptr<msgs::Subscriber<msgs::FluidFields>> fluid_in_;
  std::unique_ptr<msgs::Subscriber<msgs::ParticleFields>> particles_in_;
  std::unique_ptr<msgs::Subscriber<msgs::ParticleSnapshot>> snapshots_in_;
  std::map<uint64_t, msgs::FluidFields> fluid_by_step_;
  std::map<uint64_t, msgs::ParticleFields> particles_by_step_;
  std::map<uint64_t, msgs::ParticleSnapshot> snapshot_by_step_;
  uint64_t steps_done_ = 0;
  double sim_time_ = 0.0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_progress_{};
};

}  // namespace coflux::coupler
