#include "coupler/xdmf_writer.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace coflux::coupler {

namespace {

// Row `row` of the dataset `path` of shape [rows, tail...], shown as `shown` (the row reshaped,
// e.g. nz ny nx 3 for a vector field on the grid).
// `width`, when set, is the row's shape in the file where it differs from `tail` (a row of
// particles holds `tail[0]` of them and NaN after).
std::string row_of(const XdmfRecord& r, const std::string& path, size_t row,
                   const std::vector<uint64_t>& tail, const std::string& shown,
                   const std::vector<uint64_t>& width = {}, int precision = 8,
                   const char* number_type = "Float") {
  const size_t rows = r.times.size();
  std::ostringstream start, stride, count, dims;
  start << row;
  stride << 1;
  count << 1;
  dims << rows;
  for (size_t k = 0; k < tail.size(); ++k) {
    start << " 0";
    stride << " 1";
    count << " " << tail[k];
    dims << " " << (width.empty() ? tail[k] : width[k]);
  }
  std::ostringstream s;
  s << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << shown << "\" Type=\"HyperSlab\">"
    << "<DataItem Dimensions=\"3 " << tail.size() + 1 << "\" Format=\"XML\">" << start.str() << " "
    << stride.str() << " " << count.str() << "</DataItem>"
    << "<DataItem Dimensions=\"" << dims.str() << "\" NumberType=\"" << number_type
    << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << r.h5_name << ":" << path
    << "</DataItem></DataItem>";
  return s.str();
}

}  // namespace

std::vector<XdmfField> xdmf_fields(const XdmfRecord& r) {
  std::vector<XdmfField> f{{"fluid_velocity", "/fields/fluid/velocity", true}};
  if (r.pressure) f.push_back({"pressure", "/fields/fluid/pressure", false});
  if (r.pressure_gradient)
    f.push_back({"pressure_gradient", "/fields/fluid/pressure_gradient", true});
  f.push_back({"porosity", "/fields/particles/porosity", false});
  if (r.implicit_drag) f.push_back({"solid_velocity", "/fields/particles/solid_velocity", true});
  f.push_back({"force_on_fluid", "/fields/particles/force_on_fluid", true});
  if (r.implicit_drag) f.push_back({"beta", "/fields/particles/beta", false});
  return f;
}

void write_xdmf_mesh(h5::Group& xdmf, const Grid& g) {
  const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
  const auto h = g.spacing();
  auto at = [&](int a, int i) {
    return g.stretched() ? g.faces[size_t(a)][size_t(i)] : g.lo[a] + i * h[a];
  };
  std::vector<double> points;
  points.reserve(3 * size_t(nx + 1) * size_t(ny + 1) * size_t(nz + 1));
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) points.insert(points.end(), {at(0, i), at(1, j), at(2, k)});
  auto point = [&](int i, int j, int k) {
    return uint64_t(i) + uint64_t(nx + 1) * (uint64_t(j) + uint64_t(ny + 1) * uint64_t(k));
  };
  std::vector<uint64_t> hexahedra;
  hexahedra.reserve(8 * g.cells());
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        hexahedra.insert(hexahedra.end(),
                         {point(i, j, k), point(i + 1, j, k), point(i + 1, j + 1, k),
                          point(i, j + 1, k), point(i, j, k + 1), point(i + 1, j, k + 1),
                          point(i + 1, j + 1, k + 1), point(i, j + 1, k + 1)});
  h5::Group m = xdmf.create_group("mesh");
  m.write_table("points", points, 3);
  m.write_table("hexahedra", hexahedra, 8);
}

std::string xdmf_text(const XdmfRecord& r) {
  const uint64_t c = r.grid.cells();
  const uint64_t points =
      uint64_t(r.grid.n[0] + 1) * uint64_t(r.grid.n[1] + 1) * uint64_t(r.grid.n[2] + 1);
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\" ?>\n<!-- coflux run record: " << r.h5_name
    << " (layout in coupler/record_layout.hpp) -->\n"
    << "<Xdmf Version=\"3.0\">\n<Domain>\n";
  if (r.particles > 0) {
    x << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    // The snapshots' own times; a record written before they had a cadence of their own has one
    // per recorded step.
    const std::vector<double>& times = r.particle_times.empty() ? r.times : r.particle_times;
    for (size_t s = 0; s < times.size(); ++s) {
      const uint64_t here = s < r.particle_counts.size() ? r.particle_counts[s] : r.particles;
      const std::string n = std::to_string(here);
      x << "<Grid Name=\"particles_" << s << "\" GridType=\"Uniform\">\n<Time Value=\"" << times[s]
        << "\"/>\n"
        << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
        << "\" NodesPerElement=\"1\"/>\n"
        << "<Geometry GeometryType=\"XYZ\">"
        << row_of(r, "/particles/position", s, {here, 3}, n + " 3", {r.particles, 3},
                  r.particle_precision)
        << "</Geometry>\n"
        << "<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"
        << row_of(r, "/particles/velocity", s, {here, 3}, n + " 3", {r.particles, 3},
                  r.particle_precision)
        << "</Attribute>\n"
        << "<Attribute Name=\"diameter\" AttributeType=\"Scalar\" Center=\"Node\">"
        << row_of(r, "/particles/diameter", s, {here}, n, {r.particles}, r.particle_precision)
        << "</Attribute>\n";
      if (r.particle_ids)
        x << "<Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">"
          << row_of(r, "/particles/id", s, {here}, n, {r.particles}, 8, "UInt") << "</Attribute>\n"
          << "<Attribute Name=\"spin\" AttributeType=\"Vector\" Center=\"Node\">"
          << row_of(r, "/particles/spin", s, {here, 3}, n + " 3", {r.particles, 3}, 4)
          << "</Attribute>\n";
      if (r.particle_fluid_force)
        x << "<Attribute Name=\"fluid_force\" AttributeType=\"Vector\" Center=\"Node\">"
          << row_of(r, "/particles/fluid_force", s, {here, 3}, n + " 3", {r.particles, 3}, 4)
          << "</Attribute>\n";
      x << "</Grid>\n";
    }
    x << "</Grid>\n";
  }
  x << "<Grid Name=\"fields\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  const std::string cells = std::to_string(c);
  const auto fields = xdmf_fields(r);
  for (const uint64_t s : r.field_rows) {
    x << "<Grid Name=\"fields_" << s << "\" GridType=\"Uniform\">\n<Time Value=\"" << r.times.at(s)
      << "\"/>\n"
      << "<Topology TopologyType=\"Hexahedron\" NumberOfElements=\"" << c
      << "\"><DataItem Dimensions=\"" << c
      << " 8\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << r.h5_name
      << ":/xdmf/mesh/hexahedra</DataItem></Topology>\n"
      << "<Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"" << points
      << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << r.h5_name
      << ":/xdmf/mesh/points</DataItem></Geometry>\n";
    for (const auto& f : fields)
      x << "<Attribute Name=\"" << f.name << "\" AttributeType=\""
        << (f.vector ? "Vector" : "Scalar") << "\" Center=\"Cell\"><DataItem Dimensions=\"" << cells
        << (f.vector ? " 3" : "") << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
        << r.h5_name << ":/xdmf/steps/" << s << "/" << f.name << "</DataItem></Attribute>\n";
    if (r.open_share)  // the same for every step
      x << "<Attribute Name=\"open_share\" AttributeType=\"Scalar\" Center=\"Cell\"><DataItem "
           "Dimensions=\""
        << cells << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << r.h5_name
        << ":/grid/open_share</DataItem></Attribute>\n";
    x << "</Grid>\n";
  }
  x << "</Grid>\n</Domain>\n</Xdmf>\n";
  return x.str();
}

void write_xdmf_file(const std::string& path, const XdmfRecord& r) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    f << xdmf_text(r);
    if (!f) throw std::runtime_error("could not write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace coflux::coupler
