#pragma once
// The porosity of a scene's bed before any bead moves, for the checks made before a run starts
// (the explicit drag's limits on the coupling interval, fluid_node/solver/scene_check.cpp and
// dem_node/solver/scene_check.cpp): from the lattice pitch (1 - V_p / the volume per site), or,
// for a list of centres, from the fullest cell; 1 when the scene does not fix it before the run
// (a pour, a file, an insertion). Several sizes: the lattice's sites hold beads of the mean volume.
namespace coflux::scene {
class Scene;
}

namespace coflux {

double initial_bed_porosity(const scene::Scene& s);

}  // namespace coflux
