// What VansSolver hands out at the cell centres (FluidModel::fields): the interstitial velocity,
// the mean of each cell's two faces, and the pressure gradient, hydrostatic part included.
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
          velocity[3 * c + a] = 0.5 * (state_.u[a][mac_.face(a, lo[0], lo[1], lo[2])] +
                                       state_.u[a][mac_.face(a, hi[0], hi[1], hi[2])]);
        }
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
  for (int k = 0; k < mac_.n[2]; ++k)
    for (int j = 0; j < mac_.n[1]; ++j)
      for (int i = 0; i < mac_.n[0]; ++i) {
        const size_t c = mac_.cell(i, j, k);
        for (int a = 0; a < 3; ++a) {
          std::array<int, 3> lo{i, j, k}, hi{i, j, k};
          ++hi[a];
          double dynamic = 0.0;
          if (mac_.n[a] > 1 && !state_.solid_cell(c)) {
            // Next to the column's wall the closed face has no pressure gradient to offer; the
            // open one stands for the cell.
            const bool lo_open = !state_.closed_face(a, lo), hi_open = !state_.closed_face(a, hi);
            if (lo_open && hi_open)
              dynamic = 0.5 * (face_gradient(a, lo) + face_gradient(a, hi));
            else if (lo_open || hi_open)
              dynamic = face_gradient(a, lo_open ? lo : hi);
          }
          pressure_gradient[3 * c + a] = rho * g_hydro_[a] + dynamic;
        }
      }
}

}  // namespace coflux::fluid::vans
