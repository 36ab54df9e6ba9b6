// Viscous damping (dem.effects = [..., "viscous_damping"]): a force -c m v and a torque -c I w on
// every particle, every substep, with c = viscous_damping.rate (1/s). Not a physical force of the
// beds this code simulates but the field's way to settle a bed (LAMMPS's fix viscous): it drains
// every mode at the same rate, including those no contact law damps, such as a bead spinning about
// the normals of its contacts or rolling without slip in its pocket. Explicit, so c h stays far
// below 2 (the scene check refuses c h above 0.1).
#include "common/scene.hpp"
#include "common/scene_keys.hpp"
#include "dem_node/solver/effect.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(
    Key("viscous_damping.rate", Kind::Double,
        "c of the viscous_damping effect's force -c m v and torque -c I w, to settle a bed")
        .gt(0)
        .or_default("50.0")
        .in("1/s"))

namespace coflux::dem {
namespace {

class ViscousDamping final : public Effect {
 public:
  explicit ViscousDamping(const scene::Scene& s) : rate_(s.get_double("viscous_damping.rate")) {}
  const char* name() const override { return "viscous_damping"; }
  unsigned hooks() const override { return kBodyForce; }

  void add_body_force(const Particles& p, Forces& f) override {
    const size_t n = p.size();
    for (size_t i = 0; i < n; ++i) {
      const double cm = rate_ * p.mass[i];
      f.fx[i] -= cm * p.vx[i];
      f.fy[i] -= cm * p.vy[i];
      f.fz[i] -= cm * p.vz[i];
    }
    if (!f.tx.empty())  // torques are carried only with contacts (soft or NSCD), which spin beads
      for (size_t i = 0; i < n; ++i) {
        const double ci = rate_ * p.inertia[i];
        f.tx[i] -= ci * p.wx[i];
        f.ty[i] -= ci * p.wy[i];
        f.tz[i] -= ci * p.wz[i];
      }
    ++counters_.calls;
    counters_.particle_evaluations += n;
  }

 private:
  double rate_;
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::EffectRegistry, "viscous_damping", coflux::dem::ViscousDamping)
