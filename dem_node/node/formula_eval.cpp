#include "dem_node/node/formula_eval.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/bed_correlations.hpp"
#include "common/min_fluidization.hpp"
#include "common/plateaus.hpp"
#include "common/scene.hpp"
#include "dem_node/solver/drag_balance.hpp"
#include "dem_node/solver/drag_law.hpp"

namespace coflux::dem {
namespace {

using nlohmann::json;

std::vector<double> numbers(const json& query, const char* question, const char* field) {
  if (!query.contains(field) || !query[field].is_array())
    throw std::invalid_argument(std::string("eval: \"") + question + "\" needs \"" + field +
                                "\", an array of numbers");
  std::vector<double> out;
  for (const auto& v : query[field]) {
    if (!v.is_number())
      throw std::invalid_argument(std::string("eval: \"") + question + "\"." + field + " holds " +
                                  v.dump() + ", not a number");
    out.push_back(v.get<double>());
  }
  return out;
}

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

}  // namespace

json evaluate_formulas(const json& request) {
  if (!request.is_object() || !request.contains("scene") || !request["scene"].is_string())
    throw std::invalid_argument("eval: the request needs \"scene\", the run's scene as TOML text");
  static const std::vector<std::string> kQuestions{
      "scene", "drag",     "bed_porosity",     "terminal_velocity",        "richardson_zaki",
      "ergun", "plateaus", "min_fluidization", "min_fluidization_velocity"};
  for (const auto& [key, value] : request.items())
    if (std::find(kQuestions.begin(), kQuestions.end(), key) == kQuestions.end())
      throw std::invalid_argument("eval: unknown question \"" + key + "\"");
  const auto scene = scene::Scene::load_text(request["scene"].get<std::string>(), "<eval request>");
  const auto law = DragLawRegistry::instance().make(scene.get_string("drag.law"), scene);
  const BeadInFluid bead = bead_in_fluid(scene);
  json out = {{"drag_law", law->name()}};

  if (request.contains("drag")) {
    const auto eps = numbers(request["drag"], "drag", "porosity");
    const auto slip = numbers(request["drag"], "drag", "slip");
    if (eps.size() != slip.size())
      throw std::invalid_argument("eval: \"drag\" needs as many porosities as slips");
    json forces = json::array();
    for (size_t i = 0; i < eps.size(); ++i)
      forces.push_back(drag_on_resting_bead(*law, bead, eps[i], slip[i]));
    out["drag"] = forces;
  }
  if (request.contains("bed_porosity")) {
    json eps = json::array();
    for (double u : numbers(request["bed_porosity"], "bed_porosity", "velocity"))
      eps.push_back(optional_number(homogeneous_bed_porosity(*law, bead, u)));
    out["bed_porosity"] = eps;
  }
  if (request.contains("terminal_velocity"))
    out["terminal_velocity"] = optional_number(terminal_velocity(*law, bead));
  if (request.contains("richardson_zaki")) {
    const auto vt = terminal_velocity(*law, bead);
    if (!vt) {
      out["richardson_zaki"] = nullptr;
    } else {
      const double column = scene.has("walls.cylinder_radius")
                                ? 2.0 * scene.get_double("walls.cylinder_radius")
                                : 0.0;
      out["richardson_zaki"] = {{"v_t", *vt},
                                {"n", richardson_zaki_exponent(bead.fluid_density * bead.diameter *
                                                               *vt / bead.viscosity)},
                                {"v_i", richardson_zaki_intercept(*vt, bead.diameter, column)}};
    }
  }
  if (request.contains("ergun")) {
    const auto& q = request["ergun"];
    if (!q.contains("porosity") || !q["porosity"].is_number())
      throw std::invalid_argument("eval: \"ergun\" needs \"porosity\", a number");
    const double eps = q["porosity"].get<double>();
    json grad = json::array();
    for (double u : numbers(q, "ergun", "velocity"))
      grad.push_back(
          ergun_pressure_gradient(eps, u, bead.diameter, bead.fluid_density, bead.viscosity));
    out["ergun"] = grad;
  }
  if (request.contains("plateaus")) {
    json list = json::array();
    for (const auto& p : plateaus_from_scene(scene))
      list.push_back(
          {{"begin", p.begin}, {"end", p.end}, {"velocity", p.velocity}, {"rising", p.rising}});
    out["plateaus"] = list;
  }
  if (request.contains("min_fluidization_velocity")) {
    json by_law = json::array(), ergun = json::array(), kc = json::array();
    for (double eps :
         numbers(request["min_fluidization_velocity"], "min_fluidization_velocity", "porosity")) {
      if (!(eps > 0.0 && eps < 1.0))
        throw std::invalid_argument("eval: \"min_fluidization_velocity\".porosity holds " +
                                    std::to_string(eps) + ", not in (0, 1)");
      by_law.push_back(optional_number(bed_velocity_at_porosity(*law, bead, eps)));
      ergun.push_back(ergun_min_fluidization_velocity(eps, bead.diameter, bead.particle_density,
                                                      bead.fluid_density, bead.viscosity,
                                                      bead.gravity));
      kc.push_back(kozeny_carman_min_fluidization_velocity(
          eps, bead.diameter, bead.particle_density, bead.fluid_density, bead.viscosity,
          bead.gravity));
    }
    out["min_fluidization_velocity"] = {{"law", by_law}, {"ergun", ergun}, {"kozeny_carman", kc}};
  }
  if (request.contains("min_fluidization")) {
    const auto u = numbers(request["min_fluidization"], "min_fluidization", "velocity");
    const auto dp = numbers(request["min_fluidization"], "min_fluidization", "pressure_drop");
    if (u.size() != dp.size())
      throw std::invalid_argument(
          "eval: \"min_fluidization\" needs as many velocities as pressure drops");
    std::vector<CurvePoint> curve;
    for (size_t i = 0; i < u.size(); ++i) curve.push_back({u[i], dp[i]});
    const auto m = min_fluidization(curve);
    out["min_fluidization"] = m ? json{{"v_mf", m->v_mf},
                                       {"dp_fluidized", m->dp_fluidized},
                                       {"slope", m->slope},
                                       {"packed_points", m->packed_points}}
                                : json(nullptr);
  }
  return out;
}

}  // namespace coflux::dem
