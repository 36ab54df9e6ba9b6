#pragma once
// A porosity (void fraction) model (dem.porosity_model) decides how each particle's volume is
// spread over the coupling grid, as CSR weights (coupling_weights.hpp). The same weights sum the
// particle forces per cell and interpolate the fluid to the particles, so every model keeps the
// exchange equal and opposite. Every model conserves solid volume: each particle's weights sum to
// 1, and what of a particle lies beyond a face of the domain is reflected back into the domain
// (the face is a wall or the column's end: the solid cannot be beyond it), so the solid volume
// summed over the cells is the particles' volume to round-off.
#include "common/grid.hpp"
#include "common/registry.hpp"
#include "dem_node/solver/coupling_weights.hpp"
#include "dem_node/solver/particles.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::dem {

class PorosityModel {
 public:
  static constexpr const char* kind = "porosity model";
  virtual ~PorosityModel() = default;
  virtual const char* name() const = 0;
  // Fills w for all particles (reusing its storage). Throws std::runtime_error naming the particle
  // when a centre has left the domain.
  virtual void weights(const Particles& p, const Grid& g, CouplingWeights& w) const = 0;
};

using PorosityModelRegistry = Registry<PorosityModel, const scene::Scene&>;

// Throws std::runtime_error naming particle i when its centre is outside the domain.
void require_inside(const Particles& p, size_t i, const Grid& g);

// x folded back into [lo, hi] by reflection at the faces (a mirror, as many times as needed).
inline double reflect_into(double x, double lo, double hi) {
  for (int k = 0; k < 8 && (x < lo || x > hi); ++k) x = x < lo ? 2 * lo - x : 2 * hi - x;
  return x;
}

}  // namespace coflux::dem
