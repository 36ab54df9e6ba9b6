#pragma once
// The references a scene's checks name (`[checks]`, docs/validation.md "Checks"), computed by the
// particle side, which holds the drag law and the bed: the beads' buoyant weight per area, Ergun's
// pressure drop at the bed's measured porosity and height, the height of the 1-D bed whose drag
// carries each bead, and one bead's terminal velocity. The coupler holds the run's figures
// against them (coupler/run_checks.hpp).
#include <nlohmann/json.hpp>

#include "common/scene.hpp"

namespace coflux::dem {

struct BedCount {
  size_t particles = 0;     // beads in the bed at the end of the run
  double diameter = 0;      // m; several sizes: their Sauter mean, sum d^3 / sum d^2
  double solid_volume = 0;  // m^3, the beads' own; 0: particles of `diameter`
};

// {"<reference>": {"value": x, "unit": "...", "what": "..."}} for each reference the scene's
// checks name; a reference that does not exist for this run (a bed carried out, no inlet
// velocity) is {"value": null, "what": "why"}. `metrics` are the run's own (for Ergun).
nlohmann::json check_references(const scene::Scene& s, const BedCount& bed,
                                const nlohmann::json& metrics);

// The same into a particle side's final report ("references"), from its counters and metrics.
void add_check_references(nlohmann::json& report, const scene::Scene& s);

}  // namespace coflux::dem
