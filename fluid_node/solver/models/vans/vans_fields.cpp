// What VansSolver hands out at the cell centres (FluidModel::fields): the interstitial velocity
// and the pressure gradient, hydrostatic part included.
// The velocity is the mean of the superficial velocity eps_f u_f of each cell's two faces, over
// the cell's own porosity. The superficial velocity is what continuity keeps smooth; the
// interstitial one jumps where the porosity does. At a bed's top edge the face above a full cell
// has the mean porosity of the bed and the clear water, so the plain mean of the two faces' u
// would hand the top layer's beads a slower stream than the one passing them
// (docs/reference.md, "The cell's velocity and pressure gradient").
// The pressure gradient is the mean of the two faces' gradients, plus, under model A with an
// explicit particle force, the cell's own force density f_c (the particles' and the porous part of
// gravity) less the mean of the two faces' f_f = (f_L + f_R) / 2 (docs/reference.md, the same
// section). The face's gradient balances its own control volume, which straddles two cells; at a
// bed's top edge the clear half of the last face's volume halves its gradient, and the plain mean
// would give the top layer's beads three quarters of the gradient around them. What is left of a
// face's gradient after its particle force (inertia, viscosity) is smooth, so it is that part which
// is averaged. Along a line of cells the corrections add up to zero but for a quarter of the first
// two cells' difference in f at an inlet, so the pressure drop over a column is all but unchanged.
#include "fluid_node/solver/models/vans/vans_solver.hpp"

namespace coflux::fluid::vans {

void VansSolver::velocity_field(std::vector<double>& velocity) const {
  velocity.resize(3 * mac_.cells());
  for (int k = 0; k < mac_.n[2]; ++k)
    for (int j = 0; j < mac_.n[1]; ++j)
      for (int i = 0; i < mac_.n[0]; ++i) {
        const size_t c = mac_.cell(i, j, k);
        const std::array<int, 3> lo{i, j, k};
        for (int a = 0; a < 3; ++a) {
          std::array<int, 3> hi = lo;
          ++hi[a];
          const size_t fl = mac_.face(a, lo[0], lo[1], lo[2]),
                       fh = mac_.face(a, hi[0], hi[1], hi[2]);
          velocity[3 * c + a] = 0.5 *
                                (state_.eps_face[a][fl] * state_.u[a][fl] +
                                 state_.eps_face[a][fh] * state_.u[a][fh]) /
                                state_.eps[c];
        }
      }
}

void VansSolver::pressure_field(std::vector<double>& pressure) const {
  pressure.resize(mac_.cells());
  for (int k = 0; k < mac_.n[2]; ++k)
    for (int j = 0; j < mac_.n[1]; ++j)
      for (int i = 0; i < mac_.n[0]; ++i) {
        const size_t c = mac_.cell(i, j, k);
        const Eigen::Vector3d from_lo(mac_.centre_x[0][size_t(i)], mac_.centre_x[1][size_t(j)],
                                      mac_.centre_x[2][size_t(k)]);
        // p = p' + rho g.(x - lo): fluid.outlet_pressure at the outlet (vans_solver.hpp).
        pressure[c] = pressure_[c] + state_.density * g_hydro_.dot(from_lo);
      }
}

void VansSolver::fields(std::vector<double>& velocity,
                        std::vector<double>& pressure_gradient) const {
  velocity_field(velocity);
  const size_t n = mac_.cells();
  pressure_gradient.resize(3 * n);
  const double rho = state_.density;
  // Gradient of p' on the a-face (i, j, k); at a wall or inlet, that of the next interior face.
  auto face_gradient = [&](int a, std::array<int, 3> r) {
    if (r[a] == mac_.n[a] && bc_.periodic(a)) r[a] = 0;
    if (!state_.solved_face(a, r[a])) {
      const int side = r[a] == 0 ? 0 : 1;
      if (bc_.face(a, side).kind == BoundaryKind::Outlet) {
        Eigen::Vector3d x;
        const auto at = mac_.face_position(a, r);
        for (int b = 0; b < 3; ++b) x[b] = lo_[b] + at[size_t(b)];
        const double pb = bc_.outlet_pressure() - rho * g_hydro_.dot(x - lo_);
        if (side == 1) --r[a];
        const double pc = pressure_[mac_.cell(r[0], r[1], r[2])];
        const double half = 0.5 * mac_.h(a, r[a]);
        return side == 1 ? (pb - pc) / half : (pc - pb) / half;
      }
      r[a] = side == 0 ? 1 : mac_.n[a] - 1;
    }
    auto l = r;
    if (--l[a] < 0) l[a] += mac_.n[a];
    if (r[a] == mac_.n[a]) r[a] = 0;
    return (pressure_[mac_.cell(r[0], r[1], r[2])] - pressure_[mac_.cell(l[0], l[1], l[2])]) /
           mac_.gap(a, r[a]);
  };
  // The force density that varies with the cell's porosity: the particles' and gravity's
  // rho (eps - share) g (effects/gravity.cpp), whose face value is the mean of its two cells'.
  const bool local = !particle_force_density_.empty();
  auto local_force = [&](size_t c, int a) {
    const double share = column_shares_ ? state_.column.share[c] : 1.0;
    return particle_force_density_[3 * c + size_t(a)] + rho * (state_.eps[c] - share) * g_hydro_[a];
  };
  // The same on the face whose gradient face_gradient(a, r) gives.

  auto face_force = [&](int a, std::array<int, 3> r) {
    auto f = [&](const std::array<int, 3>& q) {
      return local_force(mac_.cell(q[0], q[1], q[2]), a);
    };
    if (r[a] == mac_.n[a] && bc_.periodic(a)) r[a] = 0;
    if (!state_.solved_face(a, r[a])) {
      const int side = r[a] == 0 ? 0 : 1;
      if (bc_.face(a, side).kind == BoundaryKind::Outlet) {
        if (side == 1) --r[a];
        return f(r);
      }
      r[a] = side == 0 ? 1 : mac_.n[a] - 1;
    }
    auto l = r;
    if (--l[a] < 0) l[a] += mac_.n[a];
    if (r[a] == mac_.n[a]) r[a] = 0;
    return 0.5 * (f(r) + f(l));
  };
  for (int k = 0; k < mac_.n[2]; ++k)
    for (int j = 0; j < mac_.n[1]; ++j)
      for (int i = 0; i < mac_.n[0]; ++i) {
        const size_t c = mac_.cell(i, j, k);
        for (int a = 0; a < 3; ++a) {
          std::array<int, 3> lo{i, j, k}, hi{i, j, k};
          ++hi[a];
          double dynamic = 0.0;
          if (mac_.n[a] > 1 && !state_.solid_cell(c)) {
            const double own = local ? local_force(c, a) : 0.0;
            // Next to the column's wall the closed face has no pressure gradient to offer; the
            // open one stands for the cell.
            const bool lo_open = !state_.closed_face(a, lo), hi_open = !state_.closed_face(a, hi);
            if (lo_open && hi_open) {
              dynamic = 0.5 * (face_gradient(a, lo) + face_gradient(a, hi));
              if (local) dynamic += own - 0.5 * (face_force(a, lo) + face_force(a, hi));
            } else if (lo_open || hi_open) {
              dynamic = face_gradient(a, lo_open ? lo : hi);
              if (local) dynamic += own - face_force(a, lo_open ? lo : hi);
            }
          }
          pressure_gradient[3 * c + a] = rho * g_hydro_[a] + dynamic;
        }
      }
}

}  // namespace coflux::fluid::vans
