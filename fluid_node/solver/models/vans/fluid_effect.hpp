#pragma once
// A term of the fluid momentum equation, built only when the scene's fluid.effects names it (like
// dem.effects on the particle side). Each effect adds, on every face the momentum equation moves,
// an acceleration (m/s^2), a force density (N/m^3, divided by rho*eps_f by the solver, so that
// forces that must cancel, such as gravity on a porous cell and the buoyancy reaction of its
// particles, cancel before the division), or an implicit drag beta (kg/(m^3 s)) towards the
// solid velocity. Its counters go to the model's report.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "common/registry.hpp"
#include "fluid_node/solver/fluid_model.hpp"
#include "fluid_node/solver/models/vans/flow_state.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::fluid::vans {

struct MomentumTerms {
  explicit MomentumTerms(const MacLayout& m)
      : acceleration(make_face_field(m)),
        force(make_face_field(m)),
        beta(make_face_field(m)),
        beta_us(make_face_field(m)),
        particle_force(make_face_field(m)) {}
  void clear() {
    for (auto* f : {&acceleration, &force, &beta, &beta_us, &particle_force})
      for (auto& v : *f) std::fill(v.begin(), v.end(), 0.0);
    held.clear();
    boundary_particle_force.setZero();
  }
  FaceField acceleration;      // m/s^2
  FaceField force;             // N/m^3
  FaceField beta;              // kg/(m^3 s), implicit drag coefficient
  FaceField beta_us;           // beta * solid velocity, N/m^3
  std::vector<HeldFace> held;  // faces set to a target after the update (no beta on them)
  // The particles' force on the fluid, N/m^3, apart from `force` so that the solver can sum what
  // its update applied of it (the momentum audit); and the part of it, N, that falls on faces the
  // equation does not solve, which a boundary takes.
  FaceField particle_force;
  Eigen::Vector3d boundary_particle_force = Eigen::Vector3d::Zero();
};

class FluidEffect {
 public:
  static constexpr const char* kind = "fluid effect";
  virtual ~FluidEffect() = default;
  virtual const char* name() const = 0;

  // The particles' side for the coming interval (only particle_coupling reads it).
  virtual void begin_interval(const ParticleView&) {}
  // Adds this effect's terms, evaluated on the state at the start of the substep.
  virtual void add_terms(const FlowState& state, MomentumTerms& terms) = 0;
  // An effect the solver takes implicitly (backward Euler) adds nothing in add_terms; the solver
  // asks it instead, for trial states, for the acceleration it would add (linear in the velocity,
  // with the boundary values held).
  virtual bool implicit() const { return false; }
  virtual void add_implicit(const FlowState&, FaceField& /*acceleration*/) {}
  // The gravity whose hydrostatic pressure rho*g.x the solver carries analytically (zero unless
  // this is the gravity effect).
  virtual Eigen::Vector3d hydrostatic_gravity() const { return Eigen::Vector3d::Zero(); }

  // An explicit diffusivity (m^2/s) beyond the fluid's own that the substep must stay stable
  // with (an eddy viscosity); the largest over the domain, as of the last add_terms.
  virtual double extra_diffusivity() const { return 0.0; }
  // Figures of merit this effect can report (name -> value), for output.metrics.
  virtual nlohmann::json metrics() const { return nlohmann::json::object(); }

  virtual nlohmann::json counters() const {
    return {{"calls", calls_}, {"face_evaluations", face_evaluations_}};
  }
  // Checkpoints (vans_checkpoint.cpp): the counters and, in an override, whatever the effect
  // carries from one substep to the next (such as the eddy viscosity the next step size reads).
  virtual void save_state(StateBlock& s, const std::string& prefix) const;
  virtual void load_state(const StateBlock& s, const std::string& prefix);

 protected:
  uint64_t calls_ = 0, face_evaluations_ = 0;
};

using FluidEffectRegistry = Registry<FluidEffect, const scene::Scene&>;

// Calls fn(a, i, j, k, face_index) for every face the momentum equation moves (not the faces a
// boundary prescribes, nor those the column mask closes).
template <class Fn>
inline void for_each_solved_face(const FlowState& s, Fn&& fn) {
  for (int a = 0; a < 3; ++a) {
    const auto d = s.mac.face_dims(a);
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) {
          const int ia = a == 0 ? i : (a == 1 ? j : k);
          if (!s.solved_face(a, ia)) continue;
          const size_t f = s.mac.face(a, i, j, k);
          if (s.closed_face(a, f)) continue;
          fn(a, i, j, k, f);
        }
  }
}

// Calls fn(const MacFace&) for the same faces, in the same order, with the cells either side
// (across the wrap on a periodic axis).
template <class Fn>
inline void for_each_solved_face_cells(const FlowState& s, Fn&& fn) {
  for_each_face(s.mac, s.bc, [&](const MacFace& x) {
    if (s.solved_face(x.axis, x.p[x.axis]) && !s.closed_face(x.axis, x.face)) fn(x);
  });
}

}  // namespace coflux::fluid::vans
