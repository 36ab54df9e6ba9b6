#include "dem_node/solver/walls.hpp"

#include <array>

#include "common/scene.hpp"

namespace coflux::dem {

std::vector<Wall> walls_from_scene(const scene::Scene& s, const Grid& g) {
  std::vector<Wall> walls;
  static const std::array<const char*, 6> faces{"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
  for (const auto& name : s.get_strings("walls.planes"))
    for (int f = 0; f < 6; ++f)
      if (name == faces[f]) {
        Wall w;
        w.name = name;
        w.axis = f / 2;
        w.side = f % 2 == 0 ? 1.0 : -1.0;
        w.position = f % 2 == 0 ? g.lo[w.axis] : g.hi[w.axis];
        walls.push_back(w);
      }
  if (s.has("walls.cylinder_radius")) {
    if (!s.has("walls.cylinder_axis"))
      s.fail("walls.cylinder_radius", "needs walls.cylinder_axis = [x, y], the column's axis in m");
    const auto axis = s.get_doubles("walls.cylinder_axis");
    if (axis.size() != 2)
      s.fail("walls.cylinder_axis", "must be [x, y], the position of the vertical axis in m, got " +
                                        std::to_string(axis.size()) + " numbers");
    Wall w;
    w.shape = Wall::Shape::kCylinder;
    w.name = "cylinder";
    w.cx = axis[0];
    w.cy = axis[1];
    w.radius = s.get_double("walls.cylinder_radius");
    if (w.cx - w.radius < g.lo.x() || w.cx + w.radius > g.hi.x() || w.cy - w.radius < g.lo.y() ||
        w.cy + w.radius > g.hi.y())
      s.fail("walls.cylinder_radius", "the column (axis at [" + std::to_string(w.cx) + ", " +
                                          std::to_string(w.cy) + "] m) must fit inside the domain");
    walls.push_back(w);
  } else if (s.has("walls.cylinder_axis")) {
    s.fail("walls.cylinder_axis", "needs walls.cylinder_radius, the column's inner radius in m");
  }
  return walls;
}

}  // namespace coflux::dem
