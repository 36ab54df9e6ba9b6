#pragma once
// A bed of particles as an HDF5 file, so a poured-and-settled bed can be saved by one run
// (particles.save_file) and started from by another (particles.init = "file" with a .h5 name).
// Layout: group /particles with one-dimensional arrays x, y, z (m), vx, vy, vz (m/s) and
// diameter (m), one value per particle, and a "units" attribute; h5dump or h5py read it as is.
#include <string>

#include "dem_node/solver/initial_state.hpp"
#include "dem_node/solver/particles.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::dem {

// Writes (truncating) `path`. Throws h5::Error naming the call and the object on failure.
void write_bed(const std::string& path, const Particles& p);

// Reads a bed written by write_bed, or the particles of a dem_node checkpoint (dem.h5) at its step
// (positions, velocities and diameters: a new run from another run's bed at that moment). Throws
// h5::Error when the file or an array is missing, std::runtime_error when the arrays' lengths
// differ or the file is neither.
InitialState read_bed(const std::string& path);

// When the scene has particles.save_file, writes the bed there (relative to the scene file, as
// particles.file is read), and returns the path written; else returns "".
std::string save_bed_if_asked(const scene::Scene& s, const Particles& p);

}  // namespace coflux::dem
