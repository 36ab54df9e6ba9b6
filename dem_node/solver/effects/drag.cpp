// Drag from the fluid, by the law the scene names (drag.law), with the slip against the fluid
// velocity at the particle and the porosity of its cell.
#include <cmath>

#include "common/scene.hpp"
#include "dem_node/solver/drag_law.hpp"
#include "dem_node/solver/effect.hpp"

namespace coflux::dem {
namespace {

class Drag final : public Effect {
 public:
  explicit Drag(const scene::Scene& s)
      : law_(DragLawRegistry::instance().make(s.get_string("drag.law"), s)) {}
  const char* name() const override { return "drag"; }
  unsigned hooks() const override { return kFluidForce; }
  unsigned needs() const override { return kNeedFluidVelocity | kNeedPorosity; }
  bool reads_particle_velocity() const override { return true; }

  void add_fluid_force(const Particles& p, const FluidAtParticles& u, Forces& f,
                       std::vector<double>& drag_coefficient) override {
    const size_t n = p.size();
    auto one = [&](size_t i) {
      const double sx = u.ux[i] - p.vx[i], sy = u.uy[i] - p.vy[i], sz = u.uz[i] - p.vz[i];
      const double c = law_->coefficient({p.diameter[i], std::sqrt(sx * sx + sy * sy + sz * sz),
                                          u.porosity[i], u.density, u.viscosity});
      f.fx[i] += c * sx;
      f.fy[i] += c * sy;
      f.fz[i] += c * sz;
      drag_coefficient[i] += c;
    };
    // The exchange's costliest loop (a pow per particle), on the fluid's critical path: it takes
    // the threads DemSolver gives the exchange. Below a few thousand beads a fork costs more.
    if (n > 8192) {
#pragma omp parallel for schedule(static)
      for (size_t i = 0; i < n; ++i) one(i);
    } else {
      for (size_t i = 0; i < n; ++i) one(i);
    }
    ++counters_.calls;
    counters_.particle_evaluations += n;
  }

 private:
  std::unique_ptr<DragLaw> law_;
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::EffectRegistry, "drag", coflux::dem::Drag)
