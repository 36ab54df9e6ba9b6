// The particles' force on the fluid, F_pf (newtons per cell, from ParticleFields), as a force
// density on the faces: f_face = (F_pf,L + F_pf,R) / (2 V_cell), added to
//   rho eps Du/Dt = -grad p + ... + f.
// F_pf is everything the DEM's fluid-force effects applied to the particles, reversed (Scheme 3),
// so the fluid receives exactly what the particles gave: with model A the DEM applies drag and
// -V_p grad p, whose reaction makes the fluid's -grad p into -eps grad p; with model B it applies
// the drag and the hydrostatic buoyancy, so the fluid keeps -grad p (Zhou et al. 2010).
// With coupling.scheme = semi_implicit the DEM sends the drag apart from F_pf, as its cell
// coefficient beta (kg/s) and the velocity u_s it pulls toward (docs/protocol.md, "The interphase
// momentum"); the drag -beta (u - u_s) / V_cell is taken at the new velocity (beta on the
// diagonal, the face's the mean of its two cells'), and F_pf explicitly. With one_way the fluid
// ignores the particles.
// A face the grid does not solve (a wall, an inlet, a face closed by the column mask) carries no
// velocity to accelerate: the half of a cell's force that would act there is taken by that
// boundary, as the boundary takes the pressure; the fluid's pressure drop over the bed is read
// with the same half-cell rule (fluid_node/solver/pressure_drop_probe.hpp). That half is summed
// from the unsolved faces themselves and reported as the boundary's
// (MomentumTerms::boundary_particle_force), so that what the solved faces applied and what the
// boundaries took add up to the DEM's sums only if no cell's force is lost between the two loops
// (docs/protocol.md, "The momentum audit").
#include "common/scene.hpp"
#include "fluid_node/solver/models/vans/effects/particle_force_fault.hpp"
#include "fluid_node/solver/models/vans/fluid_effect.hpp"

namespace coflux::fluid::vans {
namespace fault {
namespace {
double g_dropped_share = 0.0;
}
void drop_particle_force_share(double share) { g_dropped_share = share; }
double dropped_particle_force_share() { return g_dropped_share; }
}  // namespace fault

namespace {

class ParticleCoupling final : public FluidEffect {
 public:
  explicit ParticleCoupling(const scene::Scene& s)
      : semi_implicit_(s.get_string("coupling.scheme") == "semi_implicit"),
        one_way_(s.get_string("coupling.scheme") == "one_way") {}
  const char* name() const override { return "particle_coupling"; }

  void begin_interval(const ParticleView& p) override { view_ = p; }

  void add_terms(const FlowState& s, MomentumTerms& t) override {
    if (one_way_ || view_.force_on_fluid == nullptr) return;
    const double inv_v = 1.0 / s.mac.uniform_cell_volume();  // particles need a uniform grid
    const bool implicit =
        semi_implicit_ && view_.beta != nullptr && view_.solid_velocity != nullptr;
    if (!sides_found_) find_unsolved_sides(s);
    const double kept = 1.0 - fault::dropped_particle_force_share();
    uint64_t evaluations = 0;
    for_each_solved_face_cells(s, [&](const MacFace& x) {
      const int a = x.axis;
      const size_t f = x.face, cl = x.left, cr = x.right;
      t.particle_force[a][f] +=
          kept * 0.5 * (view_.force_on_fluid[3 * cl + a] + view_.force_on_fluid[3 * cr + a]) *
          inv_v;
      if (implicit) {
        t.beta[a][f] += 0.5 * (view_.beta[cl] + view_.beta[cr]) * inv_v;
        t.beta_us[a][f] += 0.5 *
                           (view_.beta[cl] * view_.solid_velocity[3 * cl + a] +
                            view_.beta[cr] * view_.solid_velocity[3 * cr + a]) *
                           inv_v;
      }
      ++evaluations;
    });
    for (const auto& [cell, a] : unsolved_sides_)
      t.boundary_particle_force[a] += 0.5 * view_.force_on_fluid[3 * cell + a];
    face_evaluations_ += evaluations;
    ++calls_;
  }

 private:
  // Each cell side that lies on a face the equation does not solve (a periodic axis's last face
  // is its first, solved, and not a side of its own).
  void find_unsolved_sides(const FlowState& s) {
    for_each_face(s.mac, s.bc, [&](const MacFace& x) {
      const int a = x.axis, ia = x.p[a];
      if (s.bc.periodic(a) && ia == s.mac.n[a]) return;
      if (s.solved_face(a, ia) && !s.closed_face(a, x.face)) return;
      if (ia > 0) unsolved_sides_.push_back({x.left, a});
      if (ia < s.mac.n[a]) unsolved_sides_.push_back({x.right, a});
    });
    sides_found_ = true;
  }

  bool semi_implicit_, one_way_;
  ParticleView view_;
  bool sides_found_ = false;
  std::vector<std::pair<size_t, int>> unsolved_sides_;
};

}  // namespace
}  // namespace coflux::fluid::vans

COFLUX_REGISTER(coflux::fluid::vans::FluidEffectRegistry, "particle_coupling",
                coflux::fluid::vans::ParticleCoupling)
