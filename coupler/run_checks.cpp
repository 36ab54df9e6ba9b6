#include "coupler/run_checks.hpp"

#include <cmath>
#include <optional>

#include "common/bed_correlations.hpp"
#include "common/reported_figure.hpp"

namespace coflux::coupler {

using nlohmann::json;

json run_checks(const scene::Scene& s, const json& metrics, const json& references) {
  json out = json::array();
  for (const char* name : {"pressure_drop", "dp_fluidized", "bed_height", "bed_height_uniform",
                           "bed_core_porosity", "terminal_velocity", "drag_coefficient"}) {
    const std::string key = std::string("checks.") + name;
    if (!s.has(key)) continue;
    const std::string reference = s.get_string(key);
    const double tolerance = s.get_double(key + "_tolerance");
    json c = {{"figure", name},      {"reference", reference}, {"tolerance", tolerance},
              {"computed", nullptr}, {"expected", nullptr},    {"error", nullptr},
              {"pass", false}};
    // The standard drag curve needs the fluid's Reynolds number: the coupler, which has both
    // sides' metrics, takes it here; the particle side computes every other reference.
    json ref = references.value(reference, json::object());
    if (reference == "standard_curve") {
      const auto re = reported_figure(metrics, "reynolds");
      ref = {{"unit", ""},
             {"what", re ? "the standard drag curve at Re = " + std::to_string(*re)
                         : std::string("needs metrics.reynolds")}};
      if (re && std::isfinite(standard_drag_coefficient(*re)))
        ref["value"] = standard_drag_coefficient(*re);
    }
    c["what"] = ref.value("what", std::string());
    c["unit"] = ref.value("unit", std::string());
    const auto computed = reported_figure(metrics, name);
    const bool has_expected = ref.contains("value") && ref["value"].is_number();
    if (computed) c["computed"] = *computed;
    if (has_expected) c["expected"] = ref["value"];
    if (!computed) {
      c["why"] = std::string("the run reported no metrics.") + name + " (is it in output.metrics?)";
    } else if (!has_expected) {
      c["why"] = "no reference: " + c["what"].get<std::string>();
    } else {
      const double expected = ref["value"].get<double>();
      const double error = (*computed - expected) / expected;
      c["error"] = error;
      c["pass"] = std::isfinite(error) && std::abs(error) <= tolerance;
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace coflux::coupler
