#pragma once
// What happens on each of the six faces of the box (scene keys fluid.boundary_<axis>_<lo|hi>):
//   wall      no slip, u = u_wall (tangential, fluid.wall_velocity_<face>), no flux;
//   slip      free slip: no flux, zero tangential stress;
//   inlet     superficial velocity U(t) along the inward normal (fluid.inlet_velocity or the
//             (t, U) table fluid.inlet_table), zero tangential velocity;
//   outlet    pressure p = fluid.outlet_pressure, zero normal gradient of the velocity;
//   periodic  the opposite face must be periodic too.
// An axis with a single cell is periodic whatever its keys say: that is how a scene is 2-D or 1-D.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "fluid_node/solver/models/vans/mac_layout.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::fluid::vans {

enum class BoundaryKind { Wall, Slip, Inlet, Outlet, Periodic };

struct FaceBoundary {
  BoundaryKind kind = BoundaryKind::Wall;
  Eigen::Vector3d wall_velocity = Eigen::Vector3d::Zero();
};

class Boundaries {
 public:
  Boundaries(const scene::Scene& s, const std::array<int, 3>& cells);

  // side 0 = lower face of the axis, 1 = upper.
  const FaceBoundary& face(int axis, int side) const { return faces_[2 * axis + side]; }
  bool periodic(int axis) const { return faces_[2 * axis].kind == BoundaryKind::Periodic; }
  bool has_outlet() const;
  // Superficial inlet velocity at time t (m/s), from the table when one is given.
  double inlet_velocity(double t) const;
  double outlet_pressure() const { return outlet_pressure_; }

  static const char* face_name(int axis, int side);

 private:
  std::array<FaceBoundary, 6> faces_;
  double inlet_velocity_ = 0.0, outlet_pressure_ = 0.0;
  std::vector<double> table_t_, table_u_;
};

// One MAC face as for_each_face hands it over: its axis, its face-grid index p (which is also the
// index of the cell above it while p[axis] < n[axis]), its index in the axis's face array, and the
// cells below and above it along the axis.
struct MacFace {
  int axis;
  std::array<int, 3> p;
  size_t face;
  size_t left, right;
};

// Calls f(const MacFace&) for every face of the MAC grid, axis by axis in face-array order. A
// boundary face's two cells are the one inside it, twice, or on a periodic axis the two across the
// wrap. Inline and templated, as the solver's per-substep loops call it.
template <class F>
inline void for_each_face(const MacLayout& mac, const Boundaries& bc, F&& f) {
  for (int a = 0; a < 3; ++a) {
    const auto d = mac.face_dims(a);
    const int n = mac.n[a];
    const bool wrap = bc.periodic(a);
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) {
          std::array<int, 3> r{i, j, k}, l{i, j, k};
          --l[a];
          if (r[a] == n) r[a] = wrap ? 0 : n - 1;
          if (l[a] < 0) l[a] = wrap ? n - 1 : 0;
          f(MacFace{a,
                    {i, j, k},
                    mac.face(a, i, j, k),
                    mac.cell(l[0], l[1], l[2]),
                    mac.cell(r[0], r[1], r[2])});
        }
  }
}

// Calls f(a, side, p) for every normal face p (face indices along axis a) on a pressure-outlet
// side of the domain, walking only that boundary plane.
template <class F>
void for_each_outlet_face(const Boundaries& bc, const MacLayout& mac, F&& f) {
  for (int a = 0; a < 3; ++a) {
    if (bc.periodic(a)) continue;
    for (int side = 0; side < 2; ++side) {
      if (bc.face(a, side).kind != BoundaryKind::Outlet) continue;
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      std::array<int, 3> p{};
      p[a] = side == 0 ? 0 : mac.n[a];
      for (p[c] = 0; p[c] < mac.n[c]; ++p[c])
        for (p[b] = 0; p[b] < mac.n[b]; ++p[b]) f(a, side, p);
    }
  }
}

}  // namespace coflux::fluid::vans
