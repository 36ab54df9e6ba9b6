// The pressure-gradient force -V_p grad p. In a fluid at rest grad p = rho_f g, so this is the
// buoyancy (Archimedes); in a flowing bed it also carries the part of the drag the fluid
// transmits through the pressure (model A of Zhou et al. 2010).
#include "common/scene.hpp"
#include "dem_node/effect.hpp"

namespace coflux::dem {
namespace {

class PressureGradient final : public Effect {
 public:
  explicit PressureGradient(const scene::Scene&) {}
  const char* name() const override { return "pressure_gradient"; }
  unsigned hooks() const override { return kFluidForce; }
  unsigned needs() const override { return kNeedPressureGradient; }

  void add_fluid_force(const Particles& p, const FluidAtParticles& u, Forces& f,
                       std::vector<double>&) override {
    const size_t n = p.size();
    for (size_t i = 0; i < n; ++i) {
      f.fx[i] -= p.volume[i] * u.gpx[i];
      f.fy[i] -= p.volume[i] * u.gpy[i];
      f.fz[i] -= p.volume[i] * u.gpz[i];
    }
    ++counters_.calls;
    counters_.particle_evaluations += n;
  }
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::EffectRegistry, "pressure_gradient", coflux::dem::PressureGradient)
