#include "dem_node/solver/initial_state.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "common/bead_sizes.hpp"
#include "common/scene.hpp"
#include "dem_node/solver/bed_file.hpp"
#include "dem_node/solver/column_bound.hpp"
#include "dem_node/solver/plane_of_motion.hpp"

namespace coflux::dem {

namespace {

std::string shortest(double v) {  // the shortest text that reads back as v
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

// Why a bead of diameter d cannot be in the scene ("" when it can): the checks of the time step,
// the walls and the neighbour cells are made for the scene's smallest and largest sizes.
std::string outside_sizes(double d, const BeadSizes& sizes) {
  if (!(d > 0.0) || !std::isfinite(d))
    return ": the diameter " + shortest(d) + " m is not a positive number";
  if (d < sizes.smallest() || d > sizes.largest())
    return ": the diameter " + shortest(d) + " m is outside the scene's sizes, " +
           shortest(sizes.smallest()) + " to " + shortest(sizes.largest()) +
           " m (particles.diameter, or particles.diameters for several)";
  return "";
}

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
  const ColumnBound column = ColumnBound::from_scene(s, 0.5 * d);
  const int64_t cap = s.has("particles.count") ? s.get_int("particles.count") : INT64_MAX;
  // fcc: the sites of a cubic grid of spacing pitch / sqrt(2) whose indices sum to an even number,
  // so that each site's nearest neighbours (twelve of them) sit at the pitch.
  const bool fcc = s.get_string("particles.lattice_kind") == "fcc";
  const double step = fcc ? pitch / std::numbers::sqrt2 : pitch;
  InitialState st;
  // Discs: one layer of sites, on the plane (the box's extent across it is not used).
  const PlaneOfMotion plane = PlaneOfMotion::from_scene(s, g);
  const auto steps = [&](int a) {
    return a == plane.normal ? 1 : int(std::floor((hi[a] - lo[a] - d) / step)) + 1;
  };
  const int nx = steps(0), ny = steps(1), nz = steps(2);
  for (int k = 0; k < nz && int64_t(st.positions.size()) < cap; ++k)
    for (int j = 0; j < ny && int64_t(st.positions.size()) < cap; ++j)
      for (int i = 0; i < nx && int64_t(st.positions.size()) < cap; ++i) {
        if (fcc && (i + j + k) % 2) continue;
        Eigen::Vector3d x =
            lo + Eigen::Vector3d(0.5 * d + i * step, 0.5 * d + j * step, 0.5 * d + k * step);
        if (plane.active()) x[plane.normal] = plane.coordinate;
        if (column.outside(x)) continue;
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
  if (p.extension() == ".h5") {
    InitialState st;
    try {
      st = read_bed(p.string());
    } catch (const std::exception& e) {
      s.fail("particles.file", e.what());
    }
    if (st.positions.empty()) s.fail("particles.file", p.string() + " holds no particle");
    const BeadSizes sizes = BeadSizes::from_scene(s);
    for (size_t i = 0; i < st.diameters.size(); ++i)
      if (const std::string why = outside_sizes(st.diameters[i], sizes); !why.empty())
        s.fail("particles.file", p.string() + ": bead " + std::to_string(i) + why);
    return st;
  }
  std::ifstream f(p);
  if (!f) s.fail("particles.file", "cannot open " + p.string());
  const BeadSizes sizes = BeadSizes::from_scene(s);
  InitialState st;
  std::string line;
  size_t first_fields = 0;
  for (int n = 1; std::getline(f, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();  // a file written on Windows
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = p.string() + ":" + std::to_string(n);
    // Fields split by commas (or, without any comma, by blanks); each must be a number and
    // nothing else, so "0.5xyz" or a fourth column is refused rather than read in part.
    std::vector<std::string> fields;
    if (line.find(',') != std::string::npos) {
      std::istringstream in(line);
      for (std::string cell; std::getline(in, cell, ',');) fields.push_back(cell);
      if (line.back() == ',') fields.emplace_back();
    } else {
      std::istringstream in(line);
      for (std::string cell; in >> cell;) fields.push_back(cell);
    }
    if (fields.size() < 3 || fields.size() > 7 || fields.size() == 5)
      s.fail("particles.file", where + ": " + std::to_string(fields.size()) +
                                   " fields; expected x,y,z or x,y,z,vx,vy,vz, each optionally "
                                   "followed by the diameter d (m, m/s, m)");
    // Every line alike: a diameter on some lines only is more likely a slip than a mixture.
    if (first_fields == 0) first_fields = fields.size();
    if (fields.size() != first_fields)
      s.fail("particles.file", where + ": " + std::to_string(fields.size()) +
                                   " fields, and the first particle's line has " +
                                   std::to_string(first_fields));
    double v[7];
    for (size_t a = 0; a < fields.size(); ++a) {
      std::string cell = fields[a];
      const size_t b = cell.find_first_not_of(" \t"), e = cell.find_last_not_of(" \t");
      cell = b == std::string::npos ? std::string() : cell.substr(b, e - b + 1);
      const char* end = cell.data() + cell.size();
      const auto [stop, ec] = std::from_chars(cell.data(), end, v[a]);
      if (cell.empty() || ec != std::errc() || stop != end)
        s.fail("particles.file",
               where + ": field " + std::to_string(a + 1) + " '" + cell + "' is not a number");
      if (!std::isfinite(v[a]))
        s.fail("particles.file", where + ": field " + std::to_string(a + 1) + " is not finite");
    }
    st.positions.emplace_back(v[0], v[1], v[2]);
    if (fields.size() >= 6) st.velocities.emplace_back(v[3], v[4], v[5]);
    if (fields.size() == 4 || fields.size() == 7) {
      const double d = v[fields.size() - 1];
      if (const std::string why = outside_sizes(d, sizes); !why.empty())
        s.fail("particles.file", where + ": field " + std::to_string(fields.size()) + why);
      st.diameters.push_back(d);
    }
  }
  if (!st.velocities.empty() && st.velocities.size() != st.positions.size())
    s.fail("particles.file", p.string() + ": give velocities on every line or on none");
  if (st.positions.empty()) s.fail("particles.file", p.string() + " holds no particle");
  return st;
}

// Random sequential addition: draw centres uniformly in the pour box and keep each one that
// overlaps no bead placed before. It jams well short of a packed bed's solid fraction, so it
// fills a loose cloud quickly (bench-results/dem_solver_notes.txt); the run that follows lets it
// fall and settle.
InitialState from_pour(const scene::Scene& s, const Grid& g) {
  if (!s.has("particles.count")) s.fail("particles.init", "\"pour\" needs particles.count");
  const double d = s.get_double("particles.diameter"), r = 0.5 * d;
  const Eigen::Vector3d lo = s.has("particles.pour_lo") ? s.get_vec3("particles.pour_lo") : g.lo;
  const Eigen::Vector3d hi = s.has("particles.pour_hi") ? s.get_vec3("particles.pour_hi") : g.hi;
  Eigen::Vector3d a = lo.cwiseMax(g.lo).array() + r, b = hi.cwiseMin(g.hi).array() - r;
  // Discs: drawn on the plane; the pour box's extent across it is not used.
  const PlaneOfMotion plane = PlaneOfMotion::from_scene(s, g);
  for (int ax = 0; ax < 3; ++ax)
    if (!(b[ax] - a[ax] > 0) && ax != plane.normal)
      s.fail("particles.pour_lo", "the pour box inside the domain is thinner than a particle");
  const ColumnBound column = ColumnBound::from_scene(s, r);
  if (column.active) {  // the pour box cut to the column's square
    a.x() = std::max(a.x(), column.cx - column.r_max);
    a.y() = std::max(a.y(), column.cy - column.r_max);
    b.x() = std::min(b.x(), column.cx + column.r_max);
    b.y() = std::min(b.y(), column.cy + column.r_max);
  }
  if (plane.active()) a[plane.normal] = b[plane.normal] = plane.coordinate;
  const size_t count = size_t(s.get_int("particles.count"));
  const BeadSizes sizes = BeadSizes::from_scene(s);
  // Several sizes: the box is cut by the largest radius for all (r is the largest), and each
  // pair is kept apart by the sum of its own radii.
  std::vector<double> diameter =
      sizes.several() ? sizes.assign(count, uint64_t(s.get_int("particles.size_seed")))
                      : std::vector<double>(count, d);
  std::mt19937_64 rng(uint64_t(s.get_int("particles.pour_seed")));
  std::uniform_real_distribution<double> ux(a.x(), b.x()), uy(a.y(), b.y()), uz(a.z(), b.z());
  // Bins one diameter wide: a new centre can only overlap beads in its own and the 26 next bins.
  auto bin = [&](const Eigen::Vector3d& x) {
    return Eigen::Vector3i(int(std::floor((x.x() - a.x()) / d)),
                           int(std::floor((x.y() - a.y()) / d)),
                           int(std::floor((x.z() - a.z()) / d)));
  };
  auto key = [](int i, int j, int k) {
    return (uint64_t(uint32_t(i + 1)) << 42) ^ (uint64_t(uint32_t(j + 1)) << 21) ^
           uint64_t(uint32_t(k + 1));
  };
  std::unordered_map<uint64_t, std::vector<uint32_t>> bins;
  InitialState st;
  st.positions.reserve(count);
  // A cloud the pour can fill takes far fewer draws per bead, even at its end, than this cap
  // allows on average: reaching it means the box is too small for the count.
  const uint64_t max_draws = 200 * uint64_t(count) + 100000;
  for (uint64_t draw = 0; st.positions.size() < count; ++draw) {
    if (draw == max_draws)
      s.fail("particles.count",
             "the pour box holds only " + std::to_string(st.positions.size()) +
                 " particles placed at random; enlarge particles.pour_hi or lower "
                 "the count");
    Eigen::Vector3d x(ux(rng), uy(rng), uz(rng));
    if (plane.active()) x[plane.normal] = plane.coordinate;
    if (column.outside(x)) continue;
    const Eigen::Vector3i c = bin(x);
    const double di = diameter[st.positions.size()];
    bool free = true;
    for (int k = c.z() - 1; k <= c.z() + 1 && free; ++k)
      for (int j = c.y() - 1; j <= c.y() + 1 && free; ++j)
        for (int i = c.x() - 1; i <= c.x() + 1 && free; ++i) {
          const auto it = bins.find(key(i, j, k));
          if (it == bins.end()) continue;
          for (uint32_t o : it->second)
            if ((st.positions[o] - x).squaredNorm() <
                0.25 * (di + diameter[o]) * (di + diameter[o])) {
              free = false;
              break;
            }
        }
    if (!free) continue;
    bins[key(c.x(), c.y(), c.z())].push_back(uint32_t(st.positions.size()));
    st.positions.push_back(x);
  }
  // Bottom up, layer by layer and row by row, as the lattice: neighbours in space are then near in
  // memory, which the contact loops' caches need (a random order costs them a cache miss a pair).
  auto order = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector3i c = bin(x);
    return std::tuple(c.z(), c.y(), x.x());
  };
  std::vector<size_t> by(st.positions.size());
  std::iota(by.begin(), by.end(), size_t(0));
  std::sort(by.begin(), by.end(),
            [&](size_t l, size_t r) { return order(st.positions[l]) < order(st.positions[r]); });
  InitialState sorted;
  sorted.positions.reserve(by.size());
  for (size_t i : by) sorted.positions.push_back(st.positions[i]);
  if (sizes.several())
    for (size_t i : by) sorted.diameters.push_back(diameter[i]);
  return sorted;
}

}  // namespace

InitialState initial_state(const scene::Scene& s, const Grid& g) {
  const std::string how = s.get_string("particles.init");
  if (how == "none") {
    if (!s.has("insertion.count") || s.get_int("insertion.count") == 0)
      s.fail("particles.init",
             "\"none\" starts without beads, so it needs an [insertion] that adds some");
    return {};
  }
  InitialState st = how == "list"      ? from_list(s)
                    : how == "lattice" ? from_lattice(s, g)
                    : how == "pour"    ? from_pour(s, g)
                                       : from_file(s);
  // Beads without a diameter of their own (a list, a lattice, a file without the column) are
  // dealt the scene's sizes.
  const BeadSizes sizes = BeadSizes::from_scene(s);
  if (st.diameters.empty() && sizes.several())
    st.diameters = sizes.assign(st.positions.size(), uint64_t(s.get_int("particles.size_seed")));
  return st;
}

}  // namespace coflux::dem
