#pragma once
// The particle solver as a library, knowing nothing of DDS: dem_node binds it to the bus and the
// tests drive it directly.
//
// One coupling interval (explicit, Scheme 3 of the paper): couple() reads the fluid at t_k,
// computes the porosity and every particle's fluid force, and sums them per cell for the fluid
// (force_on_fluid = -sum of particle forces); advance() then moves the particles to t_k + dt in
// substeps with those fluid forces frozen, so the impulse each side receives is equal and opposite
// by construction.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/grid.hpp"
#include "dem_node/coupling_weights.hpp"
#include "dem_node/effect.hpp"
#include "dem_node/particles.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::dem {

struct FluidView {
  const double* velocity = nullptr;           // 3 per cell, interstitial, m/s
  const double* pressure_gradient = nullptr;  // 3 per cell, Pa/m
  double density = 0.0;
  double viscosity = 0.0;
};

struct CellSums {
  std::vector<double> porosity;        // 1 per cell
  std::vector<double> solid_velocity;  // 3 per cell, volume-weighted mean, m/s
  std::vector<double> force_on_fluid;  // 3 per cell, N
  std::vector<double> beta;            // 1 per cell, kg/(m^3 s)
  Eigen::Vector3d force_on_particles = Eigen::Vector3d::Zero();
  double solid_volume = 0.0;
};

class DemSolver {
 public:
  DemSolver(const scene::Scene& scene, const Grid& grid);
  ~DemSolver();

  const CellSums& couple(const FluidView& fluid);
  // Returns the impulse (N s) the fluid forces delivered to the particles over dt.
  Eigen::Vector3d advance(double dt);

  const Particles& particles() const { return p_; }
  double time() const { return t_; }
  std::vector<std::string> active_effects() const;
  // Metrics the scene asked for (output.metrics), effect counters, step counters.
  nlohmann::json report() const;

 private:
  void interpolate_fluid(const FluidView& fluid);

  Grid grid_;
  Particles p_;
  Forces fluid_force_, body_force_;
  FluidAtParticles at_;
  std::vector<double> drag_coefficient_;
  CouplingWeights weights_;
  CellSums sums_;
  std::vector<std::unique_ptr<Effect>> effects_;
  std::vector<Effect*> fluid_force_effects_, body_force_effects_;
  unsigned needs_ = 0;
  int substeps_ = 1;
  double t_ = 0.0;
  uint64_t intervals_ = 0, substeps_done_ = 0;
  std::vector<std::string> metrics_;
};

}  // namespace coflux::dem
