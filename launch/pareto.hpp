#pragma once
// The Pareto front of a study: the variants no other variant beats on both wall time and error.
#include <vector>

namespace coflux::launch {

struct CostPoint {
  double cost = 0.0;   // wall s
  double error = 0.0;  // relative error
  bool valid = true;   // a failed variant, or one without an error (the reference), takes no part
};

// on_front[i]: point i is valid and no valid point j is at least as good in both and better in
// one (cost_j <= cost_i, error_j <= error_i, one of them strictly). Equal points are all on it.
// Errors within a relative `error_tie` of each other count as equal: two runs that agree to a
// millionth of their error differ by round-off, and the slower must not stay on the front for it.
std::vector<bool> pareto_front(const std::vector<CostPoint>& points, double error_tie = 1e-6);

}  // namespace coflux::launch
