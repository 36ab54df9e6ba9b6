#include "liggghts_node/solver/liggghts_bed.hpp"

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "common/scene.hpp"
#include "liggghts_node/solver/liggghts_input.hpp"

namespace coflux::liggghts {

LiggghtsBed::LiggghtsBed(MPI_Comm comm, const scene::Scene& s, const Grid& grid,
                         const Particles& initial, const std::string& work_dir,
                         const std::string& log_file, const std::string& restart_file)
    : comm_(comm) {
  substeps_ = int(s.get_int("dem.substeps"));
  h_ = s.get_double("coupling.interval") / substeps_;
  int rank = 0;
  MPI_Comm_rank(comm_, &rank);
  const std::string data = (std::filesystem::path(work_dir) / "beads.data").string();
  if (restart_file.empty() && rank == 0) {
    std::filesystem::create_directories(work_dir);
    write_data_file(data, initial, grid);
  }
  MPI_Barrier(comm_);
  tail_log_at_exit(log_file);
  engine_ = std::make_unique<LiggghtsEngine>(comm_, log_file);
  const LiggghtsInput in = liggghts_input(s, grid, data);
  engine_->commands(restart_file.empty() ? in.head() : in.head_from_restart(restart_file));
  if (in.granular_file.empty())
    engine_->commands(in.granular);
  else
    engine_->file(in.granular_file);
  engine_->commands(in.coupling);
  engine_->command("run 0");
  if (!restart_file.empty()) {
    // The set-up pass recomputed the forces with the velocities at the step (its contact damping
    // takes them), where the step that ended before the checkpoint had taken the half-step
    // velocities: the forces it left are put back, so the first kick is the one the run without a
    // stop would have made.
    const int n = engine_->nlocal();
    double** saved = engine_->fix_vectors(kSavedForceFix);
    double** f = engine_->vec3("f");
    for (int i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) f[i][a] = saved[i][a];
  }
}

size_t LiggghtsBed::local_count() const { return size_t(engine_->nlocal()); }

void LiggghtsBed::read_local(Particles& p) const {
  const int n = engine_->nlocal();
  double** x = engine_->vec3("x");
  double** v = engine_->vec3("v");
  double** w = engine_->vec3("omega");
  const double* r = engine_->scalar("radius");
  const double* m = engine_->scalar("rmass");
  // In id order, whatever order LIGGGHTS keeps them in (it sorts them in space now and then, and
  // a restart hands them over in its own): the coupling's sums then add the beads in one order.
  const int* id = engine_->ids();
  order_.resize(size_t(n));
  std::iota(order_.begin(), order_.end(), 0);
  std::sort(order_.begin(), order_.end(), [id](int a, int b) { return id[a] < id[b]; });
  for (int k = 0; k < n; ++k) {
    const int i = order_[size_t(k)];
    p.x[k] = x[i][0], p.y[k] = x[i][1], p.z[k] = x[i][2];
    p.vx[k] = v[i][0], p.vy[k] = v[i][1], p.vz[k] = v[i][2];
    p.wx[k] = w[i][0], p.wy[k] = w[i][1], p.wz[k] = w[i][2];
    const double d = 2.0 * r[i];
    p.diameter[k] = d;
    p.volume[k] = std::numbers::pi * d * d * d / 6.0;
    p.mass[k] = m[i];
    p.inertia[k] = 0.1 * m[i] * d * d;
  }
}

void LiggghtsBed::gather(Particles& all) const {
  const size_t n = size_t(engine_->natoms());
  all.resize(n);
  engine_->gather("x", 1, 3, buffer_);
  for (size_t i = 0; i < n; ++i)
    all.x[i] = buffer_[3 * i], all.y[i] = buffer_[3 * i + 1], all.z[i] = buffer_[3 * i + 2];
  engine_->gather("v", 1, 3, buffer_);
  for (size_t i = 0; i < n; ++i)
    all.vx[i] = buffer_[3 * i], all.vy[i] = buffer_[3 * i + 1], all.vz[i] = buffer_[3 * i + 2];
  engine_->gather("omega", 1, 3, buffer_);
  for (size_t i = 0; i < n; ++i)
    all.wx[i] = buffer_[3 * i], all.wy[i] = buffer_[3 * i + 1], all.wz[i] = buffer_[3 * i + 2];
  engine_->gather("radius", 1, 1, buffer_);
  for (size_t i = 0; i < n; ++i) {
    const double d = 2.0 * buffer_[i];
    all.diameter[i] = d;
    all.volume[i] = std::numbers::pi * d * d * d / 6.0;
  }
  engine_->gather("rmass", 1, 1, buffer_);
  for (size_t i = 0; i < n; ++i) {
    all.mass[i] = buffer_[i];
    all.inertia[i] = 0.1 * buffer_[i] * all.diameter[i] * all.diameter[i];
  }
}

void LiggghtsBed::set_fluid_forces(const dem::Forces& f) {
  const int n = engine_->nlocal();
  double** held = engine_->fix_vectors(kForceFix);
  double** total = engine_->vec3("f");
  if (order_.size() != size_t(n))
    throw std::logic_error("LiggghtsBed::set_fluid_forces: read_local() first, for these beads");
  for (int k = 0; k < n; ++k) {
    const int i = order_[size_t(k)];
    const double next[3] = {f.fx[size_t(k)], f.fy[size_t(k)], f.fz[size_t(k)]};
    for (int a = 0; a < 3; ++a) {
      total[i][a] += next[a] - held[i][a];
      held[i][a] = next[a];
    }
  }
}

Eigen::Vector3d LiggghtsBed::advance() {
  engine_->command("run " + std::to_string(substeps_) + " pre no post no");
  const auto mean = engine_->fix_global3(kImpulseFix);
  return double(substeps_) * h_ * Eigen::Vector3d(mean[0], mean[1], mean[2]);
}

void LiggghtsBed::write_restart(const std::string& path) {
  const int n = engine_->nlocal();
  double** saved = engine_->fix_vectors(kSavedForceFix);
  double** f = engine_->vec3("f");
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) saved[i][a] = f[i][a];
  engine_->command("write_restart " + path);
}

long long LiggghtsBed::step() const {
  return static_cast<long long>(engine_->equal_variable(kStepVariable));
}

}  // namespace coflux::liggghts
