#pragma once
// A fluid model is what fluid_node advances on the coupling grid: it publishes the velocity and
// pressure gradient at cell centres and takes the particles' cell sums as a momentum source. The
// scene's fluid.model picks one by name; the node around it is the same for every model.
#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "common/grid.hpp"
#include "common/registry.hpp"

namespace coflux::scene {
class Scene;
}
namespace coflux {
struct StateBlock;
}

namespace coflux::fluid {

// The particles' side of one interval, as the fluid reads it.
// The particles' cell sums in one convention, per cell totals (docs/protocol.md, "The interphase
// momentum"): force_on_fluid is what the fluid takes explicitly; with semi_implicit the drag comes
// apart as beta and solid_velocity, -beta (u - u_s) taken at the new velocity. nullptr: not sent.
struct ParticleView {
  const double* porosity = nullptr;        // 1 per cell
  const double* solid_velocity = nullptr;  // 3 per cell, m/s, the velocity the drag pulls toward
  const double* force_on_fluid = nullptr;  // 3 per cell, N
  const double* beta = nullptr;            // 1 per cell, kg/s
};

// What one interval put into the fluid, as the model's own discretization applied it (N s):
// the particles' force on the faces the momentum equation solved, the part of that force a
// boundary took instead (a face the equation does not solve: inlet, outlet, wall, column mask),
// and the coupler's hand-back. docs/protocol.md, "The momentum audit".
struct AppliedMomentum {
  Eigen::Vector3d from_particles = Eigen::Vector3d::Zero();
  Eigen::Vector3d boundary = Eigen::Vector3d::Zero();
  Eigen::Vector3d source = Eigen::Vector3d::Zero();
};

class FluidModel {
 public:
  static constexpr const char* kind = "fluid model";
  virtual ~FluidModel() = default;
  virtual const char* name() const = 0;

  // Interstitial velocity and pressure gradient at the cell centres now (3 per cell each).
  virtual void fields(std::vector<double>& velocity,
                      std::vector<double>& pressure_gradient) const = 0;
  // The velocity alone, for the steps whose exchange leaves the pressure gradient out and where no
  // probe reads it (common/exchanged_fields.hpp): the gradient is the costlier half.
  virtual void velocity_field(std::vector<double>& velocity) const = 0;
  // The pressure at the cell centres now (Pa, 1 per cell), hydrostatic part included, for the
  // record (FluidFields.pressure): the field a user opens beside the velocity.
  virtual void pressure_field(std::vector<double>& pressure) const = 0;
  // Advance by dt with the particles' forces on the fluid and an extra momentum source (N s over
  // the interval, the coupler's correction); returns what the model applied of both over dt,
  // summed where it applied them.
  virtual AppliedMomentum advance(double dt, const ParticleView& particles,
                                  const Eigen::Vector3d& momentum_source) = 0;

  virtual double density() const = 0;
  virtual double viscosity() const = 0;
  virtual nlohmann::json report() const = 0;

  // Checkpoints (fluid_node/solver/checkpoint.cpp): everything the model needs to continue bit for
  // bit, between two coupling intervals. The defaults refuse, naming the model.
  virtual void save_state(StateBlock& s) const;
  virtual void load_state(const StateBlock& s);
};

using FluidModelRegistry = Registry<FluidModel, const scene::Scene&>;

// Builds the model the scene's fluid.model names, on the scene's grid.
std::unique_ptr<FluidModel> make_fluid_model(const scene::Scene& scene);

}  // namespace coflux::fluid
