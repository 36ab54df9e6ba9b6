#include "dem_node/solver/bed_file.hpp"

#include <filesystem>
#include <stdexcept>

#include "common/h5/checkpoint_file.hpp"
#include "common/h5/file.hpp"
#include "common/scene.hpp"

namespace coflux::dem {

void write_bed(const std::string& path, const Particles& p) {
  h5::File f = h5::File::create(path);
  h5::Group g = f.root().create_group("particles");
  g.set_attribute("units", "x, y, z, diameter: m; vx, vy, vz: m/s");
  g.write_array("x", p.x);
  g.write_array("y", p.y);
  g.write_array("z", p.z);
  g.write_array("vx", p.vx);
  g.write_array("vy", p.vy);
  g.write_array("vz", p.vz);
  g.write_array("diameter", p.diameter);
  f.flush();
}

namespace {

struct BedArrays {
  std::vector<double> x, y, z, vx, vy, vz, diameter;
};

// A dem_node checkpoint (RUN/checkpoints/step_K/dem.h5): its particles where they were at t_K,
// so a run can start from another's bed at that moment (another drag law, say). What is not a
// position, a velocity or a size is left behind: spins, contact histories, the solver's clock.
BedArrays bed_of_checkpoint(const std::string& path) {
  const auto c = checkpoint::read(path);
  if (c.header.role != "dem")
    throw std::runtime_error(path + " is a " + c.header.role +
                             " checkpoint; a bed comes from a dem checkpoint (dem.h5)");
  const StateBlock& s = c.state;
  return {s.reals_of("particles.x"),       s.reals_of("particles.y"),  s.reals_of("particles.z"),
          s.reals_of("particles.vx"),      s.reals_of("particles.vy"), s.reals_of("particles.vz"),
          s.reals_of("particles.diameter")};
}

BedArrays bed_of_file(const std::string& path) {
  const h5::File f = h5::File::open_read(path);
  if (!f.root().has("particles")) {
    if (f.root().has("state")) return bed_of_checkpoint(path);
    throw std::runtime_error(path +
                             " has neither /particles (a bed, particles.save_file) nor "
                             "/state (a dem_node checkpoint)");
  }
  const h5::Group g = f.root().open_group("particles");
  return {g.read_array_double("x"),       g.read_array_double("y"),  g.read_array_double("z"),
          g.read_array_double("vx"),      g.read_array_double("vy"), g.read_array_double("vz"),
          g.read_array_double("diameter")};
}

}  // namespace

InitialState read_bed(const std::string& path) {
  const BedArrays b = bed_of_file(path);
  const auto &x = b.x, &y = b.y, &z = b.z, &vx = b.vx, &vy = b.vy, &vz = b.vz;
  InitialState st;
  st.diameters = b.diameter;
  const size_t n = x.size();
  for (size_t len : {y.size(), z.size(), vx.size(), vy.size(), vz.size(), st.diameters.size()})
    if (len != n)
      throw std::runtime_error(path + ": the arrays of /particles differ in length (" +
                               std::to_string(n) + " x values, " + std::to_string(len) +
                               " of another)");
  st.positions.resize(n);
  st.velocities.resize(n);
  for (size_t i = 0; i < n; ++i) {
    st.positions[i] = {x[i], y[i], z[i]};
    st.velocities[i] = {vx[i], vy[i], vz[i]};
  }
  return st;
}

std::string save_bed_if_asked(const scene::Scene& s, const Particles& p) {
  if (!s.has("particles.save_file")) return "";
  std::filesystem::path path = s.get_string("particles.save_file");
  if (path.is_relative()) path = std::filesystem::path(s.source_name()).parent_path() / path;
  write_bed(path.string(), p);
  return path.string();
}

}  // namespace coflux::dem
