#pragma once
// The contact pipeline, built only when the scene names a contact model (contacts.model other than
// "none"): the neighbour list, the walls, the per-contact tangential histories and the model that
// turns each overlap into a force. It is the only DEM effect that asks for a neighbour search, so a
// scene without contacts never runs one.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "common/grid.hpp"
#include "dem_node/solver/contact_model.hpp"
#include "dem_node/solver/effect.hpp"
#include "dem_node/solver/neighbour_list.hpp"
#include "dem_node/solver/walls.hpp"

namespace coflux::dem {

// The explicit step must resolve the shortest collision: h <= kMaxStepFraction * t_contact.
inline constexpr double kMaxStepFraction = 0.1;

class Contacts final : public Effect {
 public:
  Contacts(const scene::Scene& s, const Grid& g);
  const char* name() const override { return "contacts"; }
  unsigned hooks() const override { return kContact; }
  unsigned needs() const override { return kNeedNeighbours; }

  void add_contact_force(const Particles& p, Forces& f, double h) override;
  void renumber(const std::vector<uint32_t>& new_index) override;

  const ContactModel& model() const { return *model_; }
  const std::vector<Wall>& walls() const { return walls_; }
  // Work counters for the report: contacts found (summed over substeps), neighbour rebuilds, ...
  nlohmann::json counters_json() const;
  uint64_t neighbour_rebuilds() const { return list_.rebuilds(); }
  uint64_t touching_pairs() const { return contacts_now_; }       // at the last substep
  uint64_t touching_walls() const { return wall_contacts_now_; }  // at the last substep
  void save_state(StateBlock& s, const std::string& prefix) const override;
  void load_state(const StateBlock& s, const std::string& prefix) override;

 private:
  std::unique_ptr<ContactModel> model_;
  std::vector<Wall> walls_;
  PeriodicBox box_;
  NeighbourList list_;
  // Rebuilt with the list: for each particle, its pairs (k << 1 | 1 if it is the pair's second),
  // ascending in k.
  void index_pairs(size_t n);

  std::vector<Eigen::Vector3d> wall_shear_;  // particle i, wall w at i * walls + w
  // Per-pair results (force on first, n x F_t): with rolling friction those of every pair, then
  // gathered per particle over its own pairs in ascending order (no races, and the sum order, hence
  // the result, does not depend on the thread count); otherwise only those of the crossing pairs.
  std::vector<PairResult> pair_;
  // Rolling friction (contacts.rolling_friction, wall_rolling_friction): the pair's rolling
  // torque on its first (its opposite on the second), computed only when mu_r > 0.
  double rolling_mu_ = 0.0, wall_rolling_mu_ = 0.0;
  std::vector<double> prx_, pry_, prz_;
  // Touching pairs and walls of each particle this substep, which divide the rolling torque's cap
  // (contacts.cpp), counted only when rolling friction is on.
  std::vector<uint32_t> coordination_;
  void count_coordination(const Particles& p);
  void rolling_torques(const Particles& p, size_t begin, size_t end, double h);
  std::vector<uint32_t> incident_start_, incident_;
  uint64_t indexed_rebuild_ = UINT64_MAX;
  // The pass that scatters each pair's force as it goes (no rolling friction), on `threads`
  // threads with the same bits on any count (contacts.cpp). Planned at each list rebuild: the
  // particle range and pair block of each thread, and the pairs crossing from one range to the
  // next, computed first (deferred_[k] = 1) and grouped by the range of their second.
  uint64_t scatter_pairs(const Particles& p, Forces& f, double h, size_t threads);
  void plan_scatter(size_t n, size_t threads);
  std::vector<uint32_t> range_start_, block_start_, crossing_, from_below_start_, from_below_;
  std::vector<uint8_t> deferred_;
  uint64_t planned_rebuild_ = UINT64_MAX;
  size_t planned_threads_ = 0;
  uint64_t contacts_found_ = 0, wall_contacts_found_ = 0, pairs_checked_ = 0;
  uint64_t contacts_now_ = 0, wall_contacts_now_ = 0;
};

// Refuses (scene.fail on dem.substeps) a DEM step coupling.interval / dem.substeps above
// kMaxStepFraction of the shortest contact time of the scene's model, stating the limit. Does
// nothing when contacts.model is "none".
void check_contact_step(const scene::Scene& s);

}  // namespace coflux::dem
