// Virtual (added) mass: a particle that accelerates relative to the fluid must accelerate some of
// the fluid around it too,
//   F_vm = C_vm rho_f V_p (Du_f/Dt - dv_p/dt),   C_vm = 1/2 for a sphere.
// For particles nearly as light as the fluid (rho_p = 1050 kg/m^3 in water) the term is half the
// particle's own inertia; taken explicitly, with dv_p/dt of the last interval, it feeds back on
// itself and oscillates, and for lighter ones it diverges. So the -C_vm rho_f V_p dv_p/dt half is
// implicit: the DEM integrates (m + m_a) dv/dt = F + m_a Du_f/Dt with m_a = C_vm rho_f V_p
// (kAddedMass), and accounts for the impulse -m_a dv that the added inertia delivered (DemSolver).
// This class adds the explicit half, m_a Du_f/Dt, with Du_f/Dt the change of the fluid velocity
// the particle saw between two exchanges (zero at the first).
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/scene.hpp"
#include "common/scene_keys.hpp"
#include "common/state_block.hpp"
#include "dem_node/solver/effect.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(Key("virtual_mass.coefficient", Kind::Double,
                      "C_vm: the added mass is C_vm rho_f V_p (1/2 for a sphere)")
                      .ge(0)
                      .le(10)
                      .or_default("0.5"))

namespace coflux::dem {
namespace {

class VirtualMass final : public Effect {
 public:
  explicit VirtualMass(const scene::Scene& s)
      : coefficient_(s.get_double("virtual_mass.coefficient")),
        density_(s.get_double("fluid.density")),
        interval_(s.get_double("coupling.interval")) {
    // semi_implicit computes the fluid forces twice per interval (at u_f(t_k), then at
    // u_f(t_k + dt)); the change between exchanges would be taken over half of them.
    if (s.get_string("coupling.scheme") == "semi_implicit")
      s.fail("dem.effects",
             "virtual_mass takes Du_f/Dt from one exchange to the next; coupling.scheme = "
             "\"semi_implicit\" exchanges twice per interval: use \"explicit\" or \"one_way\"");
  }
  const char* name() const override { return "virtual_mass"; }
  unsigned hooks() const override { return kFluidForce | kAddedMass; }
  unsigned needs() const override { return kNeedFluidVelocity; }

  void add_added_mass(const Particles& p, std::vector<double>& m) override {
    for (size_t i = 0; i < p.size(); ++i) m[i] += coefficient_ * density_ * p.volume[i];
  }

  void add_fluid_force(const Particles& p, const FluidAtParticles& u, Forces& f,
                       std::vector<double>&) override {
    const size_t n = p.size();
    if (ux_.size() == n) {
      for (size_t i = 0; i < n; ++i) {
        if (std::isnan(ux_[i])) continue;  // added this interval: no fluid velocity before it
        const double k = coefficient_ * density_ * p.volume[i] / interval_;
        f.fx[i] += k * (u.ux[i] - ux_[i]);
        f.fy[i] += k * (u.uy[i] - uy_[i]);
        f.fz[i] += k * (u.uz[i] - uz_[i]);
      }
    }
    ux_ = u.ux;
    uy_ = u.uy;
    uz_ = u.uz;
    ++counters_.calls;
    counters_.particle_evaluations += n;
  }

  void renumber(const std::vector<uint32_t>& new_index) override {
    for (auto* v : {&ux_, &uy_, &uz_}) compact(*v, new_index);
  }
  // The beads added have no fluid velocity of the last interval: as every bead at the start,
  // their first interval takes the fluid's acceleration as zero.
  void append(size_t first) override {
    if (ux_.size() != first) return;
    for (auto* v : {&ux_, &uy_, &uz_}) v->resize(first, std::numeric_limits<double>::quiet_NaN());
  }

  void save_state(StateBlock& s, const std::string& prefix) const override {
    Effect::save_state(s, prefix);
    s.put(prefix + "ux", ux_);
    s.put(prefix + "uy", uy_);
    s.put(prefix + "uz", uz_);
  }
  void load_state(const StateBlock& s, const std::string& prefix) override {
    Effect::load_state(s, prefix);
    ux_ = s.reals_of(prefix + "ux");
    uy_ = s.reals_of(prefix + "uy", ux_.size());
    uz_ = s.reals_of(prefix + "uz", ux_.size());
  }

 private:
  double coefficient_, density_, interval_;
  std::vector<double> ux_, uy_, uz_;  // the fluid velocity at each particle at the last exchange
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::EffectRegistry, "virtual_mass", coflux::dem::VirtualMass)
