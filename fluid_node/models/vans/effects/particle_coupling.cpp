// The particles' force on the fluid, F_pf (newtons per cell, from ParticleFields), as a force
// density on the faces: f_face = (F_pf,L + F_pf,R) / (2 V_cell), added to
//   rho eps Du/Dt = -grad p + ... + f.
// F_pf is everything the DEM's fluid-force effects applied to the particles, reversed (Scheme 3),
// so the fluid receives exactly what the particles gave: with model A the DEM applies drag and
// -V_p grad p, whose reaction makes the fluid's -grad p into -eps grad p; with model B it applies
// the drag and the hydrostatic buoyancy, so the fluid keeps -grad p (Zhou et al. 2010).
// With coupling.scheme = semi_implicit the drag -beta (u - u_s) is taken at the new velocity
// (beta on the diagonal, beta_face the mean of the two cells); the solver hands this effect F_pf
// less the drag the DEM summed at u_f(t_k), beta V (u_f(t_k) - u_s), so that the drag is applied
// once. With one_way the fluid ignores the particles.
// A face the grid does not solve (a wall, an inlet, a face closed by the column mask) carries no
// velocity to accelerate: the half of a cell's force that would act there is taken by that
// boundary, as the boundary takes the pressure; the fluid's pressure drop over the bed is read
// with the same half-cell rule (fluid_node/pressure_drop_probe.hpp).
#include "common/scene.hpp"
#include "fluid_node/models/vans/fluid_effect.hpp"

namespace coflux::fluid::vans {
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
    uint64_t evaluations = 0;
    for_each_solved_face(s, [&](int a, int i, int j, int k, size_t f) {
      std::array<int, 3> l{i, j, k};
      const size_t cr = s.mac.cell(i, j, k);
      if (--l[a] < 0) l[a] += s.mac.n[a];
      const size_t cl = s.mac.cell(l[0], l[1], l[2]);
      t.force[a][f] +=
          0.5 * (view_.force_on_fluid[3 * cl + a] + view_.force_on_fluid[3 * cr + a]) * inv_v;
      if (implicit) {
        t.beta[a][f] += 0.5 * (view_.beta[cl] + view_.beta[cr]);
        t.beta_us[a][f] += 0.5 * (view_.beta[cl] * view_.solid_velocity[3 * cl + a] +
                                  view_.beta[cr] * view_.solid_velocity[3 * cr + a]);
      }
      ++evaluations;
    });
    face_evaluations_ += evaluations;
    ++calls_;
  }

 private:
  bool semi_implicit_, one_way_;
  ParticleView view_;
};

}  // namespace
}  // namespace coflux::fluid::vans

COFLUX_REGISTER(coflux::fluid::vans::FluidEffectRegistry, "particle_coupling",
                coflux::fluid::vans::ParticleCoupling)
