#pragma once
// Before a run starts any process on the bus, each side that will run the scene checks it against
// its own styles and keys (`fluid_node --check-scene`, `dem_node --check-scene`,
// participant/side_main.hpp), so a misspelt drag law or a stiff drag fails at once with its file,
// line and key, and the launcher links neither solver (docs/architecture.md).
#include "common/scene.hpp"
#include "launch/run_launcher.hpp"

namespace coflux::launch {

// Throws with the side's own message when a side refuses the scene, or naming an entry of
// output.metrics that no side computes. A side a stand-in takes the place of is not asked (the
// stand-in checks what it reads when it starts), and the metrics are then not checked.
void check_scene_with_sides(const RunRequest& req, const scene::Scene& s);

}  // namespace coflux::launch
