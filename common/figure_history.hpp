#pragma once
// A figure of merit sampled once per coupling interval (a pressure drop, a bed height), kept so
// that the run can report its mean and fluctuation over a window of its own choosing: the
// second half of a steady run, or the settled part of each plateau of a fluidization sweep.
// A checkpoint carries the samples, so that a resumed run averages the same ones as a run that
// never stopped.
#include <cmath>
#include <string>
#include <vector>

#include "common/state_block.hpp"

namespace coflux {

struct WindowStats {
  double mean = 0.0;
  double std_dev = 0.0;  // population standard deviation of the samples: the fluctuation
  size_t samples = 0;
};

class FigureHistory {
 public:
  void reserve(size_t n) {
    t_.reserve(n);
    v_.reserve(n);
  }
  void add(double t, double v) {
    t_.push_back(t);
    v_.push_back(v);
  }
  bool empty() const { return t_.empty(); }
  double last() const { return v_.back(); }
  double last_time() const { return t_.back(); }

  void save_state(StateBlock& s, const std::string& prefix) const {
    s.put(prefix + "t", t_);
    s.put(prefix + "v", v_);
  }
  // False, with the history left empty, for a checkpoint written before histories were kept.
  bool load_state(const StateBlock& s, const std::string& prefix) {
    t_.clear();
    v_.clear();
    if (!s.has(prefix + "t")) return false;
    const auto& t = s.reals_of(prefix + "t");
    const auto& v = s.reals_of(prefix + "v", t.size());
    t_.insert(t_.end(), t.begin(), t.end());  // into the reserved buffers
    v_.insert(v_.end(), v.begin(), v.end());
    return true;
  }

  // Samples with begin <= t <= end (a little slack for times that are sums of intervals).
  WindowStats over(double begin, double end) const {
    const double slack = 1e-9 * std::max(1.0, std::abs(end));
    WindowStats s;
    double sum = 0.0, sum2 = 0.0;
    for (size_t i = 0; i < t_.size(); ++i) {
      if (t_[i] < begin - slack || t_[i] > end + slack) continue;
      sum += v_[i];
      ++s.samples;
    }
    if (s.samples == 0) return s;
    s.mean = sum / double(s.samples);
    for (size_t i = 0; i < t_.size(); ++i) {
      if (t_[i] < begin - slack || t_[i] > end + slack) continue;
      sum2 += (v_[i] - s.mean) * (v_[i] - s.mean);
    }
    s.std_dev = std::sqrt(sum2 / double(s.samples));
    return s;
  }

 private:
  std::vector<double> t_, v_;
};

}  // namespace coflux
