// Gravity on the fluid, with its hydrostatic pressure carried analytically: writing
// p = rho_f g.x + p', the momentum equation rho eps Du/Dt = -grad p + rho eps g + f becomes
//   rho eps Du/Dt = -grad p' + rho (eps - 1) g + f,
// so still clear water (eps = 1, f = 0) has p' = 0 and u = 0 exactly, and grad p = rho_f g at
// every cell centre to round-off; in a porous cell the term rho (eps - 1) g is what the
// particles' buoyancy reaction (1 - eps) rho g (in f) cancels. In a cut cell of the column the
// fluid takes share * grad p (FlowState::share_face), so the term is rho (eps - share) g.
#include "common/scene.hpp"
#include "fluid_node/solver/models/vans/fluid_effect.hpp"

namespace coflux::fluid::vans {
namespace {

class Gravity final : public FluidEffect {
 public:
  explicit Gravity(const scene::Scene& s) : g_(s.get_vec3("gravity.g")) {}
  const char* name() const override { return "gravity"; }
  Eigen::Vector3d hydrostatic_gravity() const override { return g_; }

  void add_terms(const FlowState& s, MomentumTerms& t) override {
    for (int a = 0; a < 3; ++a) {
      if (g_[a] == 0.0) continue;
      const double rho_g = s.density * g_[a];
      auto& force = t.force[a];
      const auto& eps = s.eps_face[a];
      const auto& share = s.share_face[a];
      for (size_t f = 0; f < force.size(); ++f) force[f] += (eps[f] - share[f]) * rho_g;
      face_evaluations_ += force.size();
    }
    ++calls_;
  }

 private:
  Eigen::Vector3d g_;
};

}  // namespace
}  // namespace coflux::fluid::vans

COFLUX_REGISTER(coflux::fluid::vans::FluidEffectRegistry, "gravity", coflux::fluid::vans::Gravity)
