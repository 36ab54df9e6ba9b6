#pragma once
// Where the particles start (particles.init):
//   "list"    particles.positions (and optionally particles.velocities), one entry per particle;
//   "lattice" a simple cubic lattice of pitch particles.lattice_spacing filling the box
//             particles.lattice_lo .. lattice_hi, keeping only sites whose sphere lies inside the
//             domain and inside the column (walls.cylinder_radius) when there is one; at most
//             particles.count sites, lowest first, so a bed can be built from the bottom up;
//   "pour"    particles.count beads at random, non-overlapping positions in the box
//             particles.pour_lo .. pour_hi (default the domain), inside the domain and the column,
//             at rest, drawn from particles.pour_seed; gravity and the contacts then pour and
//             settle them;
//   "file"    a CSV file (particles.file, relative to the scene file): x,y,z[,vx,vy,vz][,d] per
//             line in m and m/s, '#' comments allowed, every line with the same fields; or, for a
//             name ending in .h5, a bed saved by a run (particles.save_file,
//             dem_node/solver/bed_file.hpp) with each particle's diameter. A diameter must lie
//             within the scene's sizes (particles.diameter, or particles.diameters).
//   "none"    no bead at the start: the scene's [insertion] adds them while the run goes
//             (dem_node/solver/insertion.hpp).
// With particles.diameters, the beads that have no diameter of their own are dealt the scene's
// sizes in its shares (common/bead_sizes.hpp); a pour keeps each pair apart by its own radii.
#include <Eigen/Core>
#include <vector>

#include "common/grid.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::dem {

struct InitialState {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3d> velocities;  // empty: all at rest
  std::vector<double> diameters;            // empty: all of particles.diameter, m
};

// Throws scene::SceneError naming the key when the state cannot be built.
InitialState initial_state(const scene::Scene& scene, const Grid& grid);

}  // namespace coflux::dem
