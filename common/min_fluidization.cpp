#include "common/min_fluidization.hpp"

#include <algorithm>
#include <limits>

namespace coflux {

std::optional<MinFluidization> min_fluidization(std::vector<CurvePoint> c) {
  std::erase_if(c, [](const CurvePoint& p) { return !(p.velocity > 0.0); });
  std::sort(c.begin(), c.end(),
            [](const CurvePoint& a, const CurvePoint& b) { return a.velocity < b.velocity; });
  std::optional<MinFluidization> best;
  double best_sse = std::numeric_limits<double>::infinity();
  for (size_t split = 2; split < c.size(); ++split) {
    // Packed: dp = a U through the origin over [0, split); fluidized: dp = P over [split, n).
    double uu = 0.0, up = 0.0, sum = 0.0;
    for (size_t i = 0; i < split; ++i) {
      uu += c[i].velocity * c[i].velocity;
      up += c[i].velocity * c[i].pressure_drop;
    }
    for (size_t i = split; i < c.size(); ++i) sum += c[i].pressure_drop;
    const double a = up / uu, plateau = sum / double(c.size() - split);
    double sse = 0.0;
    for (size_t i = 0; i < split; ++i) {
      const double r = c[i].pressure_drop - a * c[i].velocity;
      sse += r * r;
    }
    for (size_t i = split; i < c.size(); ++i) {
      const double r = c[i].pressure_drop - plateau;
      sse += r * r;
    }
    if (a > 0.0 && sse < best_sse) {
      best_sse = sse;
      best = MinFluidization{plateau / a, plateau, a, split};
    }
  }
  return best;
}

}  // namespace coflux
