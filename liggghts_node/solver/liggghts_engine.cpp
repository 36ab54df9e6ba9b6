#include "liggghts_node/solver/liggghts_engine.hpp"

#include <liggghts/library.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace coflux::liggghts {

namespace {
int g_open_engines = 0;  // LIGGGHTS instances not closed: an exit now is LIGGGHTS's
}  // namespace

LiggghtsEngine::LiggghtsEngine(MPI_Comm comm, const std::string& log_file) : log_(log_file) {
  std::vector<std::string> args{"liggghts", "-log", log_file, "-screen", "none", "-echo", "log"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  lammps_open(int(argv.size()), argv.data(), comm, &lmp_);
  if (!lmp_) throw std::runtime_error("LIGGGHTS did not open (lammps_open)");
  ++g_open_engines;
}

LiggghtsEngine::~LiggghtsEngine() {
  if (lmp_) lammps_close(lmp_);
  --g_open_engines;
}

void LiggghtsEngine::command(const std::string& line) {
  std::string copy = line;
  lammps_command(lmp_, copy.data());
}

void LiggghtsEngine::commands(const std::vector<std::string>& lines) {
  for (const auto& l : lines) command(l);
}

void LiggghtsEngine::file(const std::string& path) {
  lammps_file(lmp_, const_cast<char*>(path.c_str()));
}

int LiggghtsEngine::nlocal() const {
  return *static_cast<int*>(lammps_extract_global(lmp_, const_cast<char*>("nlocal")));
}

int LiggghtsEngine::natoms() const { return lammps_get_natoms(lmp_); }

double** LiggghtsEngine::vec3(const char* name) const {
  return static_cast<double**>(lammps_extract_atom(lmp_, const_cast<char*>(name)));
}

double* LiggghtsEngine::scalar(const char* name) const {
  return static_cast<double*>(lammps_extract_atom(lmp_, const_cast<char*>(name)));
}

int* LiggghtsEngine::ids() const {
  return static_cast<int*>(lammps_extract_atom(lmp_, const_cast<char*>("id")));
}

double** LiggghtsEngine::fix_vectors(const char* fix_id) const {
  // style 1: per-atom; type 2: an array (nlocal x 3)
  auto* p = static_cast<double**>(lammps_extract_fix(lmp_, const_cast<char*>(fix_id), 1, 2, 0, 0));
  if (!p) throw std::runtime_error(std::string("LIGGGHTS has no per-atom fix ") + fix_id);
  return p;
}

std::array<double, 3> LiggghtsEngine::fix_global3(const char* fix_id) const {
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) {
    // style 0: global; type 1: a vector entry, which the library hands over in a malloc'd double
    auto* p = static_cast<double*>(lammps_extract_fix(lmp_, const_cast<char*>(fix_id), 0, 1, i, 0));
    if (!p) throw std::runtime_error(std::string("LIGGGHTS has no global fix vector ") + fix_id);
    out[size_t(i)] = *p;
    std::free(p);
  }
  return out;
}

void LiggghtsEngine::gather(const char* name, int type_double, int count,
                            std::vector<double>& out) const {
  out.resize(size_t(natoms()) * size_t(count));
  lammps_gather_atoms(lmp_, const_cast<char*>(name), type_double, count, out.data());
}

double LiggghtsEngine::equal_variable(const char* name) const {
  auto* p = static_cast<double*>(
      lammps_extract_variable(lmp_, const_cast<char*>(name), const_cast<char*>("all")));
  if (!p) throw std::runtime_error(std::string("LIGGGHTS has no equal-style variable ") + name);
  const double v = *p;
  std::free(p);
  return v;
}

namespace {
std::string g_log_tail;
bool g_armed = false;
void print_tail() {
  if (!g_armed || g_open_engines == 0) return;
  std::ifstream f(g_log_tail);
  std::vector<std::string> lines;
  for (std::string l; std::getline(f, l);) lines.push_back(l);
  std::fprintf(stderr, "liggghts_node: LIGGGHTS ended the process; the last lines of %s:\n",
               g_log_tail.c_str());
  for (size_t i = lines.size() > 12 ? lines.size() - 12 : 0; i < lines.size(); ++i)
    std::fprintf(stderr, "  %s\n", lines[i].c_str());
}
}  // namespace

void tail_log_at_exit(const std::string& log_file) {
  if (log_file == "none") return;
  g_log_tail = log_file;
  if (!g_armed) std::atexit(print_tail);
  g_armed = true;
}

void disarm_log_tail() { g_armed = false; }

}  // namespace coflux::liggghts
