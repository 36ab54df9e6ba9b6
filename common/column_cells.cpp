#include "common/column_cells.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "common/scene_grid.hpp"

namespace coflux {

double ColumnCells::circle_rectangle_area(double cx, double cy, double r, double x0, double x1,
                                          double y0, double y1) {
  const double a = std::max(x0, cx - r), b = std::min(x1, cx + r);
  if (b <= a || y1 <= y0) return 0.0;
  // The chord at x runs from max(y0, cy - s) to min(y1, cy + s), s = sqrt(r^2 - (x - cx)^2).
  // Split [a, b] where the circle crosses y = y0 or y = y1; on each piece both ends follow one
  // branch, and the integral of s has the closed form S below.
  auto s_of = [&](double x) { return std::sqrt(std::max(0.0, r * r - (x - cx) * (x - cx))); };
  auto S = [&](double x) {
    const double u = std::clamp((x - cx) / r, -1.0, 1.0);
    return 0.5 * r * r * (u * std::sqrt(std::max(0.0, 1.0 - u * u)) + std::asin(u));
  };
  std::vector<double> cuts{a, b};
  for (double y : {y0, y1})
    if (const double d = std::abs(y - cy); d <= r) {  // tangent too: the branch changes at x = cx
      // (r - d)(r + d), not r^2 - d^2: exactly 0 at a tangent, where a fused multiply-add would
      // leave r^2's rounding error, a root of a tiny negative (NaN) and no cut at x = cx.
      const double w = std::sqrt(std::max(0.0, (r - d) * (r + d)));
      for (double x : {cx - w, cx + w})
        if (x > a && x < b) cuts.push_back(x);
    }
  std::sort(cuts.begin(), cuts.end());
  double area = 0.0;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double p = cuts[k], q = cuts[k + 1], m = 0.5 * (p + q), sm = s_of(m);
    const bool top_circle = cy + sm<y1, bottom_circle = cy - sm> y0;
    const double top = top_circle ? cy + sm : y1, bottom = bottom_circle ? cy - sm : y0;
    if (top <= bottom) continue;
    // top - bottom integrated: constants times (q - p), circle branches as +-(S(q) - S(p)).
    double piece = ((top_circle ? cy : y1) - (bottom_circle ? cy : y0)) * (q - p);
    piece += (double(top_circle) + double(bottom_circle)) * (S(q) - S(p));
    area += piece;
  }
  return area;
}

ColumnCells::ColumnCells(const Grid& g, double cx, double cy, double radius) : radius_(radius) {
  const int nx = g.n[0], ny = g.n[1];
  const Eigen::Vector3d h = g.spacing();
  layer_ = size_t(nx) * size_t(ny);
  open_.assign(layer_, 0);
  share_.assign(layer_, 0.0);
  std::vector<double> inside(layer_);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x0 = g.lo.x() + i * h.x(), y0 = g.lo.y() + j * h.y();
      const size_t c = size_t(i) + size_t(nx) * size_t(j);
      inside[c] =
          std::min(1.0, circle_rectangle_area(cx, cy, radius_, x0, x0 + h.x(), y0, y0 + h.y()) /
                            (h.x() * h.y()));
      const double dx = x0 + 0.5 * h.x() - cx, dy = y0 + 0.5 * h.y() - cy;
      open_[c] = dx * dx + dy * dy < radius_ * radius_;
      if (open_[c]) share_[c] = inside[c];
    }
  if (open_per_layer() == 0) throw std::invalid_argument("the column is narrower than one cell");

  // Masked cells, largest sliver first, so the big slivers find room next to them.
  std::vector<size_t> masked;
  for (size_t c = 0; c < layer_; ++c)
    if (!open_[c]) masked.push_back(c);
  std::stable_sort(masked.begin(), masked.end(),
                   [&](size_t a, size_t b) { return inside[a] > inside[b]; });
  std::vector<std::vector<Spill>> spills(layer_);
  auto dist2 = [&](size_t a, size_t b) {
    const double di = double(int(a % nx) - int(b % nx)) * h.x(),
                 dj = double(int(a / nx) - int(b / nx)) * h.y();
    return di * di + dj * dj;
  };
  for (size_t m : masked) {
    const int mi = int(m % nx), mj = int(m / nx);
    if (inside[m] <= 0.0) {
      // Wholly outside: only the tails of a smoothing kernel reach it; they go to the nearest open
      // cell and take no room there.
      size_t best = layer_;
      for (size_t c = 0; c < layer_; ++c)
        if (open_[c] && (best == layer_ || dist2(m, c) < dist2(m, best))) best = c;
      spills[m].push_back({uint32_t(best), 1.0});
      continue;
    }
    double need = inside[m];
    for (int ring = 1; ring <= 3 && need > 0.0; ++ring) {
      std::vector<size_t> near;
      for (int j = std::max(0, mj - ring); j <= std::min(ny - 1, mj + ring); ++j)
        for (int i = std::max(0, mi - ring); i <= std::min(nx - 1, mi + ring); ++i) {
          const size_t c = size_t(i) + size_t(nx) * size_t(j);
          if (open_[c] && share_[c] < 1.0) near.push_back(c);
        }
      std::stable_sort(near.begin(), near.end(),
                       [&](size_t a, size_t b) { return dist2(m, a) < dist2(m, b); });
      for (size_t c : near) {
        const double take = std::min(need, 1.0 - share_[c]);
        if (take <= 0.0) continue;
        share_[c] += take;
        need -= take;
        spills[m].push_back({uint32_t(c), take / inside[m]});
        if (need <= 0.0) break;
      }
    }
    if (need > 1e-12 * inside[m]) {
      // No room left near it (the staircase is smaller than the circle there): its content still
      // goes to the nearest open cell, but its area is lost to the fluid.
      size_t best = layer_;
      for (size_t c = 0; c < layer_; ++c)
        if (open_[c] && (best == layer_ || dist2(m, c) < dist2(m, best))) best = c;
      spills[m].push_back({uint32_t(best), need / inside[m]});
      unplaced_ += need * h.x() * h.y();
    }
  }
  spill_offset_.assign(layer_ + 1, 0);
  for (size_t c = 0; c < layer_; ++c) {
    spill_offset_[c + 1] = spill_offset_[c] + uint32_t(spills[c].size());
    spill_.insert(spill_.end(), spills[c].begin(), spills[c].end());
  }
  for (double s : share_) open_area_ += s;
  open_area_ *= h.x() * h.y();
}

size_t ColumnCells::open_per_layer() const {
  return size_t(std::count(open_.begin(), open_.end(), uint8_t(1)));
}

std::optional<ColumnCells> ColumnCells::from_scene(const scene::Scene& s, const Grid& g) {
  if (!s.has("walls.cylinder_radius")) return std::nullopt;
  if (!s.has("walls.cylinder_axis"))
    s.fail("walls.cylinder_radius", "needs walls.cylinder_axis = [x, y], the column's axis in m");
  const auto axis = s.get_doubles("walls.cylinder_axis");
  if (axis.size() != 2)
    s.fail("walls.cylinder_axis", "must be [x, y], the position of the vertical axis in m");
  const double r = s.get_double("walls.cylinder_radius");
  if (axis[0] - r < g.lo.x() || axis[0] + r > g.hi.x() || axis[1] - r < g.lo.y() ||
      axis[1] + r > g.hi.y())
    s.fail("walls.cylinder_radius", "the column must fit inside the domain");
  if (g.n[0] < 3 || g.n[1] < 3)
    s.fail("walls.cylinder_radius", "a column needs at least 3 cells across x and y");
  try {
    return ColumnCells(g, axis[0], axis[1], r);
  } catch (const std::invalid_argument& e) {
    s.fail("walls.cylinder_radius", e.what());
  }
}

}  // namespace coflux
