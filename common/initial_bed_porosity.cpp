#include "common/initial_bed_porosity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "common/bead_sizes.hpp"
#include "common/scene.hpp"
#include "common/scene_grid.hpp"

namespace coflux {

double initial_bed_porosity(const scene::Scene& s) {
  const double vp = BeadSizes::from_scene(s).mean_volume();
  const std::string init = s.get_string("particles.init");
  if (init == "lattice") {
    const double d_pitch = s.get_double("particles.diameter");
    const double pitch = s.has("particles.lattice_spacing")
                             ? s.get_double("particles.lattice_spacing")
                             : 1.05 * d_pitch;
    // A cubic lattice holds one bead per pitch^3, an fcc one four per (sqrt(2) pitch)^3.
    const double per_bead = s.get_string("particles.lattice_kind") == "fcc"
                                ? std::pow(std::numbers::sqrt2 * pitch, 3) / 4.0
                                : pitch * pitch * pitch;
    return 1.0 - vp / per_bead;
  }
  if (init == "list" && s.has("particles.positions")) {
    const Grid g = grid_from_scene(s);
    std::vector<double> solid(g.cells(), 0.0);
    for (const auto& x : s.get_vec3_list("particles.positions"))
      if (g.contains(x)) solid[g.cell_of(x)] += vp / g.cell_volume();
    return 1.0 - *std::max_element(solid.begin(), solid.end());
  }
  return 1.0;
}

}  // namespace coflux
