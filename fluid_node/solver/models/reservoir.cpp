// `reservoir`: a fluid so large that the particles do not change it. Its velocity is prescribed
// by the scene (fluid.velocity, still or uniform), its pressure is hydrostatic (grad p = rho_f g).
// It still receives the particles' cell sums and reports the impulse they put on it, so the
// coupler's audit of Newton's third law is the same as with a real solver. This is the honest
// model for one-way coupling and for a particle in a large tank.
#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "common/state_block.hpp"
#include "fluid_node/solver/fluid_model.hpp"

namespace coflux::fluid {
namespace {

class Reservoir final : public FluidModel {
 public:
  explicit Reservoir(const scene::Scene& s)
      : grid_(grid_from_scene(s)),
        u_(s.get_vec3("fluid.velocity")),
        g_(s.get_vec3("gravity.g")),
        rho_(s.get_double("fluid.density")),
        mu_(s.get_double("fluid.viscosity")) {}

  const char* name() const override { return "reservoir"; }
  double density() const override { return rho_; }
  double viscosity() const override { return mu_; }

  void fields(std::vector<double>& velocity,
              std::vector<double>& pressure_gradient) const override {
    const size_t n = grid_.cells();
    velocity.resize(3 * n);
    pressure_gradient.resize(3 * n);
    for (size_t c = 0; c < n; ++c)
      for (int a = 0; a < 3; ++a) {
        velocity[3 * c + a] = u_[a];
        pressure_gradient[3 * c + a] = rho_ * g_[a];
      }
  }

  // Hydrostatic, zero at the domain's lower corner: a reservoir holds no other pressure.
  void pressure_field(std::vector<double>& pressure) const override {
    pressure.resize(grid_.cells());
    for (int k = 0; k < grid_.n[2]; ++k)
      for (int j = 0; j < grid_.n[1]; ++j)
        for (int i = 0; i < grid_.n[0]; ++i)
          pressure[grid_.index(i, j, k)] = rho_ * g_.dot(grid_.centre(i, j, k) - grid_.lo);
  }

  void velocity_field(std::vector<double>& velocity) const override {
    velocity.resize(3 * grid_.cells());
    for (size_t c = 0; c < grid_.cells(); ++c)
      for (int a = 0; a < 3; ++a) velocity[3 * c + a] = u_[a];
  }

  // A reservoir solves no momentum equation: the particles' force and the hand-back go to its
  // far boundary, which holds the flow as prescribed. Both are reported as the boundary's.
  AppliedMomentum advance(double dt, const ParticleView& p,
                          const Eigen::Vector3d& momentum_source) override {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    const size_t n = grid_.cells();
    for (size_t c = 0; c < n; ++c) {
      f += Eigen::Vector3d(p.force_on_fluid[3 * c], p.force_on_fluid[3 * c + 1],
                           p.force_on_fluid[3 * c + 2]);
      // semi_implicit: the drag comes apart (docs/protocol.md, "The interphase momentum"), at the
      // reservoir's own velocity, which no force changes.
      if (p.beta != nullptr && p.solid_velocity != nullptr)
        for (int a = 0; a < 3; ++a) f[a] -= p.beta[c] * (u_[a] - p.solid_velocity[3 * c + a]);
    }
    received_ += f * dt;
    corrections_ += momentum_source;
    ++intervals_;
    AppliedMomentum a;
    a.boundary = f * dt;
    a.source = momentum_source;
    return a;
  }

  // Prescribed flow: only the counters of what it received carry over.
  void save_state(StateBlock& s) const override {
    s.put_vec3("reservoir.received", received_);
    s.put_vec3("reservoir.corrections", corrections_);
    s.put_count("reservoir.intervals", intervals_);
  }
  void load_state(const StateBlock& s) override {
    received_ = s.vec3("reservoir.received");
    corrections_ = s.vec3("reservoir.corrections");
    intervals_ = s.count("reservoir.intervals");
  }

  nlohmann::json report() const override {
    return {{"metrics", nlohmann::json::object()},
            {"effects", nlohmann::json::object()},
            {"counters",
             {{"intervals", intervals_},
              {"impulse_received", {received_.x(), received_.y(), received_.z()}},
              {"momentum_source_total", {corrections_.x(), corrections_.y(), corrections_.z()}}}}};
  }

 private:
  Grid grid_;
  Eigen::Vector3d u_, g_;
  double rho_, mu_;
  Eigen::Vector3d received_ = Eigen::Vector3d::Zero(), corrections_ = Eigen::Vector3d::Zero();
  uint64_t intervals_ = 0;
};

}  // namespace
}  // namespace coflux::fluid

COFLUX_REGISTER(coflux::fluid::FluidModelRegistry, "reservoir", coflux::fluid::Reservoir)
