#pragma once
// A figure of merit as a run reports it (summary.json "metrics"): a number, or, for a run through
// an inlet table, a list of plateaus whose last one is the figure at the run's final velocity.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace coflux {

// metrics[name], or the last plateau's; `velocity` (when given) is set to that plateau's.
inline std::optional<double> reported_figure(const nlohmann::json& metrics, const std::string& name,
                                             std::optional<double>* velocity = nullptr) {
  if (!metrics.contains(name)) return std::nullopt;
  const nlohmann::json& m = metrics[name];
  if (m.is_number()) return m.get<double>();
  if (m.is_array() && !m.empty() && m.back().is_object() && m.back().contains(name) &&
      m.back()[name].is_number()) {
    if (velocity && m.back().contains("velocity") && m.back()["velocity"].is_number())
      *velocity = m.back()["velocity"].get<double>();
    return m.back()[name].get<double>();
  }
  return std::nullopt;
}

}  // namespace coflux
