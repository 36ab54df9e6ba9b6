#include "dem_node/solver/plane_of_motion.hpp"

#include <cmath>
#include <cstdio>

namespace coflux::dem {

void PlaneOfMotion::check(const scene::Scene& s, const Particles& p, const std::string& key) const {
  if (!active()) return;
  const std::vector<double>* x[3] = {&p.x, &p.y, &p.z};
  const std::vector<double>* v[3] = {&p.vx, &p.vy, &p.vz};
  const char axis = char('x' + normal);
  for (size_t i = 0; i < p.size(); ++i) {
    // Exactly on the plane: contacts stay in it only if every centre has the same coordinate.
    if ((*x[normal])[i] != coordinate) {
      char b[256];
      std::snprintf(b, sizeof b,
                    "particle %zu is at %c = %.17g m, off the discs' plane %c = %.17g m (the "
                    "domain's mid-plane)",
                    i, axis, (*x[normal])[i], axis, coordinate);
      s.fail(key, b);
    }
    if ((*v[normal])[i] != 0.0)
      s.fail(s.has("particles.velocities") ? "particles.velocities" : key,
             "particle " + std::to_string(i) + " moves across the discs' plane (v" +
                 std::string(1, axis) + " = " + std::to_string((*v[normal])[i]) +
                 " m/s); discs move in the plane only");
  }
}

}  // namespace coflux::dem
