#include "common/plateaus.hpp"

#include <algorithm>
#include <cmath>

namespace coflux {

std::vector<Plateau> plateaus_from_scene(const scene::Scene& s) {
  const double duration = s.get_double("scene.duration");
  std::vector<Plateau> out;
  if (!s.has("fluid.inlet_table")) {
    const double from =
        s.has("output.average_from") ? s.get_double("output.average_from") : 0.5 * duration;
    if (from >= duration)
      s.fail("output.average_from", "must be before the end of the run (scene.duration)");
    const double u = s.has("fluid.inlet_velocity") ? s.get_double("fluid.inlet_velocity") : 0.0;
    out.push_back({from, duration, u, true});
    return out;
  }
  const auto v = s.get_doubles("fluid.inlet_table");
  // The inlet holds the table's first velocity before its first time and its last after its last
  // time: both holds are plateaus too, and neighbouring holds at one velocity (a plateau written
  // as several points) are one plateau.
  struct Hold {
    double from, to, velocity;
  };
  std::vector<Hold> holds;
  auto hold = [&](double t0, double t1, double u) {
    t1 = std::min(t1, duration);
    if (!(t1 > t0)) return;
    if (!holds.empty() && holds.back().velocity == u && holds.back().to >= t0)
      holds.back().to = t1;
    else
      holds.push_back({t0, t1, u});
  };
  if (v[0] > 0.0) hold(0.0, v[0], v[1]);
  for (size_t i = 0; i + 3 < v.size(); i += 2)
    if (v[i + 1] == v[i + 3]) hold(v[i], v[i + 2], v[i + 1]);
  hold(v[v.size() - 2], duration, v.back());
  double previous = -1.0;
  for (const Hold& h : holds) {
    out.push_back({h.from + 0.5 * (h.to - h.from), h.to, h.velocity,
                   previous < 0.0 || h.velocity >= previous});
    previous = h.velocity;
  }
  const double last_start = holds.empty() ? 0.0 : holds.back().from;
  if (out.empty())
    s.fail("fluid.inlet_table",
           "has no plateau (two equal consecutive velocities) before scene.duration to average "
           "the figures over");
  // output.average_from moves the start of the final velocity's window (a shortened run, or a
  // bed that takes longer than half the plateau to settle).
  if (s.has("output.average_from")) {
    const double from = s.get_double("output.average_from");
    if (from < last_start - 1e-12 || from >= out.back().end)
      s.fail("output.average_from", "must lie in the final plateau of fluid.inlet_table (" +
                                        std::to_string(last_start) + " to " +
                                        std::to_string(out.back().end) + " s)");
    out.back().begin = from;
  }
  return out;
}

bool is_sweep(const std::vector<Plateau>& p) { return p.size() > 1; }

}  // namespace coflux
