#include "dem_node/initial_state.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/scene.hpp"

namespace coflux::dem {

namespace {

InitialState from_list(const scene::Scene& s) {
  if (!s.has("particles.positions"))
    s.fail("particles.init", "\"list\" needs particles.positions = [[x, y, z], ...] (m)");
  InitialState st;
  st.positions = s.get_vec3_list("particles.positions");
  if (s.has("particles.velocities")) st.velocities = s.get_vec3_list("particles.velocities");
  return st;
}

InitialState from_lattice(const scene::Scene& s, const Grid& g) {
  for (const char* k : {"particles.lattice_lo", "particles.lattice_hi"})
    if (!s.has(k)) s.fail("particles.init", std::string("\"lattice\" needs ") + k);
  const Eigen::Vector3d lo = s.get_vec3("particles.lattice_lo"),
                        hi = s.get_vec3("particles.lattice_hi");
  const double d = s.get_double("particles.diameter");
  const double pitch =
      s.has("particles.lattice_spacing") ? s.get_double("particles.lattice_spacing") : 1.05 * d;
  if (pitch < d)
    s.fail("particles.lattice_spacing",
           "is below the particle diameter: the spheres would overlap");
  const bool column = s.has("walls.cylinder_radius");
  double cx = 0, cy = 0, r_max = 0;
  if (column) {
    const auto axis = s.get_doubles("walls.cylinder_axis");
    cx = axis.at(0);
    cy = axis.at(1);
    r_max = s.get_double("walls.cylinder_radius") - 0.5 * d;
  }
  const int64_t cap = s.has("particles.count") ? s.get_int("particles.count") : INT64_MAX;
  InitialState st;
  const auto steps = [&](int a) { return int(std::floor((hi[a] - lo[a] - d) / pitch)) + 1; };
  const int nx = steps(0), ny = steps(1), nz = steps(2);
  for (int k = 0; k < nz && int64_t(st.positions.size()) < cap; ++k)
    for (int j = 0; j < ny && int64_t(st.positions.size()) < cap; ++j)
      for (int i = 0; i < nx && int64_t(st.positions.size()) < cap; ++i) {
        const Eigen::Vector3d x =
            lo + Eigen::Vector3d(0.5 * d + i * pitch, 0.5 * d + j * pitch, 0.5 * d + k * pitch);
        if (column && std::hypot(x.x() - cx, x.y() - cy) > r_max) continue;
        if (!((x.array() - 0.5 * d >= g.lo.array()).all() &&
              (x.array() + 0.5 * d <= g.hi.array()).all()))
          continue;
        st.positions.push_back(x);
      }
  if (st.positions.empty())
    s.fail("particles.lattice_lo", "the lattice box holds no particle inside the domain and walls");
  if (s.has("particles.count") && int64_t(st.positions.size()) < cap)
    s.fail("particles.count", "the lattice box holds only " + std::to_string(st.positions.size()) +
                                  " particles; enlarge particles.lattice_hi or lower the count");
  return st;
}

InitialState from_file(const scene::Scene& s) {
  if (!s.has("particles.file"))
    s.fail("particles.init", "\"file\" needs particles.file = \"bed.csv\"");
  std::filesystem::path p = s.get_string("particles.file");
  if (p.is_relative()) p = std::filesystem::path(s.source_name()).parent_path() / p;
  std::ifstream f(p);
  if (!f) s.fail("particles.file", "cannot open " + p.string());
  InitialState st;
  std::string line;
  for (int n = 1; std::getline(f, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream in(line);
    double v[6];
    int got = 0;
    while (got < 6 && in >> v[got]) ++got;
    if (got != 3 && got != 6)
      s.fail("particles.file",
             p.string() + ":" + std::to_string(n) + ": expected x,y,z or x,y,z,vx,vy,vz");
    for (int a = 0; a < got; ++a)
      if (!std::isfinite(v[a]))
        s.fail("particles.file", p.string() + ":" + std::to_string(n) + ": not a finite number");
    st.positions.emplace_back(v[0], v[1], v[2]);
    if (got == 6) st.velocities.emplace_back(v[3], v[4], v[5]);
  }
  if (!st.velocities.empty() && st.velocities.size() != st.positions.size())
    s.fail("particles.file", p.string() + ": give velocities on every line or on none");
  if (st.positions.empty()) s.fail("particles.file", p.string() + " holds no particle");
  return st;
}

}  // namespace

InitialState initial_state(const scene::Scene& s, const Grid& g) {
  const std::string how = s.get_string("particles.init");
  if (how == "list") return from_list(s);
  if (how == "lattice") return from_lattice(s, g);
  return from_file(s);
}

}  // namespace coflux::dem
