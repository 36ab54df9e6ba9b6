#include "saturne_node/solver/manometer.hpp"

namespace coflux::saturne {

double manometer_pressure_drop(const Grid& g, const std::vector<double>& p) {
  const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
  double sum = 0.0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double p0 = p[g.index(i, j, 0)], p1 = p[g.index(i, j, 1)];
      const double q0 = p[g.index(i, j, nz - 1)], q1 = p[g.index(i, j, nz - 2)];
      sum += (p0 + 0.5 * (p0 - p1)) - (q0 + 0.5 * (q0 - q1));
    }
  return sum / (double(nx) * ny);
}

}  // namespace coflux::saturne
