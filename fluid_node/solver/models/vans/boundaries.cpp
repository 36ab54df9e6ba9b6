#include "fluid_node/solver/models/vans/boundaries.hpp"

#include <algorithm>

#include "common/scene.hpp"
#include "common/scene_keys.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(Key("fluid.outlet_pressure", Kind::Double, "pressure at every outlet face")
                      .or_default("0.0")
                      .in("Pa"))

namespace coflux::fluid::vans {

const char* Boundaries::face_name(int axis, int side) {
  static const char* names[6] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
  return names[2 * axis + side];
}

Boundaries::Boundaries(const scene::Scene& s, const std::array<int, 3>& cells)
    : inlet_velocity_(s.get_double("fluid.inlet_velocity")),
      outlet_pressure_(s.get_double("fluid.outlet_pressure")) {
  for (int a = 0; a < 3; ++a) {
    for (int side = 0; side < 2; ++side) {
      const std::string name = face_name(a, side);
      const std::string kind = s.get_string("fluid.boundary_" + name);
      FaceBoundary& f = faces_[2 * a + side];
      f.wall_velocity = s.get_vec3("fluid.wall_velocity_" + name);
      if (cells[a] == 1) {
        f.kind = BoundaryKind::Periodic;
      } else if (kind == "wall") {
        f.kind = BoundaryKind::Wall;
      } else if (kind == "slip") {
        f.kind = BoundaryKind::Slip;
      } else if (kind == "inlet") {
        f.kind = BoundaryKind::Inlet;
      } else if (kind == "outlet") {
        f.kind = BoundaryKind::Outlet;
      } else {
        f.kind = BoundaryKind::Periodic;
      }
      if (f.wall_velocity[a] != 0.0)
        s.fail("fluid.wall_velocity_" + name,
               "a wall moves only along itself: the component along its normal must be 0");
    }
    if (cells[a] > 1 && (faces_[2 * a].kind == BoundaryKind::Periodic) !=
                            (faces_[2 * a + 1].kind == BoundaryKind::Periodic))
      s.fail(std::string("fluid.boundary_") + face_name(a, 1),
             "periodic on one side of an axis needs periodic on the other");
  }
  if (s.has("fluid.inlet_table")) {
    const auto v = s.get_doubles("fluid.inlet_table");
    if (v.size() < 2 || v.size() % 2 != 0)
      s.fail("fluid.inlet_table", "must hold (t, U) pairs: an even number of values, at least 2");
    for (size_t i = 0; i < v.size(); i += 2) {
      if (!table_t_.empty() && !(v[i] > table_t_.back()))
        s.fail("fluid.inlet_table", "times must increase strictly");
      table_t_.push_back(v[i]);
      table_u_.push_back(v[i + 1]);
    }
  }
}

bool Boundaries::has_outlet() const {
  return std::any_of(faces_.begin(), faces_.end(),
                     [](const FaceBoundary& f) { return f.kind == BoundaryKind::Outlet; });
}

double Boundaries::inlet_velocity(double t) const {
  if (table_t_.empty()) return inlet_velocity_;
  if (t <= table_t_.front()) return table_u_.front();
  if (t >= table_t_.back()) return table_u_.back();
  const size_t i = size_t(std::upper_bound(table_t_.begin(), table_t_.end(), t) - table_t_.begin());
  const double w = (t - table_t_[i - 1]) / (table_t_[i] - table_t_[i - 1]);
  return (1 - w) * table_u_[i - 1] + w * table_u_[i];
}

}  // namespace coflux::fluid::vans
