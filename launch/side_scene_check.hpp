#pragma once
// Before a run starts any process on the bus, each side that will run the scene checks it against
// its own styles and keys (`fluid_node --check-scene`, `dem_node --check-scene`,
// participant/side_main.hpp), so a misspelt drag law or a stiff drag fails at once with its file,
// line and key, and the launcher links neither solver (docs/architecture.md).
#include <map>
#include <string>

#include "common/scene.hpp"
#include "launch/run_launcher.hpp"

namespace coflux::launch {

// Throws with the side's own message when a side refuses the scene, or naming an entry of
// output.metrics that no side computes. A side a stand-in takes the place of is not asked (the
// stand-in checks what it reads when it starts), and the metrics are then not checked.
void check_scene_with_sides(const RunRequest& req, const scene::Scene& s);

// The styles each side has registered (`<node> --list-styles`), per scene key that names them:
// "drag.law" -> "registered in dem_node: beetstra, di_felice, ...". For `coflux scene-keys`; a side
// that cannot be asked is left out.
std::map<std::string, std::string> registered_styles(const std::string& bin_dir);

// The program of the scene's particle side: dem_node, or liggghts_node for dem.engine = "liggghts"
// (docs/liggghts.md).
std::string particle_program(const scene::Scene& s);

// The program of the scene's fluid side: fluid_node, or saturne_node for fluid.engine =
// "code_saturne" (docs/saturne.md).
std::string fluid_program(const scene::Scene& s);

}  // namespace coflux::launch
