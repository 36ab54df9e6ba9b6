// The pressure-gradient force on a particle. Which part of the gradient it takes is the
// formulation of the fluid's equations (Zhou, Kuang, Chu & Yu 2010, fluid.vans_model):
//   model A: the whole gradient, -V_p grad p. In a flowing bed that carries the part of the
//            fluid's push the pressure transmits, so a drag law fitted as the total force beyond
//            buoyancy would count it twice;
//   model B: only the hydrostatic part, -V_p rho_f g: buoyancy. The drag law then carries the rest,
//            as the paper's law and Di Felice's were fitted (a homogeneous bed at rest balances
//            drag against the buoyant weight, docs/reference.md's 1-D balance).
// A reservoir's gradient is hydrostatic: under either formulation its particles feel buoyancy.
#include "common/exchanged_fields.hpp"
#include "common/scene.hpp"
#include "dem_node/solver/effect.hpp"

namespace coflux::dem {
namespace {

class PressureGradient final : public Effect {
 public:
  explicit PressureGradient(const scene::Scene& s)
      : hydrostatic_only_(!particles_take_whole_pressure_gradient(s)),
        g_(s.get_vec3("gravity.g")) {}
  const char* name() const override { return "pressure_gradient"; }
  unsigned hooks() const override { return kFluidForce; }
  unsigned needs() const override { return hydrostatic_only_ ? 0u : kNeedPressureGradient; }

  void add_fluid_force(const Particles& p, const FluidAtParticles& u, Forces& f,
                       std::vector<double>&) override {
    const size_t n = p.size();
    if (hydrostatic_only_) {
      const double gx = u.density * g_.x(), gy = u.density * g_.y(), gz = u.density * g_.z();
      for (size_t i = 0; i < n; ++i) {
        f.fx[i] -= p.volume[i] * gx;
        f.fy[i] -= p.volume[i] * gy;
        f.fz[i] -= p.volume[i] * gz;
      }
    } else {
      for (size_t i = 0; i < n; ++i) {
        f.fx[i] -= p.volume[i] * u.gpx[i];
        f.fy[i] -= p.volume[i] * u.gpy[i];
        f.fz[i] -= p.volume[i] * u.gpz[i];
      }
    }
    ++counters_.calls;
    counters_.particle_evaluations += n;
  }

 private:
  bool hydrostatic_only_;
  Eigen::Vector3d g_;
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::EffectRegistry, "pressure_gradient", coflux::dem::PressureGradient)
