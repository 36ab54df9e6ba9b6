#include "liggghts_node/node/liggghts_node.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "common/exchanged_fields.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/node/snapshot_worker.hpp"
#include "dem_node/solver/bed_file.hpp"
#include "dem_node/solver/check_references.hpp"
#include "dem_node/solver/checkpoint.hpp"
#include "liggghts_node/solver/liggghts_input.hpp"

namespace coflux::liggghts {

using namespace std::chrono;
namespace fs = std::filesystem;

namespace {
double since(steady_clock::time_point t) {
  return duration<double>(steady_clock::now() - t).count();
}
constexpr const char* kRestartName = "liggghts.restart";

// The command of one step as rank 0 hands it to the others.
struct Order {
  int32_t go = 0;
  int32_t checkpoint = 0;
  uint64_t k = 0;
  double time = 0.0, dt = 0.0;
};
}  // namespace

LiggghtsNode::LiggghtsNode(MPI_Comm comm, msgs::Bus* bus, const scene::Scene& scene,
                           runtime::CheckpointOptions checkpoints, LiggghtsOptions options)
    : comm_(comm),
      scene_(scene),
      grid_(grid_from_scene(scene)),
      checkpoints_(std::move(checkpoints)),
      options_(std::move(options)),
      solver_(scene, grid_, dem::Integrator::external) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &ranks_);
  check_liggghts_scene(scene);
  pressure_gradient_ = exchanged_fields(scene).pressure_gradient;
  if (solver_.reads_pressure_gradient() && !pressure_gradient_)
    throw std::logic_error(
        "liggghts_node: an active effect reads the fluid's pressure gradient, which this scene's "
        "exchange leaves out");
  // Each rank sums its beads' solid volumes per cell; the porosity is of all of them.
  solver_.set_cell_reduction([this](std::vector<double>& v) {
    const auto t0 = steady_clock::now();
    MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), MPI_DOUBLE, MPI_SUM, comm_);
    timing_.mpi_s += since(t0);
  });
  solver_.set_whole_bed(&whole_);

  std::string work = options_.work_dir;
  if (work.empty()) {
    // One folder for all ranks: rank 0 makes it and tells the others.
    char name[256] = {};
    if (leader()) {
      std::string tmpl = (fs::temp_directory_path() / "coflux-liggghts-XXXXXX").string();
      if (!::mkdtemp(tmpl.data())) throw std::runtime_error("cannot make a folder under /tmp");
      std::snprintf(name, sizeof name, "%s", tmpl.c_str());
    }
    MPI_Bcast(name, sizeof name, MPI_CHAR, 0, comm_);
    work = temp_dir_ = name;
  }
  std::string restart;
  if (!checkpoints_.resume.empty())
    restart = (fs::path(checkpoints_.resume) / kRestartName).string();
  // LIGGGHTS writes its log from rank 0 only.
  bed_ = std::make_unique<LiggghtsBed>(comm_, scene, grid_, solver_.particles(), work,
                                       options_.log_file, restart);
  if (leader()) {
    participant_ = std::make_unique<participant::Participant<msgs::Role::dem>>(
        *bus, scene, participant::Options{checkpoints_.dir, /*snapshots=*/true});
    std::string effects;
    for (const auto& e : solver_.active_effects()) effects += (effects.empty() ? "" : ", ") + e;
    spdlog::info("LIGGGHTS moves {} beads on {} MPI rank(s); coflux's fluid forces: {}; log {}",
                 bed_->engine().natoms(), ranks_, effects.empty() ? "none" : effects,
                 options_.log_file);
  }
  const size_t nc = grid_.cells();
  velocity_.assign(3 * nc, 0.0);
  if (pressure_gradient_) pressure_gradient_field_.assign(3 * nc, 0.0);
  out_.cells = uint32_t(nc);
}

LiggghtsNode::~LiggghtsNode() {
  bed_.reset();
  if (!temp_dir_.empty() && leader()) {
    std::error_code ec;
    fs::remove_all(temp_dir_, ec);
  }
}

bool LiggghtsNode::next_step(participant::Step& s) {
  Order o;
  if (leader()) {
    const auto t0 = steady_clock::now();
    o.go = participant_->advance(s) ? 1 : 0;
    timing_.wait_s += since(t0);
    o.checkpoint = s.checkpoint ? 1 : 0;
    o.k = s.k;
    o.time = s.time;
    o.dt = s.dt;
  }
  MPI_Bcast(&o, int(sizeof o), MPI_BYTE, 0, comm_);
  s.k = o.k;
  s.time = o.time;
  s.dt = o.dt;
  s.checkpoint = o.checkpoint != 0;
  return o.go != 0;
}

void LiggghtsNode::receive_fluid(uint64_t k) {
  double props[2] = {0, 0};
  if (leader()) {
    msgs::FluidFields& in = in_;
    const auto t0 = steady_clock::now();
    participant_->receive(k, in);
    timing_.wait_s += since(t0);
    std::copy(in.velocity.begin(), in.velocity.end(), velocity_.begin());
    if (pressure_gradient_)
      std::copy(in.pressure_gradient.begin(), in.pressure_gradient.end(),
                pressure_gradient_field_.begin());
    props[0] = in.density;
    props[1] = in.viscosity;
  }
  const auto t0 = steady_clock::now();
  MPI_Bcast(velocity_.data(), int(velocity_.size()), MPI_DOUBLE, 0, comm_);
  if (pressure_gradient_)
    MPI_Bcast(pressure_gradient_field_.data(), int(pressure_gradient_field_.size()), MPI_DOUBLE, 0,
              comm_);
  MPI_Bcast(props, 2, MPI_DOUBLE, 0, comm_);
  timing_.mpi_s += since(t0);
  density_ = props[0];
  viscosity_ = props[1];
}

void LiggghtsNode::exchange(uint64_t k, double time) {
  auto t0 = steady_clock::now();
  dem::Particles& mine = solver_.external_particles(bed_->local_count());
  bed_->read_local(mine);
  const dem::CellSums& sums = solver_.couple(
      {velocity_.data(), pressure_gradient_ ? pressure_gradient_field_.data() : nullptr, density_,
       viscosity_});
  timing_.couple_s += since(t0);
  // The force sums of every rank's beads, on rank 0.
  t0 = steady_clock::now();
  const size_t nc = grid_.cells();
  reduced_.assign(3 * nc + 4, 0.0);
  auto& local = local_sums_;
  local.assign(sums.force_on_fluid.begin(), sums.force_on_fluid.end());
  local.insert(local.end(), {sums.force_on_particles.x(), sums.force_on_particles.y(),
                             sums.force_on_particles.z(), double(solver_.particles().size())});
  MPI_Reduce(local.data(), reduced_.data(), int(local.size()), MPI_DOUBLE, MPI_SUM, 0, comm_);
  timing_.mpi_s += since(t0);
  bed_->set_fluid_forces(solver_.fluid_forces());
  if (!leader()) return;
  out_.cells = uint32_t(nc);
  out_.porosity = sums.porosity;
  out_.force_on_fluid.assign(reduced_.begin(), reduced_.begin() + long(3 * nc));
  out_.force_on_particles = {reduced_[3 * nc], reduced_[3 * nc + 1], reduced_[3 * nc + 2]};
  out_.particle_count = uint32_t(reduced_[3 * nc + 3] + 0.5);
  out_.solid_volume = sums.solid_volume;
  participant_->send(k, time, out_);
  if (participant_->recorded(k)) {
    snapshot_.header.step = k;
    snapshot_.header.time = time;
    if (participant_->snapshot_recorded(k)) dem::fill_snapshot(whole_, snapshot_);
    participant_->send_record(k, time, out_, snapshot_);
  }
}

void LiggghtsNode::checkpoint(uint64_t k, double time) {
  std::string dir;
  if (leader()) {
    dir = participant_->checkpoint_dir(k);
    fs::create_directories(dir);
  }
  char buf[4096] = {};
  std::snprintf(buf, sizeof buf, "%s", dir.c_str());
  MPI_Bcast(buf, sizeof buf, MPI_CHAR, 0, comm_);
  dir = buf;
  // LIGGGHTS's restart first: the coupling state's file completes the checkpoint.
  bed_->write_restart((fs::path(dir) / kRestartName).string());
  if (leader())
    dem::write_checkpoint(dir, scene_, grid_, participant_->bus().run_id(), k, time, solver_);
}

void LiggghtsNode::run() {
  checkpoints_.check(scene_, "liggghts_node");
  uint64_t first = 0;
  if (!checkpoints_.resume.empty()) {
    first = dem::restore_checkpoint(checkpoints_.resume, scene_, grid_, solver_);
    if (leader()) spdlog::info("resumed from {} at step {}", checkpoints_.resume, first);
  }
  bed_->gather(whole_);
  if (leader()) participant_->initialize(first);
  const int substeps = bed_->substeps();
  for (participant::Step s; next_step(s);) {
    if (s.checkpoint) checkpoint(s.k, s.time);
    receive_fluid(s.k);
    exchange(s.k, s.time);
    auto t0 = steady_clock::now();
    const Eigen::Vector3d impulse = bed_->advance();
    timing_.advance_s += since(t0);
    t0 = steady_clock::now();
    bed_->gather(whole_);
    timing_.gather_s += since(t0);
    solver_.moved_externally(s.dt, substeps);
    if (leader()) {
      participant_->set_solver_s(timing_.couple_s + timing_.advance_s + timing_.gather_s,
                                 timing_.couple_s);
      participant_->complete(s.k, {{impulse.x(), impulse.y(), impulse.z()}, {}, {}, {}});
    }
  }
  // The effects' counters of every rank's beads (each counts its own), summed on rank 0; every
  // rank builds the same list, as the scene builds the same effects everywhere.
  nlohmann::json effects = solver_.report()["effects"];
  std::vector<double> counts;
  for (const auto& [name, c] : effects.items())
    for (const char* k : {"calls", "particle_evaluations"}) counts.push_back(c.value(k, 0.0));
  std::vector<double> total(counts.size(), 0.0);
  MPI_Reduce(counts.data(), total.data(), int(counts.size()), MPI_DOUBLE, MPI_SUM, 0, comm_);
  if (!leader()) return;
  size_t i = 0;
  for (auto& [name, c] : effects.items()) {
    c["calls"] = uint64_t(total[i++] / ranks_ + 0.5);  // each rank calls once per interval
    c["particle_evaluations"] = uint64_t(total[i++] + 0.5);
  }
  effects_ = std::move(effects);
  if (const auto saved = dem::save_bed_if_asked(scene_, whole_); !saved.empty())
    spdlog::info("wrote the final bed to {}", saved);
  participant_->finalize(report());
}

nlohmann::json LiggghtsNode::report() const {
  auto r = solver_.report();
  dem::add_check_references(r, scene_);
  if (!effects_.is_null()) r["effects"] = effects_;
  r["engine"] = {{"name", "liggghts"}, {"ranks", ranks_}, {"log", options_.log_file}};
  r["solver_s"] = timing_.couple_s + timing_.advance_s + timing_.gather_s;
  r["timing"] = {{"couple_s", timing_.couple_s},
                 {"advance_s", timing_.advance_s},
                 {"gather_s", timing_.gather_s},
                 {"mpi_s", timing_.mpi_s},
                 {"wait_s", timing_.wait_s}};
  return r;
}

}  // namespace coflux::liggghts
