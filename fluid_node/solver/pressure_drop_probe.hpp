#pragma once
// The pressure drop over the bed, the figure every fluidized-bed experiment reads off its
// manometer: the dynamic pressure (hydrostatic part removed) at the inlet less that at the top,
//   dP = -integral_0^H (dp/dz - rho_f g_z) dz,
// summed from the cell-centre pressure gradient the fluid publishes (so any fluid model has it)
// and averaged over the open cross-section (inside walls.cylinder_radius when the scene has a
// column). At the cell centres the sum h (g_1/2 + g_1 + ... + g_n-1 + g_n/2) is the trapezoid
// rule over the face gradients, the inlet half cell taking the first interior face's gradient.
//
// Sampled once per coupling interval, it yields metrics.pressure_drop (the mean over the
// averaging window; per plateau in a sweep) and pressure_drop_fluctuation (its standard
// deviation), and for a sweep metrics.v_mf and metrics.dp_fluidized from the defluidization
// curve (common/min_fluidization.hpp).
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "common/figure_history.hpp"
#include "common/grid.hpp"
#include "common/plateaus.hpp"
#include "common/scene.hpp"

namespace coflux::fluid {

class PressureDropProbe {
 public:
  static std::vector<std::string> metric_names();

  explicit PressureDropProbe(const scene::Scene& s);
  bool active() const { return active_; }
  // pressure_gradient: 3 per cell, Pa/m, as in FluidFields.
  double pressure_drop(const std::vector<double>& pressure_gradient) const;
  // A time already sampled is not sampled again: a resumed run publishes the fields of its first
  // step once more, and the checkpoint's history holds them.
  void sample(double time, double pressure_drop);
  // Adds the asked-for figures to metrics.
  void report(nlohmann::json& metrics) const;
  void save_state(StateBlock& s) const;
  // False when the probe is on and the checkpoint holds no history of it (written before
  // checkpoints kept them): the averages then cover only the steps after the resume.
  bool load_state(const StateBlock& s);

 private:
  Grid grid_;
  double rho_g_z_ = 0.0;
  // The bottom cell of each open column of cells and its open share (1 without a column wall).
  std::vector<std::pair<size_t, double>> open_columns_;
  std::vector<Plateau> plateaus_;
  std::vector<std::string> wanted_;
  bool active_ = false;
  FigureHistory history_;
};

}  // namespace coflux::fluid
