#include "dem_node/solver/cell_vorticity.hpp"

#include <array>

namespace coflux::dem {

void cell_vorticity(const Grid& g, const PeriodicBox& box, const double* u,
                    std::vector<double>& out) {
  out.assign(3 * g.cells(), 0.0);
  const auto h = g.spacing();
  const std::array<int, 3> n = g.n;
  // d(component c)/d(axis a) at cell (i, j, k).
  auto derivative = [&](std::array<int, 3> at, int a, int c) {
    if (n[a] == 1) return 0.0;  // one cell across: the field does not vary along a
    std::array<int, 3> lo = at, hi = at;
    double span = 2.0 * h[a];
    if (box.periodic(a)) {
      lo[a] = (at[a] + n[a] - 1) % n[a];
      hi[a] = (at[a] + 1) % n[a];
    } else if (at[a] == 0) {
      hi[a] = 1, span = h[a];
    } else if (at[a] == n[a] - 1) {
      lo[a] = n[a] - 2, span = h[a];
    } else {
      --lo[a], ++hi[a];
    }
    return (u[3 * g.index(hi[0], hi[1], hi[2]) + c] - u[3 * g.index(lo[0], lo[1], lo[2]) + c]) /
           span;
  };
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const std::array<int, 3> at{i, j, k};
        double* w = out.data() + 3 * g.index(i, j, k);
        w[0] = derivative(at, 1, 2) - derivative(at, 2, 1);  // dw/dy - dv/dz
        w[1] = derivative(at, 2, 0) - derivative(at, 0, 2);  // du/dz - dw/dx
        w[2] = derivative(at, 0, 1) - derivative(at, 1, 0);  // dv/dx - du/dy
      }
}

}  // namespace coflux::dem
