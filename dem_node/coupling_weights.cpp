#include "dem_node/coupling_weights.hpp"

#include <sstream>
#include <stdexcept>

#include "dem_node/porosity_model.hpp"

namespace coflux::dem {

void require_inside(const Particles& p, size_t i, const Grid& g) {
  const Eigen::Vector3d x(p.x[i], p.y[i], p.z[i]);
  if (g.contains(x)) return;
  std::ostringstream m;
  m << "particle " << i << " left the coupling grid at (" << x.x() << ", " << x.y() << ", " << x.z()
    << ") m; the domain is [" << g.lo.transpose() << "] to [" << g.hi.transpose()
    << "] m (make the domain larger or the run shorter, or close it with [walls])";
  throw std::runtime_error(m.str());
}

void centre_weights(const Particles& p, const Grid& g, CouplingWeights& w) {
  const size_t n = p.size();
  w.offset.resize(n + 1);
  w.cell.resize(n);
  w.weight.assign(n, 1.0);
  for (size_t i = 0; i < n; ++i) {
    require_inside(p, i, g);
    const Eigen::Vector3d x(p.x[i], p.y[i], p.z[i]);
    w.offset[i] = uint32_t(i);
    w.cell[i] = uint32_t(g.cell_of(x));
  }
  w.offset[n] = uint32_t(n);
}

}  // namespace coflux::dem
