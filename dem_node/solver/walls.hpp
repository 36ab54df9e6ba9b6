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

  // Overlap of a sphere of radius r centred at (x, y, z) when > 0 (touching); a value <= 0 means
  // apart, and is not always the gap. `normal` is set (unit, towards the wall) only when touching.
  double overlap(double x, double y, double z, double r, Eigen::Vector3d& normal) const {
    if (shape == Shape::kPlane) {
      const double gap = side * ((axis == 0 ? x : axis == 1 ? y : z) - position) - r;
      if (gap >= 0) return -gap;
      normal.setZero();
      normal[axis] = -side;
      return -gap;
    }
    const double dx = x - cx, dy = y - cy, rho2 = dx * dx + dy * dy;
    // Most beads of a column are clear of its wall: they cost no square root. The value returned
    // then is only a (negative) sign, not the gap.
    const double inner = radius - r;
    if (inner > 0 && rho2 <= inner * inner) return -1.0;
    const double rho = std::sqrt(rho2), delta = rho + r - radius;
    if (delta <= 0) return delta;
    // On the axis only if the sphere is wider than the column, which the scene check refuses.
    normal = rho > 0 ? Eigen::Vector3d(dx / rho, dy / rho, 0.0) : Eigen::Vector3d::UnitX();
    return delta;
  }
};

// The walls the scene asks for, checked against the domain (scene.fail on the walls keys).
std::vector<Wall> walls_from_scene(const scene::Scene& s, const Grid& g);

}  // namespace coflux::dem
