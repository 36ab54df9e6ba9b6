#pragma once
// A DEM effect is one physical ingredient (gravity, a drag law, a contact model, ...), a small
// class built by name only when the scene lists it. Like a LAMMPS fix it declares the hooks it
// needs, and the solver loops over the per-hook lists only: an effect the scene left out costs
// nothing, and its counters prove it.
#include <cstdint>
#include <memory>
#include <string>

#include "common/registry.hpp"
#include "dem_node/particles.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::dem {

enum Hook : unsigned {
  kFluidForce = 1u << 0,  // once per coupling interval, from the fluid at the particles
  kBodyForce = 1u << 1,   // every substep, force independent of the fluid
};

enum Need : unsigned {
  kNeedFluidVelocity = 1u << 0,
  kNeedPressureGradient = 1u << 1,
  kNeedPorosity = 1u << 2,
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

  // kFluidForce: add this effect's force on each particle to f and, for forces linear in the
  // slip, the particle's drag coefficient (N s/m) to drag_coefficient (the implicit beta).
  virtual void add_fluid_force(const Particles&, const FluidAtParticles&, Forces&,
                               std::vector<double>& /*drag_coefficient*/) {}
  // kBodyForce: add this effect's force on each particle to f.
  virtual void add_body_force(const Particles&, Forces&) {}

  const EffectCounters& counters() const { return counters_; }

 protected:
  EffectCounters counters_;
};

using EffectRegistry = Registry<Effect, const scene::Scene&>;

}  // namespace coflux::dem
