// Saffman's shear lift (Saffman 1965, 1968) on a sphere that slips through a sheared fluid:
//   F_L = 1.615 d^2 sqrt(mu rho_f) |w|^(-1/2) (u_f - v) x w,   w = curl u_f at the particle,
// i.e. 6.46 mu a^2 |u_f - v| sqrt(G / nu) across the streamlines, towards the faster fluid for a
// bead that lags it. Saffman derived it for Re_s = |u_f - v| d / nu << Re_G^(1/2) and
// Re_G = |w| d^2 / nu << 1; a fluidized bed of 2 mm beads (Re_s ~ 10) lies outside that, where
// Mei (1992) measured the lift falling well below Saffman's, so the effect is for scenes that ask
// for it, not in the default list. The fluid takes the reaction with the other fluid forces, in
// the same cells; the lift is explicit (no drag coefficient), also in the semi-implicit scheme.
#include <cmath>

#include "dem_node/solver/effect.hpp"

namespace coflux::dem {
namespace {

class SaffmanLift final : public Effect {
 public:
  explicit SaffmanLift(const scene::Scene&) {}
  const char* name() const override { return "saffman_lift"; }
  unsigned hooks() const override { return kFluidForce; }
  unsigned needs() const override { return kNeedFluidVelocity | kNeedVorticity; }
  bool reads_particle_velocity() const override { return true; }

  void add_fluid_force(const Particles& p, const FluidAtParticles& u, Forces& f,
                       std::vector<double>&) override {
    const size_t n = p.size();
    const double k = 1.615 * std::sqrt(u.viscosity * u.density);
    for (size_t i = 0; i < n; ++i) {
      const double wx = u.wx[i], wy = u.wy[i], wz = u.wz[i];
      const double w = std::sqrt(wx * wx + wy * wy + wz * wz);
      if (w == 0.0) continue;  // no shear, no lift
      const double sx = u.ux[i] - p.vx[i], sy = u.uy[i] - p.vy[i], sz = u.uz[i] - p.vz[i];
      const double c = k * p.diameter[i] * p.diameter[i] / std::sqrt(w);
      f.fx[i] += c * (sy * wz - sz * wy);
      f.fy[i] += c * (sz * wx - sx * wz);
      f.fz[i] += c * (sx * wy - sy * wx);
    }
    ++counters_.calls;
    counters_.particle_evaluations += n;
  }
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::EffectRegistry, "saffman_lift", coflux::dem::SaffmanLift)
