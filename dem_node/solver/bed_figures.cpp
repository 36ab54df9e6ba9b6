#include "dem_node/solver/bed_figures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/bead_sizes.hpp"

namespace coflux::dem {

std::vector<std::string> BedFigures::metric_names() {
  return {"bed_height", "bed_porosity", "bed_height_uniform", "bed_core_porosity",
          "size_segregation"};
}

BedFigures::BedFigures(const scene::Scene& s) {
  const auto names = metric_names();
  for (const auto& m : s.get_strings("output.metrics"))
    if (std::find(names.begin(), names.end(), m) != names.end()) wanted_.push_back(m);
  active_ = !wanted_.empty();
  if (!active_) return;
  const Eigen::Vector3d lo = s.get_vec3("domain.lo"), hi = s.get_vec3("domain.hi");
  floor_ = lo.z();
  area_ = s.has("walls.cylinder_radius")
              ? std::numbers::pi * std::pow(s.get_double("walls.cylinder_radius"), 2)
              : (hi.x() - lo.x()) * (hi.y() - lo.y());
  const BeadSizes sizes = BeadSizes::from_scene(s);
  if (std::count(wanted_.begin(), wanted_.end(), "size_segregation") && !sizes.several())
    s.fail("output.metrics",
           "size_segregation compares the small beads with the large, and the "
           "bed has one size (give particles.diameters)");
  split_ = 0.5 * (sizes.smallest() + sizes.largest());
  largest_ = sizes.largest();
  if (std::count(wanted_.begin(), wanted_.end(), "bed_core_porosity")) {
    if (!s.has("walls.cylinder_radius"))
      s.fail("output.metrics",
             "bed_core_porosity is measured in a column's core, and the scene has no column "
             "(walls.cylinder_radius)");
    const auto axis = s.get_doubles("walls.cylinder_axis");
    core_.cx = axis.at(0), core_.cy = axis.at(1);
    core_.radius = s.get_double("walls.cylinder_radius") - 2.0 * largest_;
    if (!(core_.radius > 0.0))
      s.fail("output.metrics",
             "bed_core_porosity takes the column's core two diameters inside its wall, and "
             "this column is narrower than four");
  }
  plateaus_ = plateaus_from_scene(s);
  const auto intervals =
      size_t(s.get_double("scene.duration") / s.get_double("coupling.interval")) + 2;
  height_.reserve(intervals);
  porosity_.reserve(intervals);
  uniform_.reserve(intervals);
  segregation_.reserve(intervals);
  core_porosity_.reserve(intervals);
}

double BedFigures::bed_height(const Particles& p) {
  const size_t n = p.size();
  if (n == 0) return 0.0;
  scratch_.assign(p.z.begin(), p.z.end());
  const size_t q = std::min(n - 1, size_t(std::ceil(0.99 * double(n))) - 1);
  std::nth_element(scratch_.begin(), scratch_.begin() + std::ptrdiff_t(q), scratch_.end());
  double radius = 0.0;
  for (double d : p.diameter) radius = std::max(radius, 0.5 * d);
  return scratch_[q] + radius - floor_;
}

double BedFigures::bed_porosity(const Particles& p, double height) const {
  double solid = 0.0;
  for (double v : p.volume) solid += v;
  return height > 0.0 ? 1.0 - solid / (area_ * height) : 1.0;
}

double BedFigures::core_porosity(const Particles& p, double height) const {
  CylinderSlab core = core_;
  core.z0 = floor_ + 2.0 * largest_;
  core.z1 = floor_ + height - 3.0 * largest_;
  if (core.z1 - core.z0 < largest_) return std::nan("");  // too shallow to have a core
  double solid = 0.0;
  for (size_t i = 0; i < p.size(); ++i)
    solid += sphere_volume_inside(core, p.x[i], p.y[i], p.z[i], 0.5 * p.diameter[i]);
  return 1.0 - solid / core.volume();
}

double BedFigures::uniform_height(const Particles& p) const {
  if (p.size() == 0) return 0.0;
  double sum = 0.0;
  for (double z : p.z) sum += z - floor_;
  return 2.0 * sum / double(p.size());
}

double BedFigures::size_segregation(const Particles& p, double floor, double split) {
  double small = 0.0, large = 0.0;
  size_t n_small = 0, n_large = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.diameter[i] < split)
      small += p.z[i] - floor, ++n_small;
    else
      large += p.z[i] - floor, ++n_large;
  }
  if (n_small == 0 || n_large == 0 || large <= 0.0) return std::nan("");
  return (small / double(n_small)) / (large / double(n_large));
}

void BedFigures::save_state(StateBlock& s) const {
  if (!active_) return;
  height_.save_state(s, "figures.bed_height.");
  porosity_.save_state(s, "figures.bed_porosity.");
  uniform_.save_state(s, "figures.bed_height_uniform.");
  if (wants_core()) core_porosity_.save_state(s, "figures.bed_core_porosity.");
  if (split_ > 0.0 && std::count(wanted_.begin(), wanted_.end(), "size_segregation"))
    segregation_.save_state(s, "figures.size_segregation.");
}

bool BedFigures::load_state(const StateBlock& s) {
  if (!active_) return true;
  const bool h = height_.load_state(s, "figures.bed_height.");
  const bool e = porosity_.load_state(s, "figures.bed_porosity.");
  const bool u = uniform_.load_state(s, "figures.bed_height_uniform.");
  const bool g = !std::count(wanted_.begin(), wanted_.end(), "size_segregation") ||
                 segregation_.load_state(s, "figures.size_segregation.");
  const bool c = !wants_core() || core_porosity_.load_state(s, "figures.bed_core_porosity.");
  return h && e && u && g && c;
}

void BedFigures::sample(double time, const Particles& p) {
  if (!active_) return;
  const double h = bed_height(p);
  height_.add(time, h);
  porosity_.add(time, bed_porosity(p, h));
  uniform_.add(time, uniform_height(p));
  if (wants_core()) core_porosity_.add(time, core_porosity(p, h));
  if (std::count(wanted_.begin(), wanted_.end(), "size_segregation"))
    segregation_.add(time, size_segregation(p, floor_, split_));
}

void BedFigures::report(nlohmann::json& m) const {
  if (!active_ || height_.empty()) return;
  auto wanted = [&](const char* n) { return std::count(wanted_.begin(), wanted_.end(), n) > 0; };
  if (!is_sweep(plateaus_)) {
    const auto& p = plateaus_[0];
    if (wanted("bed_height")) m["bed_height"] = height_.over(p.begin, p.end).mean;
    if (wanted("bed_porosity")) m["bed_porosity"] = porosity_.over(p.begin, p.end).mean;
    if (wanted("bed_height_uniform")) m["bed_height_uniform"] = uniform_.over(p.begin, p.end).mean;
    if (wanted("bed_core_porosity"))
      m["bed_core_porosity"] = core_porosity_.over(p.begin, p.end).mean;
    if (wanted("size_segregation")) m["size_segregation"] = segregation_.over(p.begin, p.end).mean;
    return;
  }
  for (const char* name : {"bed_height", "bed_porosity", "bed_height_uniform", "bed_core_porosity",
                           "size_segregation"}) {
    if (!wanted(name)) continue;
    const std::string n(name);
    const FigureHistory& h = n == "bed_height"           ? height_
                             : n == "bed_porosity"       ? porosity_
                             : n == "bed_height_uniform" ? uniform_
                             : n == "bed_core_porosity"  ? core_porosity_
                                                         : segregation_;
    nlohmann::json table = nlohmann::json::array();
    for (const Plateau& p : plateaus_) {
      const WindowStats w = h.over(p.begin, p.end);
      table.push_back({{"velocity", p.velocity},
                       {"branch", p.rising ? "fluidization" : "defluidization"},
                       {name, w.mean},
                       {"fluctuation", w.std_dev}});
    }
    m[name] = table;
  }
}

}  // namespace coflux::dem
