#include "dem_node/solver/coupling_weights.hpp"

#include <sstream>
#include <stdexcept>

#include "dem_node/solver/porosity_model.hpp"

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

void spill_into_column(const ColumnCells& column, const CouplingWeights& in, CouplingWeights& out) {
  const size_t n = in.offset.empty() ? 0 : in.offset.size() - 1;
  out.offset.resize(in.offset.size());
  out.cell.clear();
  out.weight.clear();
  for (size_t i = 0; i < n; ++i) {
    out.offset[i] = uint32_t(out.cell.size());
    for (uint32_t e = in.offset[i]; e < in.offset[i + 1]; ++e) {
      const size_t c = in.cell[e];
      if (column.open(c)) {
        out.cell.push_back(uint32_t(c));
        out.weight.push_back(in.weight[e]);
      } else {
        column.for_each_spill(c, [&](size_t to, double fraction) {
          out.cell.push_back(uint32_t(to));
          out.weight.push_back(in.weight[e] * fraction);
        });
      }
    }
  }
  if (n > 0) out.offset[n] = uint32_t(out.cell.size());
}

}  // namespace coflux::dem
