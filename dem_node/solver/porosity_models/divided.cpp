// `divided` porosity: each particle is split into K sub-volumes of equal volume V_i / K, the
// points of a 6 x 6 x 6 lattice over its bounding cube that fall inside the sphere (an even count
// per axis, so a particle centred on a cell face splits evenly), and each sub-volume counts in the
// cell holding its point:
//   eps_c = 1 - sum_i V_i (number of i's points in c) / (K V_c).
// Smooth to about a sixth of a diameter as a particle crosses a face; for particles smaller than
// the cells.
#include <Eigen/Core>
#include <vector>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/solver/periodic_box.hpp"
#include "dem_node/solver/porosity_model.hpp"

namespace coflux::dem {
namespace {

constexpr int kLattice = 6;

class DividedPorosity final : public PorosityModel {
 public:
  explicit DividedPorosity(const scene::Scene& s)
      : box_(PeriodicBox::from_scene(s, grid_from_scene(s))) {
    for (int a = 0; a < kLattice; ++a)
      for (int b = 0; b < kLattice; ++b)
        for (int c = 0; c < kLattice; ++c) {
          const Eigen::Vector3d q((2 * a + 1 - kLattice) / double(kLattice),
                                  (2 * b + 1 - kLattice) / double(kLattice),
                                  (2 * c + 1 - kLattice) / double(kLattice));
          if (q.squaredNorm() <= 1.0) points_.push_back(q);
        }
    share_ = 1.0 / double(points_.size());
  }
  const char* name() const override { return "divided"; }

  void weights(const Particles& p, const Grid& g, CouplingWeights& w) const override {
    const size_t n = p.size();
    w.offset.resize(n + 1);
    w.cell.clear();
    w.weight.clear();
    for (size_t i = 0; i < n; ++i) {
      require_inside(p, i, g);
      w.offset[i] = uint32_t(w.cell.size());
      const double r = 0.5 * p.diameter[i];
      for (const auto& q : points_) {
        // Past a bounded face a point is mirrored back in; past a periodic one it wraps.
        const double xs[3] = {p.x[i] + r * q.x(), p.y[i] + r * q.y(), p.z[i] + r * q.z()};
        Eigen::Vector3d x;
        for (int a = 0; a < 3; ++a)
          x[a] = box_.periodic(a) ? box_.wrap(xs[a], a) : reflect_into(xs[a], g.lo[a], g.hi[a]);
        const uint32_t c = uint32_t(g.cell_of(x));
        // A particle touches few cells: merge by a short linear search over its own entries.
        size_t e = w.offset[i];
        while (e < w.cell.size() && w.cell[e] != c) ++e;
        if (e == w.cell.size()) {
          w.cell.push_back(c);
          w.weight.push_back(0.0);
        }
        w.weight[e] += share_;
      }
    }
    w.offset[n] = uint32_t(w.cell.size());
  }

 private:
  PeriodicBox box_;
  std::vector<Eigen::Vector3d> points_;  // in units of the radius
  double share_ = 0;
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::PorosityModelRegistry, "divided", coflux::dem::DividedPorosity)
