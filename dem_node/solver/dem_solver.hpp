#pragma once
// The particle solver as a library, knowing nothing of DDS: dem_node binds it to the bus and the
// tests drive it directly.
//
// One coupling interval (explicit, Scheme 3 of the paper): couple() reads the fluid at t_k,
// computes the porosity and every particle's fluid force, and sums them per cell for the fluid
// (force_on_fluid = -sum of particle forces); advance() then moves the particles to t_k + dt in
// substeps with those fluid forces frozen, so the impulse each side receives is equal and opposite
// by construction. The exchange (prepare_coupling(), couple(), refresh_fluid_forces()) is in
// fluid_coupling.cpp; advance() and the rest in dem_solver.cpp.
#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/grid.hpp"
#include "dem_node/solver/bed_figures.hpp"
#include "dem_node/solver/coupling_weights.hpp"
#include "dem_node/solver/effect.hpp"
#include "dem_node/solver/insertion.hpp"
#include "dem_node/solver/particles.hpp"
#include "dem_node/solver/periodic_box.hpp"
#include "dem_node/solver/plane_of_motion.hpp"

namespace coflux::scene {
class Scene;
}
namespace coflux {
struct StateBlock;
}

namespace coflux::dem {

class Contacts;
class Nscd;
class PorosityModel;

struct FluidView {
  const double* velocity = nullptr;           // 3 per cell, interstitial, m/s
  const double* pressure_gradient = nullptr;  // 3 per cell, Pa/m
  double density = 0.0;
  double viscosity = 0.0;
};

struct CellSums {
  std::vector<double> porosity;  // 1 per cell
  // The interphase momentum in one convention, per cell totals (docs/protocol.md, "The
  // interphase momentum"): force_on_fluid is the force the fluid takes explicitly; with
  // semi_implicit the drag is not in it but goes as beta = sum w c_i and solid_velocity =
  // sum w c_i v_i / beta, the drag -beta (u - u_s) the fluid takes at its new velocity.
  // solid_velocity and beta are summed only when the scene's exchange carries them
  // (semi_implicit, common/exchanged_fields.hpp); otherwise they stay empty.
  std::vector<double> solid_velocity;  // 3 per cell, m/s (the volume-weighted mean where beta = 0)
  std::vector<double> force_on_fluid;  // 3 per cell, N
  std::vector<double> beta;            // 1 per cell, kg/s
  Eigen::Vector3d force_on_particles = Eigen::Vector3d::Zero();
  double solid_volume = 0.0;
};

// Who moves the particles: this solver (advance()), or another DEM code that hands them over every
// interval (liggghts_node, docs/liggghts.md). With an external integrator only the effects that are
// fluid forces are built here; contacts, walls and body forces are the other code's, and the
// particles are whatever external_particles() was last given.
enum class Integrator { own, external };

class DemSolver {
 public:
  DemSolver(const scene::Scene& scene, const Grid& grid, Integrator integrator = Integrator::own);
  ~DemSolver();

  // The half of couple() that needs no fluid: particles removed at the outlets, the coupling
  // weights, porosity and solid velocity. dem_node calls it right after advance(), while the
  // fluid is still stepping, so that only the fluid forces are left on the exchange's critical
  // path; couple() does it itself when it was not called.
  void prepare_coupling();
  const CellSums& couple(const FluidView& fluid);
  // The cells of the fluid's arrays the next couple() reads, as (first, count): the span of the
  // cells its coupling weights touch (prepared by prepare_coupling(), which it calls). Empty when
  // an effect reads further than those (the Saffman lift's vorticity takes neighbours, across
  // periodic sides too): then it reads every cell.
  std::optional<std::pair<uint32_t, uint32_t>> fluid_cells_read();
  // semi_implicit coupling (docs/protocol.md): after couple() with u_f(t_k) has given
  // the fluid eps, u_s and beta, recomputes every particle's fluid force from the fluid's
  // u_f(t_k + dt) with the same kernel weights and porosity, and the cell sums of those forces
  // (force_on_fluid, force_on_particles); advance() then uses these forces. Precondition: couple()
  // was called this interval.
  const CellSums& refresh_fluid_forces(const FluidView& fluid);
  // Returns the impulse (N s) the fluid forces delivered to the particles over dt.
  Eigen::Vector3d advance(double dt);
  // Integrator::external. The particles as the other code holds them now (n of them, in its
  // order): the caller fills every array of the returned set before the next prepare_coupling().
  Particles& external_particles(size_t n);
  // The other code moved them over dt in `substeps` steps: time, counters and the bed's figures
  // (sampled on set_whole_bed()'s particles when given, else on this solver's).
  void moved_externally(double dt, int substeps);
  // The whole bed when this solver holds only a part of it (one MPI rank's particles): the
  // figures of merit are of these. The caller keeps them alive and current.
  void set_whole_bed(const Particles* whole) { whole_ = whole; }
  // Sums the per-cell solid volumes (and solid-velocity numerators, and the total solid volume,
  // packed in one array) over every part of the bed before the porosity is taken from them: an
  // MPI all-reduce when each rank holds its own particles. Unset: this solver holds the bed.
  using CellReduction = std::function<void(std::vector<double>&)>;
  void set_cell_reduction(CellReduction r) { reduce_cells_ = std::move(r); }
  // Each particle's fluid force from the last couple() or refresh_fluid_forces(), N.
  const Forces& fluid_forces() const { return fluid_force_; }
  // Of the last advance()'s impulse, the added mass's share (N s), whose reaction reaches the fluid
  // only with the next exchange.
  const Eigen::Vector3d& deferred_impulse() const { return deferred_; }
  // Threads for the exchange (couple(), refresh_fluid_forces()). dem_node gives it the fluid's
  // share of the cores too, as the fluid waits for these forces before it can step; 1 (the
  // default) keeps the serial order of the cell sums.
  void set_exchange_threads(int n) { exchange_threads_ = n < 1 ? 1 : n; }
  // Threads the hard-contact sweeps of a large bed may take (dem_node/solver/nscd.hpp: at most
  // two, the same impulses on any count); dem_node gives them the fluid's core too, which the
  // fluid's short step leaves idle for most of an NSCD step.
  void set_contact_threads(int n);

  const Particles& particles() const { return p_; }
  // For tests and set-up code that place particles or give them spin before the first step.
  Particles& mutable_particles() {
    prepared_ = false;
    return p_;
  }
  // The contact pipeline, or nullptr when contacts.model is "none".
  const Contacts* contacts() const { return contacts_; }
  // The hard-contact pipeline, or nullptr unless contacts.model is "nscd".
  const Nscd* nscd() const { return nscd_; }
  // Solid volume per cell from the last couple(), before the porosity clamp, m^3.
  const std::vector<double>& cell_solid_volume() const { return cell_solid_; }
  const CouplingWeights& weights() const { return weights_; }
  // The scene's insertion (dem_node/solver/insertion.hpp), or nullptr when it adds no bead.
  const Insertion* insertion() const { return insertion_ ? &*insertion_ : nullptr; }
  // Particles removed at the outlets so far, and their volume (m^3).
  uint64_t removed_at_outlets() const { return removed_; }
  double removed_volume() const { return removed_volume_; }
  // Translational + rotational kinetic energy of all particles, J.
  double kinetic_energy() const;
  double time() const { return t_; }
  std::vector<std::string> active_effects() const;
  // Whether an active effect reads the fluid's pressure gradient at the particles.
  bool reads_pressure_gradient() const { return (needs_ & kNeedPressureGradient) != 0; }
  // Metrics the scene asked for (output.metrics), effect counters, step counters.
  nlohmann::json report() const;
  // Checkpoints (dem_node/solver/checkpoint.cpp): everything a resumed run needs to continue bit
  // for bit, between two coupling intervals.
  void save_state(StateBlock& s) const;
  void load_state(const StateBlock& s);

 private:
  // Below this many particles the integration and exchange loops run on one thread (a fork costs
  // more than the loop); a packed bed of the paper's column (launch/scenes/fluidized_bed_42mm.toml)
  // forks.
  static constexpr size_t kParallelParticles = 8192;

  // The forces that change every substep (body and contact), at the current state.
  void substep_forces(double h);
  // Velocity (and spin) update by h under the frozen fluid force and the substep forces.
  // Returns the impulse (N s) of the fluid forces it gave the particles.
  Eigen::Vector3d kick(double h);
  // The same for a held bed, whose support takes the fluid forces.
  Eigen::Vector3d held_impulse(double h) const;
  // Position update by h at the current velocities.
  void drift(double h);
  // Removes the particles whose centre has crossed an outlet face (an open boundary of the fluid
  // with no DEM wall), counting them and their volume, and renumbers what the effects keep.
  void remove_at_outlets();
  // Adds the beads the insertion has due by now, and tells the effects.
  void insert_due();
  // Sizes the per-particle force and fluid arrays to the particles.
  void size_particle_arrays();

  // The exchange with the fluid (fluid_coupling.cpp).
  // The fluid at the particles (at_), from the cells their coupling weights name.
  void interpolate_fluid(const FluidView& fluid);
  void interpolate_fluid_range(const FluidView& f, size_t begin, size_t end);
  // The fluid forces of the particles at the interpolated fluid, and their cell sums (Scheme 3).
  void fluid_forces_and_sums();

  int exchange_threads_ = 1;
  Integrator integrator_ = Integrator::own;
  const Particles* whole_ = nullptr;  // set_whole_bed()
  CellReduction reduce_cells_;
  std::vector<double> reduce_buffer_;
  std::vector<double> cell_vorticity_;  // curl u_f per cell, when an effect needs it
  std::vector<double> thread_sums_;     // per exchange thread: force_on_fluid (3 per cell), beta
  bool implicit_drag_sums_ = true;      // sums_ carries solid_velocity and beta
  bool coupled_ = false;                // couple() ran since the last advance()
  std::pair<uint32_t, uint32_t> cells_read_{0, 0};  // lowest and highest cell a weight names
  bool prepared_ = false;  // prepare_coupling() ran since the particles last moved

  Grid grid_;
  Particles p_;
  Forces fluid_force_;
  Forces substep_force_;  // body + contact; carries torques only when something spins the beads
  FluidAtParticles at_;
  std::vector<double> drag_coefficient_;
  CouplingWeights weights_, spilled_;
  std::optional<ColumnCells> column_;  // the fluid's cut of the column wall, when there is one
  PeriodicBox box_;                    // positions wrap along its periodic axes after each drift
  PlaneOfMotion plane_;                // discs: the plane their centres stay in
  std::unique_ptr<PorosityModel> porosity_model_;
  double min_porosity_ = 0.0;
  std::vector<double> cell_solid_;
  uint64_t porosity_clamps_ = 0, porosity_clamps_last_ = 0;
  CellSums sums_;
  std::vector<std::unique_ptr<Effect>> effects_;
  std::vector<Effect*> fluid_force_effects_, body_force_effects_, contact_effects_,
      impulse_effects_;
  Contacts* contacts_ = nullptr;
  Nscd* nscd_ = nullptr;
  unsigned needs_ = 0;
  int substeps_ = 1;
  bool fixed_ = false;  // dem.fixed: the particles are held where they start
  // Contacts (soft or NSCD) spin the particles; without them no torque is carried or applied.
  bool spins_ = false;
  // Faces (2 axis + side) through which particles leave: fluid outlets without a DEM wall.
  std::array<bool, 6> outlet_face_{};
  size_t initial_count_ = 0;
  std::optional<Insertion> insertion_;
  uint64_t removed_ = 0;         // particles removed at the outlets so far
  double removed_volume_ = 0.0;  // their volume, m^3
  std::vector<uint32_t> new_index_;
  // Virtual mass (kAddedMass effects): each particle's added mass, its velocity at the start of the
  // interval, and the reaction m_a dv / dt of the last interval, handed to the fluid's cells with
  // the next exchange (the fluid advances alongside, so it can only take it one interval late).
  std::vector<Effect*> added_mass_effects_;
  std::vector<double> added_mass_, vx0_, vy0_, vz0_, vm_rx_, vm_ry_, vm_rz_;
  // dem.drag_update = "substep": the velocity-dependent fluid forces (Effect::
  // reads_particle_velocity) evaluated again at each substep with the interval's fluid. Their
  // part at the interval's start (slip_start_), the whole exchanged force (interval_force_), the
  // substep's evaluation (slip_now_), and the impulse each bead took beyond the exchanged force
  // (extra_*), whose reaction -extra / dt goes to the fluid with the next exchange (drag_r*_).
  bool substep_drag_ = false;
  std::vector<Effect*> slip_effects_;
  Forces slip_start_, slip_now_, interval_force_;
  std::vector<double> slip_coefficient_, extra_x_, extra_y_, extra_z_, drag_rx_, drag_ry_, drag_rz_;
  // The slip-dependent forces at the current velocities, the difference from the interval's
  // start put into fluid_force_ and summed into extra_* (times h).
  void update_slip_forces(double h);
  Eigen::Vector3d deferred_ = Eigen::Vector3d::Zero();
  double t_ = 0.0;
  uint64_t intervals_ = 0, substeps_done_ = 0;
  std::vector<std::string> metrics_;
  BedFigures bed_;
};

}  // namespace coflux::dem
