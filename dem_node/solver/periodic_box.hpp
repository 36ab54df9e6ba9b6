#pragma once
// The DEM's periodic axes: those the scene makes periodic for the fluid (fluid.boundary_x_lo =
// "periodic", and the same on y or z), so that both sides see one wide bed without side walls.
// Positions wrap into [lo, hi) after each drift; a pair's separation is its nearest image; the
// porosity models fold what a particle spreads past a periodic face into the cells on the other
// side.
#include <array>
#include <cmath>
#include <string>

#include "common/grid.hpp"
#include "common/scene.hpp"

namespace coflux::dem {

struct PeriodicBox {
  std::array<double, 3> lo{}, length{};  // length 0: that axis is not periodic

  static PeriodicBox from_scene(const scene::Scene& s, const Grid& g) {
    PeriodicBox b;
    for (int a = 0; a < 3; ++a) {
      const std::string key = std::string("fluid.boundary_") + char('x' + a) + "_lo";
      if (g.n[a] > 1 && s.has(key) && s.get_string(key) == "periodic") {
        b.lo[a] = g.lo[a];
        b.length[a] = g.hi[a] - g.lo[a];
      }
    }
    return b;
  }
  bool periodic(int a) const { return length[a] > 0.0; }
  bool any() const { return periodic(0) || periodic(1) || periodic(2); }
  void nearest_image(double& dx, double& dy, double& dz) const {
    if (periodic(0)) dx -= length[0] * std::nearbyint(dx / length[0]);
    if (periodic(1)) dy -= length[1] * std::nearbyint(dy / length[1]);
    if (periodic(2)) dz -= length[2] * std::nearbyint(dz / length[2]);
  }
  // x into [lo, lo + length) along a periodic axis a.
  double wrap(double x, int a) const {
    if (!periodic(a)) return x;
    x -= length[a] * std::floor((x - lo[a]) / length[a]);
    return x >= lo[a] + length[a] ? lo[a] : x;  // round-off at the top face
  }
};

}  // namespace coflux::dem
