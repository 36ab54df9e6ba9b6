#pragma once
// The run's verdict: each figure a scene's `[checks]` name, held against the reference the
// particle side computed (dem_node/solver/check_references.hpp), with its relative error and a
// pass mark (summary.json "checks"; docs/validation.md "Checks").
#include <nlohmann/json.hpp>

#include "common/scene.hpp"

namespace coflux::coupler {

// [{"figure", "reference", "what", "unit", "computed", "expected", "error", "tolerance", "pass"}]
// for each check the scene asks; `error` is (computed - expected) / expected. A figure or a
// reference the run did not give fails, saying why.
nlohmann::json run_checks(const scene::Scene& s, const nlohmann::json& metrics,
                          const nlohmann::json& references);

}  // namespace coflux::coupler
