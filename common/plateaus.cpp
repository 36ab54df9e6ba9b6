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
  double previous = -1.0;
  for (size_t i = 0; i + 3 < v.size(); i += 2) {
    const double t0 = v[i], u0 = v[i + 1], t1 = std::min(v[i + 2], duration), u1 = v[i + 3];
    if (u0 != u1 || !(t1 > t0)) continue;
    Plateau p{t0 + 0.5 * (t1 - t0), t1, u0, previous < 0.0 || u0 >= previous};
    previous = u0;
    out.push_back(p);
  }
  // The last velocity is held after the table ends: a plateau up to the end of the run.
  const double t_last = v[v.size() - 2], u_last = v.back();
  double last_start = out.empty() ? 0.0 : 2.0 * out.back().begin - out.back().end;
  if (t_last < duration &&
      (out.empty() || out.back().end < t_last + 1e-12 || out.back().velocity != u_last)) {
    out.push_back({t_last + 0.5 * (duration - t_last), duration, u_last,
                   previous < 0.0 || u_last >= previous});
    last_start = t_last;
  } else if (!out.empty() && out.back().velocity == u_last && out.back().end < duration) {
    // The last plateau of the table continues to the end of the run: average its second half.
    out.back().begin = last_start + 0.5 * (duration - last_start);
    out.back().end = duration;
  }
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
