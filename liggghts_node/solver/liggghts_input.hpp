#pragma once
// The LIGGGHTS input a coflux scene stands for (docs/liggghts.md): the same beads, walls, contact
// law and step as dem_node would run, as LIGGGHTS commands; and the coupling's own commands, by
// which LIGGGHTS takes each bead's fluid force and measures the impulse it integrated.
#include <string>
#include <vector>

#include "common/grid.hpp"
#include "dem_node/solver/particles.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::liggghts {

using dem::Particles;

// The ids of what the coupling adds to LIGGGHTS (and a user's script must leave alone).
inline constexpr const char* kForceFix = "coflux_force";      // property/atom: 3 per atom, N
inline constexpr const char* kImpulseFix = "coflux_impulse";  // ave/time of the force's sum, N
inline constexpr const char* kStepVariable = "coflux_step";   // LIGGGHTS's step
// Each bead's total force at a checkpoint, restored on resume (LiggghtsBed::write_restart).
inline constexpr const char* kSavedForceFix = "coflux_saved_force";

// Throws (scene.fail: file, line, key) for what this side cannot run as dem_node would: an effect
// that is neither a fluid force nor gravity, a contact model other than hertz_mindlin or none
// without a LIGGGHTS script of the user's, discs, particles leaving through an outlet, the
// semi_implicit scheme.
void check_liggghts_scene(const scene::Scene& s);

struct LiggghtsInput {
  std::vector<std::string> style;  // units, atom style, boundaries, decomposition
  std::vector<std::string> atoms;  // the box and its beads, from the data file
  std::vector<std::string> neighbours;
  std::vector<std::string> granular;  // materials, contacts, walls, gravity, integration
  // The user's own granular part (dem.liggghts_script), read by LIGGGHTS instead of `granular`.
  std::string granular_file;
  std::vector<std::string> coupling;  // the fluid force, its measurement, the step
  // The commands before the granular part, for a fresh start or for one from a LIGGGHTS restart
  // file (which holds the box, the beads, their per-atom histories and properties, but no style
  // or fix).
  std::vector<std::string> head() const;
  std::vector<std::string> head_from_restart(const std::string& restart_file) const;
};

// `data_file` holds the scene's initial beads (write_data_file); dem.substeps LIGGGHTS steps make
// one coupling interval.
LiggghtsInput liggghts_input(const scene::Scene& s, const Grid& grid, const std::string& data_file);

// A LIGGGHTS data file (atom_style granular) of the beads, all of atom type 1, in the grid's box.
void write_data_file(const std::string& path, const Particles& p, const Grid& grid);

}  // namespace coflux::liggghts
