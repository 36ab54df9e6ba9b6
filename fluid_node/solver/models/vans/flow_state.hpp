#pragma once
// The fluid state the effects read: interstitial velocity on the MAC faces, porosity at cells and
// faces, the boundaries, the fluid's properties. Velocities off the grid (one or two layers past
// a boundary, as the stencils ask) come from ghost values set by the boundary kind: an
// extrapolation through the wall velocity (wall) or through zero (inlet, no tangential inflow), a
// mirror (slip, outlet), a wrap on a periodic axis.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fluid_node/solver/models/vans/boundaries.hpp"
#include "fluid_node/solver/models/vans/mac_layout.hpp"

namespace coflux::fluid::vans {

// Zhou, Kuang, Chu & Yu (2010), J. Fluid Mech. 661: in model A the particles feel the whole
// pressure gradient (-V_p grad p) beside the drag and the fluid stress is eps*tau; in model B the
// particles feel only the hydrostatic part (buoyancy) and a drag that already carries the rest,
// and the fluid stress is tau.
enum class VansModel { A, B };

// A vertical cylindrical column (walls.cylinder_axis, walls.cylinder_radius: the keys the DEM's
// cylinder wall reads, so that both sides see one column), cut as common/column_cells.hpp says:
// a masked cell is solid; a face that touches a solid cell is closed (u = 0, no flux, not solved);
// an open cell's porosity is at most its open share.
struct ColumnMask {
  bool active = false;
  double cx = 0.0, cy = 0.0, radius = 0.0;
  std::vector<uint8_t> solid;                  // per cell
  std::vector<double> share;                   // per cell: open share of V_cell (1 when solid)
  std::array<std::vector<uint8_t>, 3> closed;  // per face
};

// A face an effect holds at a target velocity after the explicit update (direct forcing); the
// projection then moves it like any fluid face. force_density is what holding it took,
// rho eps (target - u_predicted) / dt in N/m^3, filled in by the substep.
struct HeldFace {
  int axis;
  size_t face;
  double target;
  double force_density = 0.0;
};

struct FlowState {
  explicit FlowState(const MacLayout& m, const Boundaries& b)
      : mac(m),
        bc(b),
        u(make_face_field(m)),
        eps_face(make_face_field(m, 1.0)),
        share_face(make_face_field(m, 1.0)),
        eps(m.cells(), 1.0) {}

  MacLayout mac;
  const Boundaries& bc;
  double density = 1000.0, viscosity = 1e-3, time = 0.0;
  VansModel model = VansModel::B;
  FaceField u;         // interstitial velocity, m/s
  FaceField eps_face;  // porosity at the faces
  // The column's open share at the faces where it applies (a column and particles), else 1: the
  // fluid in a cut cell feels share * grad p and its weight less share * rho g; the wall takes
  // the rest, as the particles take theirs through the coupling force.
  FaceField share_face;
  std::vector<double> eps;                       // porosity at the cells
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();  // domain corner, m
  ColumnMask column;
  // The faces held in the last substep, in the order the effects held them, with the force each
  // took (an effect reads its reaction from here in the next substep).
  std::vector<HeldFace> held;

  bool solid_cell(size_t c) const { return column.active && column.solid[c]; }
  bool closed_face(int a, size_t f) const { return column.active && column.closed[a][f]; }
  bool closed_face(int a, const std::array<int, 3>& p) const {
    if (!column.active) return false;
    for (int b = 0; b < 3; ++b)
      if (p[b] < 0 || p[b] >= mac.face_dims(a)[b]) return false;
    return column.closed[a][mac.face(a, p[0], p[1], p[2])];
  }
  // Distance from the centre of open a-face p to the column wall along dir * e_b (b = x or y), in
  // units of h_b, bounded below by 1/2: the linear ghost through the true wall,
  //   u_g = u (1 - 1/delta),
  // then never weighs more than a wall half a cell away, which keeps the explicit viscous bound of
  // the uniform stencil (the diagonal is at most 2/h^2 per direction either way). Above by 1: a
  // wall further than the next face (a face normal to b) leaves that face's u = 0 where it is.
  double wall_fraction(int a, const std::array<int, 3>& p, int b, int dir) const {
    double x[2];
    const auto at = mac.face_position(a, p);
    for (int d = 0; d < 2; ++d) x[d] = lo[d] + at[size_t(d)];
    const double px = x[0] - column.cx, py = x[1] - column.cy;
    const double dx = b == 0 ? dir : 0.0, dy = b == 1 ? dir : 0.0;
    // |p + t d| = R, t > 0; p is inside the column, so the root is real and positive.
    const double pd = px * dx + py * dy, pp = px * px + py * py;
    const double t = -pd + std::sqrt(std::max(0.0, pd * pd - pp + column.radius * column.radius));
    return std::clamp(t / mac.spacing(b), 0.5, 1.0);  // a column needs a uniform grid
  }

  // Interstitial velocity along axis a at face-grid index (i, j, k) where any index may lie up to
  // two layers outside the face grid. The first ghost layer past a wall or inlet is the quadratic
  // extrapolation through the wall value and the two interior values,
  //   u_g = (8 u_w - 6 u_1 + u_2) / 3,
  // so the wall shear is second order (exact for a parabolic profile); on a stretched axis the
  // same parabola through the wall and the two interior values at their own distances, read at
  // the mirror of the first. The second layer, which only limiters read, is the linear mirror
  // 2 u_w - u_2.
  double velocity(int a, const std::array<int, 3>& ijk) const {
    // Most reads are inside the face grid; the ghost rules are kept out of their way, as the
    // stencils' reads are a large share of a resolved flow's run.
    const auto d = mac.face_dims(a);
    if (unsigned(ijk[0]) < unsigned(d[0]) && unsigned(ijk[1]) < unsigned(d[1]) &&
        unsigned(ijk[2]) < unsigned(d[2]))
      return u[a][size_t(ijk[0]) + size_t(d[0]) * (size_t(ijk[1]) + size_t(d[1]) * size_t(ijk[2]))];
    return ghost_velocity(a, ijk);
  }

  // velocity() for an index outside the face grid.
  double ghost_velocity(int a, std::array<int, 3> ijk) const {
    {
      int& x = ijk[a];
      const int nf = mac.n[a];  // faces 0..nf
      if (x < 0 || x > nf) {
        if (bc.periodic(a)) {
          x = ((x % nf) + nf) % nf;
        } else if (bc.face(a, x < 0 ? 0 : 1).kind == BoundaryKind::Slip) {
          // A slip face is a mirror plane: the normal velocity beyond it is the odd image.
          x = x < 0 ? -x : 2 * nf - x;
          return -velocity(a, ijk);
        } else {
          x = x < 0 ? 0 : nf;  // the boundary face itself (only limiters read this far)
        }
      }
    }
    for (int b = 0; b < 3; ++b) {
      if (b == a) continue;
      int& x = ijk[b];
      const int nc = mac.n[b];
      if (x >= 0 && x < nc) continue;
      if (bc.periodic(b)) {
        x = ((x % nc) + nc) % nc;
        continue;
      }
      const int side = x < 0 ? 0 : 1;
      const int dist = side == 0 ? -x : x - (nc - 1);  // 1 or 2 layers out
      const int inner1 = side == 0 ? 0 : nc - 1, inner2 = side == 0 ? 1 : nc - 2;
      const FaceBoundary& f = bc.face(b, side);
      auto at = [&](int layer) {
        auto q = ijk;
        q[b] = layer;
        return velocity(a, q);
      };
      if (f.kind == BoundaryKind::Wall || f.kind == BoundaryKind::Inlet) {
        const double uw = f.kind == BoundaryKind::Wall ? f.wall_velocity[a] : 0.0;
        if (dist == 1) {
          if (mac.uniform) return (8.0 * uw - 6.0 * at(inner1) + at(inner2)) / 3.0;
          const double w1 = mac.h(b, inner1), w2 = mac.h(b, inner2);
          const double s1 = 0.5 * w1, s2 = w1 + 0.5 * w2, x = -0.5 * w1;
          const double l0 = (x - s1) * (x - s2) / (s1 * s2);
          const double l1 = x * (x - s2) / (s1 * (s1 - s2));
          const double l2 = x * (x - s1) / (s2 * (s2 - s1));
          return l0 * uw + l1 * at(inner1) + l2 * at(inner2);
        }
        return 2.0 * uw - at(inner2);
      }
      return at(dist == 1 ? inner1 : inner2);  // slip, outlet: mirror
    }
    return u[a][mac.face(a, ijk[0], ijk[1], ijk[2])];
  }

  // Along b, the distances from cell centre i (where the a-faces with b != a sit) to the centres
  // below and above; past a wall, inlet or outlet the ghost mirrors the boundary cell. For
  // second differences on a stretched axis: d2u = ((u+ - u)/above - (u - u-)/below) / mean.
  std::array<double, 2> centre_gaps(int b, int i) const {
    const int nb = mac.n[b];
    const bool periodic = bc.periodic(b);
    return {i == 0 && !periodic ? mac.h(b, 0) : mac.gap(b, i),
            i == nb - 1 && !periodic ? mac.h(b, nb - 1) : mac.gap(b, i + 1)};
  }
  // The same for the a-face at p and its neighbours along b (along a: the cells either side).
  std::array<double, 2> face_gaps(int a, const std::array<int, 3>& p, int b) const {
    if (b != a) return centre_gaps(b, p[b]);
    return {mac.h(a, p[a] > 0 ? p[a] - 1 : mac.n[a] - 1), mac.h(a, p[a] < mac.n[a] ? p[a] : 0)};
  }

  // Does the momentum equation move this face, or does a boundary prescribe it?
  bool solved_face(int a, int i_a) const {
    if (bc.periodic(a)) return i_a < mac.n[a];
    return i_a > 0 && i_a < mac.n[a];
  }
};

}  // namespace coflux::fluid::vans
