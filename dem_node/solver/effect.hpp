#pragma once
// A DEM effect is one physical ingredient (gravity, a drag law, a contact model, ...), a small
// class built by name only when the scene lists it. Like a LAMMPS fix it declares the hooks it
// needs, and the solver loops over the per-hook lists only: an effect the scene left out costs
// nothing, and its counters prove it.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/registry.hpp"
#include "dem_node/solver/particles.hpp"

namespace coflux::scene {
class Scene;
}
namespace coflux {
struct StateBlock;
}

namespace coflux::dem {

enum Hook : unsigned {
  kFluidForce = 1u << 0,  // once per coupling interval, from the fluid at the particles
  kBodyForce = 1u << 1,   // every substep, force independent of the fluid
  kContact = 1u << 2,     // every substep, forces and torques between particles and walls
  kImpulse = 1u << 3,     // every substep, after the forces' kick: contact impulses (hard contacts)
  kAddedMass = 1u << 4,   // inertia the particle drags along (virtual mass), taken implicitly
};

enum Need : unsigned {
  kNeedFluidVelocity = 1u << 0,
  kNeedPressureGradient = 1u << 1,
  kNeedPorosity = 1u << 2,
  kNeedNeighbours = 1u << 3,  // a neighbour search (linked cells + Verlet lists)
  kNeedVorticity =
      1u << 4,  // the fluid's curl u at the particles (dem_node/solver/cell_vorticity.hpp)
};

struct EffectCounters {
  uint64_t calls = 0;
  uint64_t particle_evaluations = 0;
};

class Effect {
 public:
  static constexpr const char* kind = "DEM effect";
  virtual ~Effect() = default;
  virtual const char* name() const = 0;
  virtual unsigned hooks() const = 0;
  virtual unsigned needs() const { return 0; }
  // kFluidForce: whether the force depends on the particle's own velocity (a drag, a lift on the
  // slip): with dem.drag_update = "substep" such forces are evaluated again every substep.
  virtual bool reads_particle_velocity() const { return false; }

  // kFluidForce: add this effect's force on each particle to f and, for forces linear in the
  // slip, the particle's drag coefficient (N s/m) to drag_coefficient (the implicit beta).
  virtual void add_fluid_force(const Particles&, const FluidAtParticles&, Forces&,
                               std::vector<double>& /*drag_coefficient*/) {}
  // kAddedMass: add this effect's added mass (kg) of each particle to m. The DEM integrates
  // (m + m_a) dv/dt = F and accounts for the impulse -m_a dv as the fluid's.
  virtual void add_added_mass(const Particles&, std::vector<double>& /*m*/) {}
  // kBodyForce: add this effect's force on each particle to f.
  virtual void add_body_force(const Particles&, Forces&) {}
  // kContact: add this effect's contact forces and torques (f.tx.. are sized) for a substep of
  // length h (the tangential springs integrate their history over it).
  virtual void add_contact_force(const Particles&, Forces&, double /*h*/) {}
  // kImpulse: change the velocities and spins by contact impulses, so that the drift over the
  // substep h that follows keeps every contact unilateral.
  virtual void apply_impulses(Particles&, double /*h*/) {}

  // Particles were removed (dem_node/solver/particles.hpp, kGone): whatever the effect keeps per
  // particle or per pair moves to the new numbers.
  virtual void renumber(const std::vector<uint32_t>& /*new_index*/) {}
  // Particles were added at the end of the arrays (dem_node/solver/insertion.hpp), from index
  // `first` on: whatever the effect keeps per particle grows to them.
  virtual void append(size_t /*first*/) {}

  const EffectCounters& counters() const { return counters_; }

  // Checkpoints (dem_node/solver/checkpoint.cpp): the counters, plus in an override whatever state
  // the effect carries from one substep to the next (contact springs, neighbour lists).
  virtual void save_state(StateBlock& s, const std::string& prefix) const;
  virtual void load_state(const StateBlock& s, const std::string& prefix);

 protected:
  EffectCounters counters_;
};

using EffectRegistry = Registry<Effect, const scene::Scene&>;

}  // namespace coflux::dem
