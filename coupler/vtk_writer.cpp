#include "coupler/vtk_writer.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.hpp"

namespace coflux::coupler {

namespace {

namespace fs = std::filesystem;

// One XML VTK file: DataArray headers in the XML, their bytes appended raw after it, each block
// preceded by its length as a UInt64 (header_type="UInt64").
class AppendedFile {
 public:
  template <class T>
  void array(std::ostringstream& xml, const char* name, const char* type, int components,
             const T* values, size_t count) {
    xml << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\""
        << components << "\" format=\"appended\" offset=\"" << data_.size() << "\"/>\n";
    const uint64_t bytes = uint64_t(count * sizeof(T));
    const char* b = reinterpret_cast<const char*>(&bytes);
    data_.insert(data_.end(), b, b + sizeof bytes);
    const char* v = reinterpret_cast<const char*>(values);
    data_.insert(data_.end(), v, v + bytes);
  }
  void save(const std::string& path, const std::string& xml_head, const std::string& xml_tail) {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary);
      f << xml_head << "<AppendedData encoding=\"raw\">\n_";
      f.write(data_.data(), std::streamsize(data_.size()));
      f << "\n</AppendedData>\n" << xml_tail;
      if (!f) throw std::runtime_error("could not write " + tmp);
    }
    fs::rename(tmp, path);
  }

 private:
  std::vector<char> data_;
};

const char* const kHead =
    "<?xml version=\"1.0\"?>\n<VTKFile type=\"%s\" version=\"1.0\" byte_order=\"LittleEndian\" "
    "header_type=\"UInt64\">\n";

std::string head(const char* type) {
  char b[256];
  std::snprintf(b, sizeof b, kHead, type);
  return b;
}

}  // namespace

VtkWriter::VtkWriter(const std::string& out_dir, const scene::Scene& s, const Grid& grid,
                     std::vector<double> open_share)
    : out_dir_(out_dir),
      grid_(grid),
      open_share_(std::move(open_share)),
      every_(uint64_t(s.get_int("output.vtk_every"))) {
  if (every_ == 0) return;
  fs::create_directories(fs::path(out_dir_) / "vtk");
  // A resumed run continues the series: the steps its checkpoint came after, read back.
  std::ifstream pvd(fs::path(out_dir_) / "run.pvd");
  const std::regex entry("<DataSet timestep=\"([^\"]+)\" part=\"([01])\" file=\"([^\"]+)\"/>");
  for (std::string line; std::getline(pvd, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, entry)) continue;
    const double t = std::stod(m[1]);
    if (m[2] == "0")
      series_.push_back({t, m[3], ""});
    else if (!series_.empty() && series_.back().time == t)
      series_.back().particles = m[3];
  }
}

void VtkWriter::write(const msgs::FluidFields& f, const msgs::ParticleFields& p,
                      const msgs::ParticleSnapshot* snap) {
  const uint64_t k = f.header.step;
  const double t = f.header.time;
  // A resumed run writes again the steps after its checkpoint.
  while (!series_.empty() && series_.back().time >= t) series_.pop_back();
  const int nx = grid_.n[0], ny = grid_.n[1], nz = grid_.n[2];
  const size_t cells = grid_.cells();
  const auto h = grid_.spacing();

  {  // the fields: a RectilinearGrid on the faces, whatever the grid's grading
    std::ostringstream xml;
    xml.precision(17);
    xml << head("RectilinearGrid") << "<RectilinearGrid WholeExtent=\"0 " << nx << " 0 " << ny
        << " 0 " << nz << "\">\n<Piece Extent=\"0 " << nx << " 0 " << ny << " 0 " << nz
        << "\">\n<CellData Scalars=\"porosity\" Vectors=\"fluid_velocity\">\n";
    AppendedFile file;
    file.array(xml, "fluid_velocity", "Float64", 3, f.velocity.data(), f.velocity.size());
    if (f.pressure.size() == cells)
      file.array(xml, "pressure", "Float64", 1, f.pressure.data(), cells);
    if (f.pressure_gradient.size() == 3 * cells)
      file.array(xml, "pressure_gradient", "Float64", 3, f.pressure_gradient.data(), 3 * cells);
    file.array(xml, "porosity", "Float64", 1, p.porosity.data(), p.porosity.size());
    file.array(xml, "force_on_fluid", "Float64", 3, p.force_on_fluid.data(),
               p.force_on_fluid.size());
    if (!open_share_.empty())
      file.array(xml, "open_share", "Float64", 1, open_share_.data(), open_share_.size());
    xml << "</CellData>\n<Coordinates>\n";
    std::vector<double> faces[3];
    for (int a = 0; a < 3; ++a) {
      if (grid_.stretched()) {
        faces[a] = grid_.faces[size_t(a)];
      } else {
        for (int i = 0; i <= grid_.n[a]; ++i) faces[a].push_back(grid_.lo[a] + i * h[a]);
      }
      const char* name[] = {"x", "y", "z"};
      file.array(xml, name[a], "Float64", 1, faces[a].data(), faces[a].size());
    }
    xml << "</Coordinates>\n</Piece>\n</RectilinearGrid>\n";
    file.save((fs::path(out_dir_) / "vtk" / ("fields_" + std::to_string(k) + ".vtr")).string(),
              xml.str(), "</VTKFile>\n");
  }

  std::string particles;
  if (snap && snap->count > 0) {  // the beads: points, one vertex each
    const uint64_t n = snap->count;
    std::ostringstream xml;
    xml << head("PolyData") << "<PolyData>\n<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\""
        << n << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
        << "<PointData Scalars=\"diameter\" Vectors=\"velocity\">\n";
    AppendedFile file;
    file.array(xml, "id", "UInt32", 1, snap->id.data(), snap->id.size());
    file.array(xml, "diameter", "Float32", 1, snap->diameter.data(), snap->diameter.size());
    file.array(xml, "velocity", "Float32", 3, snap->velocity.data(), snap->velocity.size());
    if (snap->spin.size() == 3 * n)
      file.array(xml, "spin", "Float32", 3, snap->spin.data(), snap->spin.size());
    if (snap->fluid_force.size() == 3 * n)
      file.array(xml, "fluid_force", "Float32", 3, snap->fluid_force.data(),
                 snap->fluid_force.size());
    xml << "</PointData>\n<Points>\n";
    file.array(xml, "position", "Float32", 3, snap->position.data(), snap->position.size());
    xml << "</Points>\n<Verts>\n";
    std::vector<uint64_t> connectivity(n), offsets(n);
    for (uint64_t i = 0; i < n; ++i) connectivity[i] = i, offsets[i] = i + 1;
    file.array(xml, "connectivity", "UInt64", 1, connectivity.data(), n);
    file.array(xml, "offsets", "UInt64", 1, offsets.data(), n);
    xml << "</Verts>\n</Piece>\n</PolyData>\n";
    particles = "vtk/particles_" + std::to_string(k) + ".vtp";
    file.save((fs::path(out_dir_) / particles).string(), xml.str(), "</VTKFile>\n");
  }
  series_.push_back({t, "vtk/fields_" + std::to_string(k) + ".vtr", particles});
  write_series();
}

void VtkWriter::write_series() const {
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" "
       "byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const auto& e : series_) {
    x << "<DataSet timestep=\"" << e.time << "\" part=\"0\" file=\"" << e.fields << "\"/>\n";
    if (!e.particles.empty())
      x << "<DataSet timestep=\"" << e.time << "\" part=\"1\" file=\"" << e.particles << "\"/>\n";
  }
  x << "</Collection>\n</VTKFile>\n";
  write_file_atomically((fs::path(out_dir_) / "run.pvd").string(), x.str());
}

}  // namespace coflux::coupler
