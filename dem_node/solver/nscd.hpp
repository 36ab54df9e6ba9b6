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
//   Coulomb's dry friction:             |P_t| <= mu P_n,  s^+ = 0 or P_t = -mu P_n s^+/|s^+|;
//   rolling friction (contacts.rolling_friction, wall_rolling_friction = mu_r > 0; the soft models'
//   constant directional torque, as an impulse): with r_eff = r_i r_j / (r_i + r_j) (r_i at a
//   wall) and w_r the relative rolling, the tangential part of w_i - w_j, an angular impulse M
//   on i (-M on j) with |M| <= mu_r r_eff P_n, w_r^+ = 0 or M = -mu_r r_eff P_n w_r^+/|w_r^+|.
//   Without it a hard bead resting on two neighbours can roll about the axis through its two
//   contacts without slip: a pendulum that nothing damps.
// The sweeps start from the impulses the same contacts carried in the previous step (warm start).
// One sweep visits each contact and solves its own two laws exactly with the others frozen (for
// spheres the local Delassus operator is diagonal: 1/m_eff along n, 1/m_t across, with
// 1/m_t = 1/m_i + r_i^2/I_i + 1/m_j + r_j^2/I_j, and 1/I_i + 1/I_j for rolling); sweeps repeat
// until the largest change of any impulse in a sweep (M counted as M / r_eff) is below
// contacts.nscd_tolerance times the largest impulse. Walls are bodies of infinite mass, as for the
// soft models.
//
// contacts.nscd_solver = "nonsmooth_cg" (the default) accelerates the sweeps as Silcowitz, Niebe &
// Erleben's nonsmooth nonlinear conjugate gradient (2010): after each sweep the impulses move on
// along the previous sweeps' changes, by beta = |change|^2 / |previous change|^2 (restarting when
// beta > 1), cut back into the Coulomb cone. In a dense bed plain Gauss-Seidel stalls: the load
// paths through a dozen layers of beads are a slow mode that it corrects by a part in 10^4 per
// sweep. "gauss_seidel" keeps the plain sweeps (the paper's).
//
// contacts.nscd_bounce_speed: an unloaded contact closing slower than this is held shut
// (non-penetration) rather than bounced by Newton's law. In a resting bed, contacts that a sweep
// left unloaded reclose at about g h, and bouncing each at e g h keeps a time-stepped bed
// chattering (real beads do not bounce at such speeds: their restitution falls to zero at low
// impact speeds, and more so in a liquid). By default 2 |g| h with gravity on (nothing without):
// a contact gravity alone recloses is held; 0 bounces every impact.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "common/grid.hpp"
#include "dem_node/solver/effect.hpp"
#include "dem_node/solver/neighbour_list.hpp"
#include "dem_node/solver/walls.hpp"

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
  // Threads a large bed's sweeps may take (at most two are used; split_contacts()); by default
  // OpenMP's count.
  void set_threads(int n) { threads_ = n; }
  double last_residual() const { return residual_last_; }
  void save_state(StateBlock& s, const std::string& prefix) const override;
  void load_state(const StateBlock& s, const std::string& prefix) override;

 private:
  struct Contact {
    uint32_t i, j;      // j == kWall + w for wall w
    Eigen::Vector3d n;  // unit, from i towards j
    double target;      // largest approach speed allowed after the impulses, m/s
    double mn, mt;      // m_eff and m_t (the local Delassus operator's inverse)
    double mu;
    double pn = 0;  // normal impulse, N s
    Eigen::Vector3d pt = Eigen::Vector3d::Zero();
  };
  // A contact's rolling resistance, beside it in rolling_ and only when the scene asks for rolling
  // friction: the sweeps stream through the contacts, and carrying these fields in every contact
  // of a scene without rolling friction slowed an NSCD pour (bench-results/dem_solver_notes.txt).
  struct Rolling {
    double mr;    // 1 / (1/I_i + 1/I_j), kg m^2
    double reff;  // r_i r_j / (r_i + r_j), or r_i at a wall, m
    double mu_r;  // rolling friction coefficient (0: none at this contact)
    Eigen::Vector3d pr = Eigen::Vector3d::Zero();  // rolling angular impulse on i, N m s
  };
  // What a sweep reads and writes of a particle, in one place (the sweeps visit a particle once
  // per contact: its velocities, and the divisions by its mass and inertia done once a step).
  struct Body {
    Eigen::Vector3d v, w;
    double inv_m, r, r_over_inertia, inv_inertia;
  };
  // The last sweep's change of a contact's impulses and the conjugate direction (nonsmooth_cg).
  struct Direction {
    double step_n = 0, dir_n = 0;
    Eigen::Vector3d step_t = Eigen::Vector3d::Zero(), dir_t = Eigen::Vector3d::Zero();
  };
  struct RollingDirection {  // the same for a contact's rolling impulse, beside rolling_
    Eigen::Vector3d step = Eigen::Vector3d::Zero(), dir = Eigen::Vector3d::Zero();
  };
  static constexpr uint32_t kWall = 0x80000000u;

  void gather(const Particles& p, double h);
  // Approach speed along n and tangential slip of the contact points, from the current velocities.
  void relative_motion(const Contact& c, double& approach, Eigen::Vector3d& slip) const;
  void apply(const Contact& c, double dpn, const Eigen::Vector3d& dpt);
  // The relative rolling w_i - w_j (w_i at a wall), its part in the tangent plane.
  Eigen::Vector3d relative_rolling(const Contact& c) const;
  void apply_rolling(const Contact& c, const Eigen::Vector3d& dpr);
  // Large beds (more than kParallelContacts contacts): the contacts split at the median height
  // of their first beads into those below it, those above and those across (part_ holds the three
  // ranges), and the beads reordered in bodies_ so that each part's lie together (slot_): the
  // first two parts share no bead and no cache line, and are swept at once on two threads, then
  // the third. The order is the same on one thread as on two, and so is every impulse. Below the
  // size, the contacts keep their own order and bodies_ the particles'.
  void split_contacts(const Particles& p);
  // One Gauss-Seidel sweep; returns the largest change and the largest impulse, and the sum of
  // the squared changes.
  void sweep(double& change, double& largest, double& change2);
  void sweep_range(size_t begin, size_t end, double& change, double& largest, double& change2);
  // The nonsmooth CG step after a sweep whose squared change is change2 (previous2: the last
  // sweep's, 0 before the first).
  void conjugate(double change2, double& previous2);
  void conjugate_range(size_t begin, size_t end, double beta);
  int sweep_threads() const;

  std::vector<Wall> walls_;
  PeriodicBox box_;
  NeighbourList list_;
  double list_skin_;
  double e_[2], mu_[2], mu_r_[2];
  bool rolls_;  // rolling friction at pairs or walls: rolling_ and rolling_directions_ are kept
  double tolerance_, bounce_speed_;
  int max_sweeps_;
  bool conjugate_;
  std::vector<Contact> contacts_;
  std::vector<Body> bodies_;
  std::vector<Direction> directions_;
  std::vector<Rolling> rolling_;                      // one per contact, when rolls_
  std::vector<RollingDirection> rolling_directions_;  // one per contact, when rolls_ and CG
  // Contacts (i << 32 | j) that carried an impulse in the last step, ascending: those are lasting.
  // Their impulses start the next step's sweeps (warm start): a bed at rest carries the same
  // impulses step after step, so the sweeps then only correct them instead of rebuilding the
  // weight of the bed from zero, layer by layer.
  std::vector<uint64_t> loaded_before_, loaded_now_;
  std::vector<double> loaded_pn_, pn_now_;
  // loaded_pr_ is zero without rolling friction, so a checkpoint has the same arrays either way.
  std::vector<Eigen::Vector3d> loaded_pt_, pt_now_, loaded_pr_, pr_now_;
  std::vector<uint32_t> order_;
  // A fork per sweep costs more than sweeping a few thousand contacts.
  static constexpr size_t kParallelContacts = 8192;
  int threads_ = 0;  // 0: OpenMP's count
  bool split_ = false;
  std::array<size_t, 4> part_{};
  std::vector<uint32_t> slot_;               // particle i's place in bodies_ while split_
  std::vector<uint64_t> keys_, split_keys_;  // each contact's (i << 32 | j), particle numbers
  std::vector<double> split_z_;
  std::vector<Contact> split_contacts_;
  std::vector<Rolling> split_rolling_;
  std::vector<Body> split_bodies_;
  uint64_t contacts_now_ = 0, contacts_found_ = 0, sweeps_total_ = 0, unconverged_ = 0;
  int sweeps_last_ = 0;
  double residual_last_ = 0;
};

// NSCD has no stiffness, so no contact time; what limits its step is the neighbour list: within one
// substep no pair may close more than the skin can see. Refuses (scene.fail on
// contacts.neighbour_skin) a skin below 2 h contacts.max_impact_speed.
void check_nscd_step(const scene::Scene& s);

}  // namespace coflux::dem
