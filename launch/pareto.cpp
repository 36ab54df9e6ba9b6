#include "launch/pareto.hpp"

#include <cmath>

namespace coflux::launch {

std::vector<bool> pareto_front(const std::vector<CostPoint>& p, double error_tie) {
  auto usable = [](const CostPoint& q) {
    return q.valid && std::isfinite(q.cost) && std::isfinite(q.error);
  };
  std::vector<bool> on(p.size(), false);
  // A study has tens of variants, not millions: the quadratic scan is clearer than a sort.
  for (size_t i = 0; i < p.size(); ++i) {
    if (!usable(p[i])) continue;
    bool dominated = false;
    for (size_t j = 0; j < p.size() && !dominated; ++j)
      dominated = j != i && usable(p[j]) && p[j].cost <= p[i].cost &&
                  p[j].error <= p[i].error * (1 + error_tie) &&
                  (p[j].cost < p[i].cost || p[j].error < p[i].error * (1 - error_tie));
    on[i] = !dominated;
  }
  return on;
}

}  // namespace coflux::launch
