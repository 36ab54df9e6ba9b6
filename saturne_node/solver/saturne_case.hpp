#pragma once
// The code_Saturne case a coflux scene becomes (docs/saturne.md): under `root`, a study whose mesh
// is the coupling grid itself (MESH/grid.msh, GMSH 2.2, cell i + nx (j + ny k) written as element
// i + nx (j + ny k) + 1, which code_Saturne keeps as its global cell number, so no field is ever
// interpolated), and a case `fluid` whose user sources (saturne_node/case) read the scene's
// numbers from SRC/coflux_case.h, written here. Nothing of it needs code_Saturne to be written;
// code_saturne compiles and runs it (saturne_node).
#include <string>

#include "common/grid.hpp"
#include "common/scene.hpp"

namespace coflux::saturne {

struct SaturneCase {
  std::string study;     // root
  std::string case_dir;  // root/fluid: DATA, SRC, RESU
  std::string mesh;      // root/MESH/grid.msh
  std::string link_dir;  // root/link: the FIFOs saturne_node and code_Saturne talk over
};

// The folder of the user sources, set at build time.
std::string user_sources_dir();

// Writes the case for the scene into `root` (made if absent). `porous`: the fluid takes the
// particles' porosity (two-way), else porosity 1 everywhere and no porous model (one_way).
SaturneCase write_case(const scene::Scene& s, const std::string& root, bool porous);

// The GMSH 2.2 ASCII box of the grid; its boundary faces in groups 1..6 (x_lo, x_hi, y_lo, y_hi,
// z_lo, z_hi).
void write_box_mesh(const Grid& g, const std::string& path);

}  // namespace coflux::saturne
