#pragma once
// The fluid state the effects read: interstitial velocity on the MAC faces, porosity at cells and
// faces, the boundaries, the fluid's properties. Velocities off the grid (one or two layers past
// a boundary, as the stencils ask) come from ghost values set by the boundary kind: an
// extrapolation through the wall velocity (wall) or through zero (inlet, no tangential inflow), a
// mirror (slip, outlet), a wrap on a periodic axis.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "fluid_node/models/vans/boundaries.hpp"
#include "fluid_node/models/vans/mac_layout.hpp"

namespace coflux::fluid::vans {

// Zhou, Kuang, Chu & Yu (2010), J. Fluid Mech. 661: in model A the particles feel the whole
// pressure gradient (-V_p grad p) beside the drag and the fluid stress is eps*tau; in model B the
// particles feel only the hydrostatic part (buoyancy) and a drag that already carries the rest,
// and the fluid stress is tau.
enum class VansModel { A, B };

struct FlowState {
  explicit FlowState(const MacLayout& m, const Boundaries& b)
      : mac(m),
        bc(b),
        u(make_face_field(m)),
        eps_face(make_face_field(m, 1.0)),
        eps(m.cells(), 1.0) {}

  MacLayout mac;
  const Boundaries& bc;
  double density = 1000.0, viscosity = 1e-3, time = 0.0;
  VansModel model = VansModel::B;
  FaceField u;              // interstitial velocity, m/s
  FaceField eps_face;       // porosity at the faces
  std::vector<double> eps;  // porosity at the cells

  // Interstitial velocity along axis a at face-grid index (i, j, k) where any index may lie up to
  // two layers outside the face grid. The first ghost layer past a wall or inlet is the quadratic
  // extrapolation through the wall value and the two interior values,
  //   u_g = (8 u_w - 6 u_1 + u_2) / 3,
  // so the wall shear is second order (exact for a parabolic profile); the second layer, which
  // only limiters read, is the linear mirror 2 u_w - u_2.
  double velocity(int a, std::array<int, 3> ijk) const {
    {
      int& x = ijk[a];
      const int nf = mac.n[a];  // faces 0..nf
      if (x < 0 || x > nf) {
        if (bc.periodic(a)) {
          x = ((x % nf) + nf) % nf;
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
        if (dist == 1) return (8.0 * uw - 6.0 * at(inner1) + at(inner2)) / 3.0;
        return 2.0 * uw - at(inner2);
      }
      return at(dist == 1 ? inner1 : inner2);  // slip, outlet: mirror
    }
    return u[a][mac.face(a, ijk[0], ijk[1], ijk[2])];
  }

  // Does the momentum equation move this face, or does a boundary prescribe it?
  bool solved_face(int a, int i_a) const {
    if (bc.periodic(a)) return i_a < mac.n[a];
    return i_a > 0 && i_a < mac.n[a];
  }
};

}  // namespace coflux::fluid::vans
