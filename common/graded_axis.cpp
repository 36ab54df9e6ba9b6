#include "common/graded_axis.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace coflux {
namespace {

// Length of n cells growing by r from a first cell of h r: h (r + r^2 + ... + r^n).
double side_length(double h, double r, int n) {
  double sum = 0.0, w = h;
  for (int i = 0; i < n; ++i) sum += (w *= r);
  return sum;
}

// The r for which n cells after a core cell of width h fill exactly `length` (bisection: the
// length grows with r).
double side_ratio(double h, double length, int n) {
  double a = 0.2, b = 5.0;
  if (side_length(h, a, n) > length || side_length(h, b, n) < length)
    return std::numeric_limits<double>::infinity();
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (a + b);
    (side_length(h, m, n) < length ? a : b) = m;
  }
  return 0.5 * (a + b);
}

template <class... A>
std::string text(const char* f, A... a) {
  char buf[400];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}

double steepness(double r) { return r > 0 ? std::abs(std::log(r)) : 1e300; }

}  // namespace

GradedAxis graded_axis(double lo, double hi, double core_lo, double core_hi, int core_cells,
                       int cells) {
  const double span = hi - lo, tol = 1e-12 * span;
  if (!(core_lo >= lo - tol && core_hi <= hi + tol && core_hi > core_lo))
    throw std::invalid_argument(
        text("the core [%g, %g] m must lie inside the domain [%g, %g] m and have a length", core_lo,
             core_hi, lo, hi));
  if (core_cells < 1 || core_cells > cells)
    throw std::invalid_argument(
        text("the core's %d cells must be between 1 and the axis's %d", core_cells, cells));
  const double h = (core_hi - core_lo) / core_cells;
  const double len_lo = std::max(0.0, core_lo - lo), len_hi = std::max(0.0, hi - core_hi);
  const bool has_lo = len_lo > tol, has_hi = len_hi > tol;
  const int outer = cells - core_cells;
  int best_lo = -1;
  double best = std::numeric_limits<double>::infinity(), r_lo = 1.0, r_hi = 1.0;
  for (int n_lo = 0; n_lo <= outer; ++n_lo) {
    const int n_hi = outer - n_lo;
    if ((n_lo > 0) != has_lo || (n_hi > 0) != has_hi) continue;
    const double a = has_lo ? side_ratio(h, len_lo, n_lo) : 1.0;
    const double b = has_hi ? side_ratio(h, len_hi, n_hi) : 1.0;
    const double worst = std::max(steepness(a), steepness(b));
    if (worst < best) best = worst, best_lo = n_lo, r_lo = a, r_hi = b;
  }
  if (best_lo < 0 || !std::isfinite(best))
    throw std::invalid_argument(
        text("%d cells outside the core cannot fill %g m below it and %g m above it", outer, len_lo,
             len_hi));
  const double worst = std::exp(best);
  if (worst > kMaxGrowth)
    throw std::invalid_argument(
        text("the cells outside the core would change size by a factor %.3f from one to the "
             "next, above the %g the solver stays second-order for; give the axis more cells or "
             "the core fewer",
             worst, kMaxGrowth));
  GradedAxis g;
  g.growth_lo = r_lo;
  g.growth_hi = r_hi;
  const int n_lo = best_lo, n_hi = outer - best_lo;
  g.faces.resize(size_t(cells) + 1);
  // Built outward from the core's faces, then the outermost face set to the domain's bound so
  // that the grid spans it to the last bit.
  const size_t c0 = size_t(n_lo);
  for (int i = 0; i <= core_cells; ++i) g.faces[c0 + size_t(i)] = core_lo + i * h;
  g.faces[c0 + size_t(core_cells)] = core_hi;
  double w = h;
  for (int i = 1; i <= n_lo; ++i)
    g.faces[c0 - size_t(i)] = g.faces[c0 - size_t(i) + 1] - (w *= r_lo);
  w = h;
  const size_t c1 = c0 + size_t(core_cells);
  for (int i = 1; i <= n_hi; ++i)
    g.faces[c1 + size_t(i)] = g.faces[c1 + size_t(i) - 1] + (w *= r_hi);
  g.faces.front() = lo;
  g.faces.back() = hi;
  return g;
}

}  // namespace coflux
