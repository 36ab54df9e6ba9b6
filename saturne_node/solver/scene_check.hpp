#pragma once
// What the code_Saturne fluid side can run (docs/saturne.md, "What it runs"), checked before a run
// so a scene it cannot honour is refused with its key, not run wrong.
#include "common/scene.hpp"

namespace coflux::saturne {

void check_scene(const scene::Scene& s);

}  // namespace coflux::saturne
