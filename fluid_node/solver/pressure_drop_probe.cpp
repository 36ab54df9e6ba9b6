#include "fluid_node/solver/pressure_drop_probe.hpp"

#include <algorithm>

#include "common/column_cells.hpp"
#include "common/min_fluidization.hpp"
#include "common/scene_grid.hpp"

namespace coflux::fluid {

std::vector<std::string> PressureDropProbe::metric_names() {
  return {"pressure_drop", "pressure_drop_fluctuation", "v_mf", "dp_fluidized"};
}

PressureDropProbe::PressureDropProbe(const scene::Scene& s) : grid_(grid_from_scene(s)) {
  const auto names = metric_names();
  for (const auto& m : s.get_strings("output.metrics"))
    if (std::find(names.begin(), names.end(), m) != names.end()) wanted_.push_back(m);
  active_ = !wanted_.empty();
  if (!active_) return;
  rho_g_z_ = s.get_double("fluid.density") * s.get_vec3("gravity.g").z();
  plateaus_ = plateaus_from_scene(s);
  for (const char* m : {"v_mf", "dp_fluidized"})
    if (std::count(wanted_.begin(), wanted_.end(), m) && !is_sweep(plateaus_))
      s.fail("output.metrics", std::string("metric '") + m +
                                   "' needs a fluidization sweep: a fluid.inlet_table with "
                                   "several velocity plateaus");
  // The column's cut (common/column_cells.hpp): each open column of cells weighs by its share.
  const auto cut = ColumnCells::from_scene(s, grid_);
  for (int j = 0; j < grid_.n[1]; ++j)
    for (int i = 0; i < grid_.n[0]; ++i) {
      const size_t c = grid_.index(i, j, 0);
      if (!cut)
        open_columns_.push_back({c, 1.0});
      else if (cut->open(c))
        open_columns_.push_back({c, cut->open_share(c)});
    }
  history_.reserve(size_t(s.get_double("scene.duration") / s.get_double("coupling.interval")) + 2);
}

double PressureDropProbe::pressure_drop(const std::vector<double>& gp) const {
  const size_t layer = size_t(grid_.n[0]) * size_t(grid_.n[1]);
  const double h = grid_.spacing().z();
  double total = 0.0, weight = 0.0;
  for (const auto& [c0, share] : open_columns_) {
    double column = 0.0;
    for (int k = 0; k < grid_.n[2]; ++k) column += gp[3 * (c0 + size_t(k) * layer) + 2] - rho_g_z_;
    total -= share * column * h;
    weight += share;
  }
  return weight > 0.0 ? total / weight : 0.0;
}

void PressureDropProbe::sample(double time, double dp) {
  if (!active_ || (!history_.empty() && time <= history_.last_time())) return;
  history_.add(time, dp);
}

void PressureDropProbe::save_state(StateBlock& s) const {
  if (active_) history_.save_state(s, "figures.pressure_drop.");
}

bool PressureDropProbe::load_state(const StateBlock& s) {
  return !active_ || history_.load_state(s, "figures.pressure_drop.");
}

void PressureDropProbe::report(nlohmann::json& m) const {
  if (!active_ || history_.empty()) return;
  const bool sweep = is_sweep(plateaus_);
  auto wanted = [&](const char* n) { return std::count(wanted_.begin(), wanted_.end(), n) > 0; };
  if (!sweep) {
    const WindowStats w = history_.over(plateaus_[0].begin, plateaus_[0].end);
    if (wanted("pressure_drop")) m["pressure_drop"] = w.mean;
    if (wanted("pressure_drop_fluctuation")) m["pressure_drop_fluctuation"] = w.std_dev;
    return;
  }
  nlohmann::json table = nlohmann::json::array();
  std::vector<CurvePoint> down, up;
  for (const Plateau& p : plateaus_) {
    const WindowStats w = history_.over(p.begin, p.end);
    table.push_back({{"velocity", p.velocity},
                     {"branch", p.rising ? "fluidization" : "defluidization"},
                     {"pressure_drop", w.mean},
                     {"fluctuation", w.std_dev},
                     {"samples", w.samples}});
    (p.rising ? up : down).push_back({p.velocity, w.mean});
  }
  if (wanted("pressure_drop") || wanted("pressure_drop_fluctuation")) m["pressure_drop"] = table;
  // Defluidization gives the reproducible curve (the packed bed it leaves has no memory of how it
  // was filled); the fluidization branch is the fallback when the sweep only goes up.
  const auto fit = min_fluidization(down.size() >= 3 ? down : up);
  if (wanted("v_mf")) m["v_mf"] = fit ? nlohmann::json(fit->v_mf) : nlohmann::json();
  if (wanted("dp_fluidized"))
    m["dp_fluidized"] = fit ? nlohmann::json(fit->dp_fluidized) : nlohmann::json();
  if (const auto f_up = min_fluidization(up); f_up && wanted("v_mf")) m["v_mf_rising"] = f_up->v_mf;
}

}  // namespace coflux::fluid
