#pragma once
// The walls particles collide with ([walls] in the scene): any of the domain's six faces as planes
// (z_hi is the column's closed top) and the inside of a vertical cylinder (the column). Each wall
// reports, for a sphere, how deep it overlaps and the unit normal from the sphere's centre
// towards the wall; the contact model then treats the wall as a body of infinite mass.
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "common/grid.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::dem {

struct Wall {
  enum class Shape { kPlane, kCylinder } shape = Shape::kPlane;
  std::string name;           // "z_lo", ..., "cylinder"
  int axis = 2;               // plane: the axis it is normal to
  double position = 0.0;      // plane: its coordinate on that axis, m
  double side = 1.0;          // plane: +1 if particles live above it (a lower face), -1 below
  double cx = 0.0, cy = 0.0;  // cylinder: axis position, m
  double radius = 0.0;        // cylinder: inner radius, m

  // Overlap of a sphere of radius r centred at (x, y, z); > 0 when touching. `normal` is set
  // (unit, towards the wall) only then.
  double overlap(double x, double y, double z, double r, Eigen::Vector3d& normal) const {
    if (shape == Shape::kPlane) {
      const double gap = side * ((axis == 0 ? x : axis == 1 ? y : z) - position) - r;
      if (gap >= 0) return -gap;
      normal.setZero();
      normal[axis] = -side;
      return -gap;
    }
    const double dx = x - cx, dy = y - cy, rho = std::sqrt(dx * dx + dy * dy);
    const double delta = rho + r - radius;
    if (delta <= 0) return delta;
    // On the axis only if the sphere is wider than the column, which the scene check refuses.
    normal = rho > 0 ? Eigen::Vector3d(dx / rho, dy / rho, 0.0) : Eigen::Vector3d::UnitX();
    return delta;
  }
};

// The walls the scene asks for, checked against the domain (scene.fail on the walls keys).
std::vector<Wall> walls_from_scene(const scene::Scene& s, const Grid& g);

}  // namespace coflux::dem
