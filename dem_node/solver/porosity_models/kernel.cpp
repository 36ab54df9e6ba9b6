// `kernel` porosity: each particle's volume is smeared by a separable hat kernel of half-width b_a
// along each axis a, so it reaches beyond its own cell; for particles as large as or larger than
// the cells, where counting whole particles per cell makes eps meaningless. With the 1-D hat
//   K(s) = (1 - |s|/b) / b  for |s| < b,   and its integral  F(s) = int_{-inf}^{s} K,
// the weight of cell (i, j, k) is W_x(i) W_y(j) W_z(k), W_a(i) = F(hi_i - x_a) - F(lo_i - x_a)
// plus the same for the mirror images of the particle in the two faces of the domain (so what
// spills beyond a face is folded back in). b_a = max(dem.kernel_width, cell spacing along a),
// the particle's diameter when dem.kernel_width is absent; b_a must not exceed the domain's length
// along a (checked), so one reflection per face folds everything back and sum W_a = 1. Along a
// periodic axis there are no mirrors: the part past a face lands in the cells across it.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "common/scene_keys.hpp"
#include "dem_node/solver/periodic_box.hpp"
#include "dem_node/solver/porosity_model.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(
    Key("dem.kernel_width", Kind::Double,
        "half-width of the kernel porosity model's hat (default: particles.diameter, with "
        "several sizes the largest)")
        .gt(0)
        .in("m"))

namespace coflux::dem {
namespace {

// Integral of the unit hat of half-width b from -inf to s.
double hat_cdf(double s, double b) {
  if (s <= -b) return 0.0;
  if (s >= b) return 1.0;
  const double t = (b - std::abs(s)) / b;
  return s < 0 ? 0.5 * t * t : 1.0 - 0.5 * t * t;
}

class KernelPorosity final : public PorosityModel {
 public:
  explicit KernelPorosity(const scene::Scene& s) {
    const Grid g = grid_from_scene(s);
    box_ = PeriodicBox::from_scene(s, g);
    const double width = s.has("dem.kernel_width") ? s.get_double("dem.kernel_width")
                                                   : s.get_double("particles.diameter");
    const auto h = g.spacing();
    for (int a = 0; a < 3; ++a) {
      b_[a] = std::max(width, h[a]);
      if (b_[a] > g.hi[a] - g.lo[a] && g.n[a] > 1)
        s.fail(s.has("dem.kernel_width") ? "dem.kernel_width" : "dem.porosity_model",
               "the kernel's half-width " + std::to_string(b_[a]) +
                   " m is wider than the domain along " + std::string(1, char('x' + a)) + " (" +
                   std::to_string(g.hi[a] - g.lo[a]) + " m)");
      if (2 * b_[a] / h[a] + 2 > kMaxSpan)
        s.fail(s.has("dem.kernel_width") ? "dem.kernel_width" : "dem.porosity_model",
               "the kernel would span more than " + std::to_string(kMaxSpan) + " cells along " +
                   std::string(1, char('x' + a)) + "; make it narrower");
    }
  }
  const char* name() const override { return "kernel"; }

  void weights(const Particles& p, const Grid& g, CouplingWeights& w) const override {
    const size_t n = p.size();
    const auto h = g.spacing();
    const size_t stride[3] = {1, size_t(g.n[0]), size_t(g.n[0]) * size_t(g.n[1])};
    w.offset.resize(n + 1);
    w.cell.clear();
    w.weight.clear();
    // Per axis, the weights of the cells the hat covers and those cells' index share.
    std::array<std::array<double, kMaxSpan>, 3> wa;
    std::array<std::array<size_t, kMaxSpan>, 3> ia;
    std::array<int, 3> count{};
    for (size_t i = 0; i < n; ++i) {
      require_inside(p, i, g);
      w.offset[i] = uint32_t(w.cell.size());
      const double xs[3] = {p.x[i], p.y[i], p.z[i]};
      for (int a = 0; a < 3; ++a) {
        const double x = xs[a], b = b_[a], lo = g.lo[a];
        if (g.n[a] == 1) {  // one cell across: all of it
          count[a] = 1, wa[a][0] = 1.0, ia[a][0] = 0;
          continue;
        }
        if (box_.periodic(a)) {
          // Periodic: the hat over the unbounded row of cells, each folded onto its image.
          const int first = int(std::floor((x - b - lo) / h[a]));
          count[a] = std::min(kMaxSpan, int(std::floor((x + b - lo) / h[a])) - first + 1);
          for (int c = 0; c < count[a]; ++c) {
            const double c_lo = lo + (first + c) * h[a];
            wa[a][c] = hat_cdf(c_lo + h[a] - x, b) - hat_cdf(c_lo - x, b);
            ia[a][c] = size_t(fold(first + c, g.n[a])) * stride[a];
          }
          continue;
        }
        // The mirror images in the faces reach into the domain only from within b of a face.
        const bool near_lo = x - lo < b, near_hi = g.hi[a] - x < b;
        const double mirror_lo = 2 * lo - x, mirror_hi = 2 * g.hi[a] - x;
        const int first = std::max(0, int(std::floor((x - b - lo) / h[a])));
        const int last = std::min(g.n[a] - 1, int(std::floor((x + b - lo) / h[a])));
        count[a] = std::min(kMaxSpan, last - first + 1);
        for (int c = 0; c < count[a]; ++c) {
          const double c_lo = lo + (first + c) * h[a];
          const double c_hi = first + c + 1 == g.n[a] ? g.hi[a] : c_lo + h[a];
          double v = hat_cdf(c_hi - x, b) - hat_cdf(c_lo - x, b);
          if (near_lo) v += hat_cdf(c_hi - mirror_lo, b) - hat_cdf(c_lo - mirror_lo, b);
          if (near_hi) v += hat_cdf(c_hi - mirror_hi, b) - hat_cdf(c_lo - mirror_hi, b);
          wa[a][c] = v;
          ia[a][c] = size_t(first + c) * stride[a];
        }
      }
      for (int k = 0; k < count[2]; ++k)
        for (int j = 0; j < count[1]; ++j) {
          const double wjk = wa[1][j] * wa[2][k];
          const size_t ijk = ia[1][j] + ia[2][k];
          for (int c = 0; c < count[0]; ++c) {
            const double v = wa[0][c] * wjk;
            if (v <= 0) continue;
            w.cell.push_back(uint32_t(ia[0][c] + ijk));
            w.weight.push_back(v);
          }
        }
    }
    w.offset[n] = uint32_t(w.cell.size());
  }

 private:
  // A hat of half-width b covers at most 2 b / h + 2 cells along an axis (checked at start).
  static constexpr int kMaxSpan = 130;
  // A cell index of the unbounded row onto the grid (only a periodic axis leaves [0, n)).
  static int fold(int c, int n) { return ((c % n) + n) % n; }
  std::array<double, 3> b_{};
  PeriodicBox box_;
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::PorosityModelRegistry, "kernel", coflux::dem::KernelPorosity)
