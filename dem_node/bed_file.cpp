#include "dem_node/bed_file.hpp"

#include <filesystem>
#include <stdexcept>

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

InitialState read_bed(const std::string& path) {
  const h5::File f = h5::File::open_read(path);
  const h5::Group g = f.root().open_group("particles");
  const auto x = g.read_array_double("x"), y = g.read_array_double("y"),
             z = g.read_array_double("z"), vx = g.read_array_double("vx"),
             vy = g.read_array_double("vy"), vz = g.read_array_double("vz");
  InitialState st;
  st.diameters = g.read_array_double("diameter");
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
