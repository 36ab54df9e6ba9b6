#pragma once
// One LIGGGHTS instance behind its C library interface (liggghts/library.h: lammps_open,
// lammps_command, the extract and gather calls), opened on an MPI communicator: every rank of it
// calls every method, in the same order, as LIGGGHTS's commands are collective.
//
// LIGGGHTS stops the process itself on a bad command (its error->all calls exit): the last lines
// of its log are then printed to stderr (tail_log_at_exit), so the reason is not lost.
#include <mpi.h>

#include <array>
#include <string>
#include <vector>

namespace coflux::liggghts {

class LiggghtsEngine {
 public:
  // `log_file` takes LIGGGHTS's log and screen output ("none": neither).
  LiggghtsEngine(MPI_Comm comm, const std::string& log_file);
  ~LiggghtsEngine();
  LiggghtsEngine(const LiggghtsEngine&) = delete;
  LiggghtsEngine& operator=(const LiggghtsEngine&) = delete;

  void command(const std::string& line);
  void commands(const std::vector<std::string>& lines);
  void file(const std::string& path);

  // This rank's atoms, and pointers into LIGGGHTS's per-atom arrays (valid until the next command
  // that may migrate or grow them).
  int nlocal() const;
  int natoms() const;
  double** vec3(const char* name) const;   // "x", "v", "omega", "f"
  double* scalar(const char* name) const;  // "radius", "rmass"
  int* ids() const;
  // A fix property/atom's per-atom vector (3 per atom), as `fix ID all property/atom ...` made it.
  double** fix_vectors(const char* fix_id) const;
  // A global fix vector's entries (fix ave/time), the same on every rank.
  std::array<double, 3> fix_global3(const char* fix_id) const;
  // Every atom's `count` values of the per-atom array `name` in id order (ids 1..natoms), on every
  // rank.
  void gather(const char* name, int type_double, int count, std::vector<double>& out) const;
  // An equal-style variable's value (`variable NAME equal step`, say), the same on every rank.
  double equal_variable(const char* name) const;

  const std::string& log_file() const { return log_; }

 private:
  void* lmp_ = nullptr;
  std::string log_;
};

// Prints the last lines of `log_file` to stderr if the process exits while a LIGGGHTS instance is
// open (LIGGGHTS stopping it on an error), unless disarmed.
void tail_log_at_exit(const std::string& log_file);
void disarm_log_tail();

}  // namespace coflux::liggghts
