#include "dem_node/node/dem_node.hpp"

#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>

#include "common/h5/checkpoint_file.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/solver/bed_file.hpp"
#include "dem_node/solver/check_references.hpp"
#include "dem_node/solver/checkpoint.hpp"
#include "msgs/validate.hpp"

namespace coflux::dem {

using namespace std::chrono;

DemNode::DemNode(msgs::Bus& bus, const scene::Scene& scene, runtime::CheckpointOptions checkpoints)
    : scene_(scene),
      grid_(grid_from_scene(scene)),
      solver_(scene, grid_),
      checkpoints_(std::move(checkpoints)),
      participant_(bus, scene, {checkpoints_.dir, /*snapshots=*/true}) {
  if (scene.get_string("dem.engine") != "coflux")
    scene.fail("dem.engine", "this scene's particles are moved by " +
                                 scene.get_string("dem.engine") +
                                 ": its particle side is liggghts_node, not dem_node");
  if (solver_.reads_pressure_gradient() && !participant_.exchanged().pressure_gradient)
    throw std::logic_error(
        "dem_node: an active effect reads the fluid's pressure gradient, which this scene's "
        "exchange leaves out (common/exchanged_fields.cpp does not know that effect)");
  if (RecordCadence::from_scene(scene).snapshots > 0)
    snapshots_ = std::make_unique<SnapshotWorker>();
  // The fluid waits for the exchange's forces before it can step, so the exchange may take its
  // share of the cores too (the launcher gives each node half).
  solver_.set_exchange_threads(std::min(2 * omp_get_max_threads(), omp_get_num_procs()));
  solver_.set_contact_threads(std::min(2 * omp_get_max_threads(), omp_get_num_procs()));
  std::string effects;
  for (const auto& e : solver_.active_effects()) effects += (effects.empty() ? "" : ", ") + e;
  spdlog::info("{} particles; active effects: {}; {} coupling", solver_.particles().size(),
               effects.empty() ? "none" : effects, scene.get_string("coupling.scheme"));
}

bool DemNode::receive_fluid(uint64_t step, msgs::FluidFields& in, bool stop_ends) {
  return participant_.receive(step, in, stop_ends);
}

namespace {
double since(steady_clock::time_point t) {
  return duration<double>(steady_clock::now() - t).count();
}
}  // namespace

void DemNode::exchange(uint64_t step, double time, const msgs::FluidFields& in) {
  const auto t0 = steady_clock::now();
  const CellSums& sums =
      solver_.couple({in.velocity.data(), in.pressure_gradient.data(), in.density, in.viscosity});
  timing_.couple_s += since(t0);
  timing_.solver_s += since(t0);
  const auto tp = steady_clock::now();
  out_.porosity = sums.porosity;
  out_.force_on_fluid = sums.force_on_fluid;
  if (participant_.exchanged().implicit_drag) {
    out_.solid_velocity = sums.solid_velocity;
    out_.beta = sums.beta;
  }
  out_.force_on_particles = {sums.force_on_particles.x(), sums.force_on_particles.y(),
                             sums.force_on_particles.z()};
  out_.particle_count = uint32_t(solver_.particles().size());
  out_.solid_volume = sums.solid_volume;
  participant_.send(step, time, out_);  // a copy: out_ is also the record's
  timing_.fields_write_s += since(tp);
  if (participant_.recorded(step)) {
    const auto ts = steady_clock::now();
    if (participant_.snapshot_recorded(step)) {
      // The snapshot is of the particles at t_k, so it is taken by now (begun when they got there,
      // or here); its copies go out once the step's own work is done (post_record_copies).
      take_snapshot(step, time);
    }
    copies_due_ = true;
    copies_step_ = step;
    copies_time_ = time;
    timing_.snapshot_s += since(ts);
  }
  timing_.publish_s += since(tp);
}

void DemNode::request_fluid_cells(uint64_t step) {
  const auto cells = solver_.fluid_cells_read();
  if (!cells) return;
  participant_.request_cells(step, {cells->first, cells->second});
}

void DemNode::post_record_copies() {
  if (!copies_due_) return;
  if (snapshots_) snapshots_->wait();
  // exchange() and take_snapshot() rebuild them
  participant_.send_record(copies_step_, copies_time_, out_, snapshot_);
  copies_due_ = false;
}

void DemNode::take_snapshot(uint64_t step, double time) {
  snapshot_.header.step = step;
  snapshot_.header.time = time;
  // Begun once the particles reached t_k (after the last step's preparation); the first step's
  // has no earlier moment.
  if (!snapshots_->pending()) {
    fill_snapshot(solver_.particles(), snapshot_);
    fill_fluid_force(&solver_.fluid_forces(), solver_.particles().size(), snapshot_);
  }
}

void DemNode::run() {
  participant::Participant<msgs::Role::dem>& p = participant_;
  const bool semi_implicit = scene_.get_string("coupling.scheme") == "semi_implicit";
  checkpoints_.check(scene_, "dem_node");
  uint64_t first = 0;
  if (!checkpoints_.resume.empty()) {
    first = restore_checkpoint(checkpoints_.resume, scene_, grid_, solver_);
    spdlog::info("resumed from {} at step {}", checkpoints_.resume, first);
  }
  p.initialize(first);

  out_.cells = uint32_t(grid_.cells());
  msgs::FluidFields in;
  bool have_next = false;  // semi_implicit: u_f(t_k) arrived in the previous step
  // explicit and one_way: the exchange of step k + 1 needs only the particles at t_k + dt and the
  // fluid's u_f(t_k + dt), which goes out at the end of the fluid's step k; done as soon as both
  // are there, the fluid finds its ParticleFields waiting when the coupler releases the step
  // instead of waiting for the DEM to hear of it. Not before a checkpoint: the checkpoint holds
  // the state before the exchange (the virtual-mass effect keeps the u_f it last saw).
  bool exchanged = false;
  const uint64_t steps = p.steps();

  auto tw = steady_clock::now();
  for (participant::Step s; p.advance(s);) {
    const uint64_t k = s.k;
    timing_.command_wait_s += since(tw);
    if (s.checkpoint) {
      if (exchanged)
        throw std::logic_error("dem_node: a checkpoint asked for step " + std::to_string(k) +
                               " after its exchange went out (runtime::checkpoint_due disagrees "
                               "with the coupler)");
      write_checkpoint(p.checkpoint_dir(k), scene_, grid_, p.bus().run_id(), k, s.time, solver_);
    }
    if (!exchanged && !have_next) receive_fluid(k, in);
    timing_.wait_s += since(tw);
    if (!exchanged) exchange(k, s.time, in);

    if (semi_implicit) {
      // The fluid advanced with eps, u_s and beta; the particles now take their forces from the
      // fluid's u_f(t_k + dt), which is also the start of the next step.
      receive_fluid(k + 1, in);
      have_next = true;
      const auto t0 = steady_clock::now();
      solver_.refresh_fluid_forces(
          {in.velocity.data(), in.pressure_gradient.data(), in.density, in.viscosity});
      timing_.solver_s += since(t0);
    }

    auto t0 = steady_clock::now();
    if (snapshots_) {  // the particles move from here
      snapshots_->wait();
      timing_.snapshot_s += since(t0);
      timing_.publish_s += since(t0);
      t0 = steady_clock::now();
    }
    const Eigen::Vector3d impulse = solver_.advance(s.dt);
    timing_.advance_s += since(t0);
    timing_.solver_s += since(t0);
    p.set_solver_s(timing_.solver_s, timing_.couple_s);
    const Eigen::Vector3d& later = solver_.deferred_impulse();
    p.complete(
        k, {{impulse.x(), impulse.y(), impulse.z()}, {}, {}, {later.x(), later.y(), later.z()}});
    // While the fluid still steps: the weights and porosity of the next exchange.
    t0 = steady_clock::now();
    solver_.prepare_coupling();
    timing_.prepare_s += since(t0);
    timing_.solver_s += since(t0);
    if (!semi_implicit && k + 1 < steps) {
      t0 = steady_clock::now();
      request_fluid_cells(k + 1);
      timing_.publish_s += since(t0);
    }
    t0 = steady_clock::now();
    post_record_copies();
    timing_.publish_s += since(t0);
    timing_.copies_s += since(t0);
    if (k + 1 < steps && p.snapshot_recorded(k + 1)) {
      // The particles are at t_{k+1} and stay there until the next advance.
      t0 = steady_clock::now();
      snapshots_->begin(solver_.particles(), &solver_.fluid_forces(), snapshot_);
      timing_.publish_s += since(t0);
      timing_.snapshot_s += since(t0);
    }

    exchanged = false;
    tw = steady_clock::now();
    if (!semi_implicit && k + 1 < steps && !p.checkpoint_due(k + 1)) {
      // A stop here is the end of the run (or a failure the next command reports).
      if (!receive_fluid(k + 1, in, true)) continue;
      timing_.wait_s += since(tw);
      // t_{k+1} as the coupler computes it, (k + 1) dt.
      exchange(k + 1, double(k + 1) * s.dt, in);
      exchanged = true;
      tw = steady_clock::now();
    }
  }
  if (const auto saved = save_bed_if_asked(scene_, solver_.particles()); !saved.empty())
    spdlog::info("wrote the final bed to {}", saved);
  post_record_copies();
  auto report = solver_.report();
  add_check_references(report, scene_);
  report["solver_s"] = timing_.solver_s;
  report["engine"] = {{"name", "coflux"}, {"threads", omp_get_max_threads()}};
  report["timing"] = {{"couple_s", timing_.couple_s},
                      {"advance_s", timing_.advance_s},
                      {"prepare_s", timing_.prepare_s},
                      {"publish_s", timing_.publish_s},
                      {"wait_s", timing_.wait_s},
                      {"fields_write_s", timing_.fields_write_s},
                      {"snapshot_s", timing_.snapshot_s},
                      {"copies_s", timing_.copies_s},
                      {"command_wait_s", timing_.command_wait_s}};
  p.finalize(std::move(report));
}

}  // namespace coflux::dem
