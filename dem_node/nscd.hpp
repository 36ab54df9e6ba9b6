#pragma once
// Hard spheres by Non-Smooth Contact Dynamics (contacts.model = "nscd"; Jean-Moreau, as in the
// paper). No contact force law and no stiffness: each substep, once the smooth forces have given
// the free velocities, the contact impulses are found by projected Gauss-Seidel sweeps so that
// every contact that would close within the step satisfies, with a the approach speed of the
// contact points along the normal (a^- before the impulses, a^+ after), P_n the normal and P_t
// the tangential impulse and s the tangential slip velocity:
//   at a new impact (a contact with no impulse in the previous step that closes within this one),
//   Newton's law in Moreau's form:      P_n >= 0,  a^+ + e a^- <= 0,  P_n (a^+ + e a^-) = 0;
//   at every other listed contact, of gap g, non-penetration at the end of the step:
//                                       P_n >= 0,  a^+ <= g / h,  P_n (a^+ - g / h) = 0
//   (so lasting contacts, as in a bed at rest, do not bounce, and a push from a neighbour cannot
//   drive a pair into overlap);
//   Coulomb's dry friction:             |P_t| <= mu P_n,  s^+ = 0 or P_t = -mu P_n s^+/|s^+|.
// The sweeps start from the impulses the same contacts carried in the previous step (warm start).
// One sweep visits each contact and solves its own two laws exactly with the others frozen (for
// spheres the local Delassus operator is diagonal: 1/m_eff along n, 1/m_t across, with
// 1/m_t = 1/m_i + r_i^2/I_i + 1/m_j + r_j^2/I_j); sweeps repeat until the largest change of any
// impulse in a sweep is below contacts.nscd_tolerance times the largest impulse. Walls are bodies
// of infinite mass, as for the soft models.
#include <cstdint>
#include <nlohmann/json.hpp>

#include "common/grid.hpp"
#include "dem_node/effect.hpp"
#include "dem_node/neighbour_list.hpp"
#include "dem_node/walls.hpp"

namespace coflux::dem {

class Nscd final : public Effect {
 public:
  Nscd(const scene::Scene& s, const Grid& g);
  const char* name() const override { return "nscd"; }
  unsigned hooks() const override { return kImpulse; }
  unsigned needs() const override { return kNeedNeighbours; }

  void apply_impulses(Particles& p, double h) override;
  void renumber(const std::vector<uint32_t>& new_index) override;

  nlohmann::json counters_json() const;
  uint64_t neighbour_rebuilds() const { return list_.rebuilds(); }
  uint64_t touching() const { return contacts_now_; }  // active contacts at the last substep
  int last_sweeps() const { return sweeps_last_; }
  double last_residual() const { return residual_last_; }
  void save_state(StateBlock& s, const std::string& prefix) const override;
  void load_state(const StateBlock& s, const std::string& prefix) override;

 private:
  struct Contact {
    uint32_t i, j;          // j == kWall + w for wall w
    Eigen::Vector3d n;      // unit, from i towards j
    double target;          // largest approach speed allowed after the impulses, m/s
    double inv_mn, inv_mt;  // 1/m_eff, 1/m_t
    double e, mu;
    double pn = 0;  // normal impulse, N s
    Eigen::Vector3d pt = Eigen::Vector3d::Zero();
  };
  static constexpr uint32_t kWall = 0x80000000u;

  void gather(const Particles& p, double h);
  // Approach speed along n and tangential slip of the contact points, from the current velocities.
  void relative_motion(const Particles& p, const Contact& c, double& approach,
                       Eigen::Vector3d& slip) const;
  void apply(Particles& p, const Contact& c, double dpn, const Eigen::Vector3d& dpt) const;

  std::vector<Wall> walls_;
  PeriodicBox box_;
  NeighbourList list_;
  double list_skin_;
  double e_[2], mu_[2];
  double tolerance_;
  int max_sweeps_;
  std::vector<Contact> contacts_;
  // Contacts (i << 32 | j) that carried an impulse in the last step, ascending: those are lasting.
  // Their impulses start the next step's sweeps (warm start): a bed at rest carries the same
  // impulses step after step, so the sweeps then only correct them instead of rebuilding the
  // weight of the bed from zero, layer by layer.
  std::vector<uint64_t> loaded_before_, loaded_now_;
  std::vector<double> loaded_pn_, pn_now_;
  std::vector<Eigen::Vector3d> loaded_pt_, pt_now_;
  std::vector<uint32_t> order_;
  uint64_t contacts_now_ = 0, contacts_found_ = 0, sweeps_total_ = 0, unconverged_ = 0;
  int sweeps_last_ = 0;
  double residual_last_ = 0;
};

// NSCD has no stiffness, so no contact time; what limits its step is the neighbour list: within one
// substep no pair may close more than the skin can see. Refuses (scene.fail on
// contacts.neighbour_skin) a skin below 2 h contacts.max_impact_speed.
void check_nscd_step(const scene::Scene& s);

}  // namespace coflux::dem
