// Gravity: m g on every particle, every substep (buoyancy is the pressure-gradient effect's).
#include "common/scene.hpp"
#include "dem_node/solver/effect.hpp"

namespace coflux::dem {
namespace {

class Gravity final : public Effect {
 public:
  explicit Gravity(const scene::Scene& s) : g_(s.get_vec3("gravity.g")) {}
  const char* name() const override { return "gravity"; }
  unsigned hooks() const override { return kBodyForce; }

  void add_body_force(const Particles& p, Forces& f) override {
    const size_t n = p.size();
    for (size_t i = 0; i < n; ++i) {
      f.fx[i] += p.mass[i] * g_.x();
      f.fy[i] += p.mass[i] * g_.y();
      f.fz[i] += p.mass[i] * g_.z();
    }
    ++counters_.calls;
    counters_.particle_evaluations += n;
  }

 private:
  Eigen::Vector3d g_;
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::EffectRegistry, "gravity", coflux::dem::Gravity)
