#include "saturne_node/solver/saturne_case.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/scene_grid.hpp"
#include "fluid_node/solver/models/vans/boundaries.hpp"

namespace coflux::saturne {
namespace fs = std::filesystem;

#ifndef COFLUX_SATURNE_SOURCES
#error "COFLUX_SATURNE_SOURCES: the folder of saturne_node/case, set by CMake"
#endif

std::string user_sources_dir() { return COFLUX_SATURNE_SOURCES; }

void write_box_mesh(const Grid& g, const std::string& path) {
  const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write the mesh " + path);
  auto node = [&](int i, int j, int k) { return 1 + i + (nx + 1) * (j + (ny + 1) * size_t(k)); };
  const auto h = g.spacing();
  std::fprintf(f, "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%zu\n",
               size_t(nx + 1) * (ny + 1) * (nz + 1));
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        std::fprintf(
            f, "%zu %.17g %.17g %.17g\n", node(i, j, k), i == nx ? g.hi.x() : g.lo.x() + i * h.x(),
            j == ny ? g.hi.y() : g.lo.y() + j * h.y(), k == nz ? g.hi.z() : g.lo.z() + k * h.z());
  const size_t quads = 2 * (size_t(ny) * nz + size_t(nx) * nz + size_t(nx) * ny);
  std::fprintf(f, "$EndNodes\n$Elements\n%zu\n", g.cells() + quads);
  size_t e = 0;
  // The cells first, in the coupling grid's order.
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        std::fprintf(f, "%zu 5 2 7 7 %zu %zu %zu %zu %zu %zu %zu %zu\n", ++e, node(i, j, k),
                     node(i + 1, j, k), node(i + 1, j + 1, k), node(i, j + 1, k), node(i, j, k + 1),
                     node(i + 1, j, k + 1), node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1));
  // Boundary quads, their nodes turning about the outward normal.
  auto quad = [&](int tag, size_t a, size_t b, size_t c, size_t d) {
    std::fprintf(f, "%zu 3 2 %d %d %zu %zu %zu %zu\n", ++e, tag, tag, a, b, c, d);
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      quad(1, node(0, j, k), node(0, j, k + 1), node(0, j + 1, k + 1), node(0, j + 1, k));
      quad(2, node(nx, j, k), node(nx, j + 1, k), node(nx, j + 1, k + 1), node(nx, j, k + 1));
    }
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      quad(3, node(i, 0, k), node(i + 1, 0, k), node(i + 1, 0, k + 1), node(i, 0, k + 1));
      quad(4, node(i, ny, k), node(i, ny, k + 1), node(i + 1, ny, k + 1), node(i + 1, ny, k));
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      quad(5, node(i, j, 0), node(i, j + 1, 0), node(i + 1, j + 1, 0), node(i + 1, j, 0));
      quad(6, node(i, j, nz), node(i + 1, j, nz), node(i + 1, j + 1, nz), node(i, j + 1, nz));
    }
  std::fprintf(f, "$EndElements\n");
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write the mesh " + path);
}

namespace {

int side_code(fluid::vans::BoundaryKind k) {
  switch (k) {  // cs_user_boundary_conditions.c's kinds
    case fluid::vans::BoundaryKind::Wall:
      return 0;
    case fluid::vans::BoundaryKind::Slip:
      return 1;
    case fluid::vans::BoundaryKind::Inlet:
      return 2;
    case fluid::vans::BoundaryKind::Outlet:
      return 3;
    case fluid::vans::BoundaryKind::Periodic:
      return 4;
  }
  return 0;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream o(p);
  o << text;
  if (!o) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace

SaturneCase write_case(const scene::Scene& s, const std::string& root, bool porous) {
  const Grid g = grid_from_scene(s);
  SaturneCase c;
  c.study = fs::absolute(root).string();
  c.case_dir = c.study + "/fluid";
  c.mesh = c.study + "/MESH/grid.msh";
  c.link_dir = c.study + "/link";
  for (const char* d : {"MESH", "fluid/DATA", "fluid/SRC", "fluid/RESU", "fluid/SCRIPTS", "link"})
    fs::create_directories(fs::path(c.study) / d);
  write_box_mesh(g, c.mesh);

  for (const auto& e : fs::directory_iterator(user_sources_dir()))
    fs::copy_file(e.path(), fs::path(c.case_dir) / "SRC" / e.path().filename(),
                  fs::copy_options::overwrite_existing);

  const fluid::vans::Boundaries bc(s, g.n);
  const auto grav = s.get_vec3("gravity.g");
  const double dt = s.get_double("coupling.interval");
  const auto steps = uint64_t(std::llround(s.get_double("scene.duration") / dt));
  char buf[4096];
  std::snprintf(
      buf, sizeof buf,
      "/* Written by saturne_node from the scene '%s' (saturne_node/solver/"
      "saturne_case.cpp). */\n"
      "#define COFLUX_NX %d\n#define COFLUX_NY %d\n#define COFLUX_NZ %d\n"
      "#define COFLUX_LO_X %.17g\n#define COFLUX_LO_Y %.17g\n#define COFLUX_LO_Z %.17g\n"
      "#define COFLUX_HI_X %.17g\n#define COFLUX_HI_Y %.17g\n#define COFLUX_HI_Z %.17g\n"
      "#define COFLUX_DENSITY %.17g\n#define COFLUX_VISCOSITY %.17g\n"
      "#define COFLUX_GX %.17g\n#define COFLUX_GY %.17g\n#define COFLUX_GZ %.17g\n"
      "#define COFLUX_DT %.17g\n#define COFLUX_STEPS %llu\n#define COFLUX_POROUS %d\n"
      "#define COFLUX_SIDE_X_LO %d\n#define COFLUX_SIDE_X_HI %d\n"
      "#define COFLUX_SIDE_Y_LO %d\n#define COFLUX_SIDE_Y_HI %d\n"
      "#define COFLUX_SIDE_Z_LO %d\n#define COFLUX_SIDE_Z_HI %d\n",
      s.get_string("scene.name").c_str(), g.n[0], g.n[1], g.n[2], g.lo.x(), g.lo.y(), g.lo.z(),
      g.hi.x(), g.hi.y(), g.hi.z(), s.get_double("fluid.density"), s.get_double("fluid.viscosity"),
      grav.x(), grav.y(), grav.z(), dt, (unsigned long long)steps, porous ? 1 : 0,
      side_code(bc.face(0, 0).kind), side_code(bc.face(0, 1).kind), side_code(bc.face(1, 0).kind),
      side_code(bc.face(1, 1).kind), side_code(bc.face(2, 0).kind), side_code(bc.face(2, 1).kind));
  write_text(fs::path(c.case_dir) / "SRC" / "coflux_case.h", buf);

  // code_saturne reads the mesh and the build flags from here; no GUI file (setup.xml) is used.
  write_text(fs::path(c.case_dir) / "DATA" / "cs_user_scripts.py",
             "# Written by saturne_node (saturne_node/solver/saturne_case.cpp).\n"
             "def define_domain_parameters(domain):\n"
             "    if domain.param == None:\n"
             "        domain.preprocess_on_restart = False\n"
             "        domain.mesh_input = None\n"
             "        domain.partition_input = None\n"
             "        domain.restart_input = None\n"
             "        domain.mesh_dir = None\n"
             "        domain.meshes = ['grid.msh']\n"
             "        domain.logging_args = None\n"
             "        domain.exec_solver = True\n"
             "        domain.solver_args = None\n"
             "        domain.compile_cflags = None\n"
             "        domain.compile_cxxflags = None\n"
             "        domain.compile_fcflags = None\n"
             "        domain.compile_libs = None\n"
             "        domain.debug = None\n"
             "    return\n\n"
             "def domain_prepare_data_add(domain):\n"
             "    return\n\n"
             "def domain_copy_results_add(domain):\n"
             "    return\n");
  return c;
}

}  // namespace coflux::saturne
