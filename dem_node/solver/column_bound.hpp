#pragma once
// The column's wall (walls.cylinder_axis, walls.cylinder_radius) as a bound on the centres of
// beads of radius r: a centre farther than r_max from the axis puts its bead through the wall.
// The pour (initial_state.cpp) and the insertion regions (insertion.cpp) draw centres inside it.
#include <Eigen/Core>
#include <cmath>

#include "common/scene.hpp"

namespace coflux::dem {

struct ColumnBound {
  bool active = false;  // the scene has a column
  double cx = 0, cy = 0, r_max = 0;

  static ColumnBound from_scene(const scene::Scene& s, double r) {
    ColumnBound c;
    c.active = s.has("walls.cylinder_radius");
    if (c.active) {
      const auto axis = s.get_doubles("walls.cylinder_axis");
      c.cx = axis.at(0);
      c.cy = axis.at(1);
      c.r_max = s.get_double("walls.cylinder_radius") - r;
    }
    return c;
  }
  bool outside(const Eigen::Vector3d& x) const {
    return active && std::hypot(x.x() - cx, x.y() - cy) > r_max;
  }
};

}  // namespace coflux::dem
