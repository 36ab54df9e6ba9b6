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

std::string xdmf_text(const XdmfRecord& r) {
  const uint64_t c = r.grid.cells();
  const auto h = r.grid.spacing();
  const int nx = r.grid.n[0], ny = r.grid.n[1], nz = r.grid.n[2];
  const std::string cells =
      std::to_string(nz) + " " + std::to_string(ny) + " " + std::to_string(nx);
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\" ?>\n<!-- coflux run record: " << r.h5_name
    << " (layout in coupler/record_layout.hpp) -->\n"
    << "<Xdmf Version=\"2.0\">\n<Domain>\n";

  x << "<Grid Name=\"fields\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (size_t s = 0; s < r.times.size(); ++s) {
    x << "<Grid Name=\"fields_" << s << "\" GridType=\"Uniform\">\n<Time Value=\"" << r.times[s]
      << "\"/>\n"
      << "<Topology TopologyType=\"" << (r.grid.stretched() ? "3DRectMesh" : "3DCoRectMesh")
      << "\" Dimensions=\"" << nz + 1 << " " << ny + 1 << " " << nx + 1 << "\"/>\n";
    if (r.grid.stretched()) {  // a stretched grid: each axis's face coordinates
      x << "<Geometry GeometryType=\"VXVYVZ\">";
      for (const auto& f : r.grid.faces) {
        x << "<DataItem Dimensions=\"" << f.size() << "\" Format=\"XML\">";
        for (size_t i = 0; i < f.size(); ++i) x << (i ? " " : "") << f[i];
        x << "</DataItem>";
      }
      x << "</Geometry>\n";
    } else {
      x << "<Geometry GeometryType=\"ORIGIN_DXDYDZ\">"
        << "<DataItem Dimensions=\"3\" Format=\"XML\">" << r.grid.lo.z() << " " << r.grid.lo.y()
        << " " << r.grid.lo.x() << "</DataItem><DataItem Dimensions=\"3\" Format=\"XML\">" << h.z()
        << " " << h.y() << " " << h.x() << "</DataItem></Geometry>\n";
    }
    const struct {
      const char* name;
      const char* path;
      bool vector;
      bool recorded;
    } fields[] = {
        {"fluid_velocity", "/fields/fluid/velocity", true, true},
        {"pressure_gradient", "/fields/fluid/pressure_gradient", true, r.pressure_gradient},
        {"porosity", "/fields/particles/porosity", false, true},
        {"solid_velocity", "/fields/particles/solid_velocity", true, r.implicit_drag},
        {"force_on_fluid", "/fields/particles/force_on_fluid", true, true},
        {"beta", "/fields/particles/beta", false, r.implicit_drag}};
    for (const auto& f : fields) {
      if (!f.recorded) continue;
      x << "<Attribute Name=\"" << f.name << "\" AttributeType=\""
        << (f.vector ? "Vector" : "Scalar") << "\" Center=\"Cell\">"
        << (f.vector ? row_of(r, f.path, s, {c, 3}, cells + " 3")
                     : row_of(r, f.path, s, {c}, cells))
        << "</Attribute>\n";
    }
    if (r.open_share)  // the same for every step: the whole dataset, shaped as the cells
      x << "<Attribute Name=\"open_share\" AttributeType=\"Scalar\" Center=\"Cell\"><DataItem "
           "ItemType=\"HyperSlab\" Dimensions=\""
        << cells << "\" Type=\"HyperSlab\"><DataItem Dimensions=\"3 1\" Format=\"XML\">0 1 " << c
        << "</DataItem><DataItem Dimensions=\"" << c
        << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << r.h5_name
        << ":/grid/open_share</DataItem></DataItem></Attribute>\n";
    x << "</Grid>\n";
  }
  x << "</Grid>\n";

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
  x << "</Domain>\n</Xdmf>\n";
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
