#include "dem_node/dem_node.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "common/h5/checkpoint_file.hpp"
#include "common/scene_grid.hpp"
#include "dem_node/bed_file.hpp"
#include "dem_node/checkpoint.hpp"
#include "msgs/validate.hpp"

namespace coflux::dem {

using namespace std::chrono;

DemNode::DemNode(msgs::Bus& bus, const scene::Scene& scene, msgs::CheckpointOptions checkpoints)
    : scene_(scene),
      grid_(grid_from_scene(scene)),
      solver_(scene, grid_),
      link_(bus, msgs::Role::dem, grid_.hash(), scene.hash()),
      checkpoints_(std::move(checkpoints)),
      fields_out_(bus),
      snapshot_out_(bus),
      fluid_in_(bus) {
  std::string effects;
  for (const auto& e : solver_.active_effects()) effects += (effects.empty() ? "" : ", ") + e;
  spdlog::info("{} particles; active effects: {}; {} coupling", solver_.particles().size(),
               effects.empty() ? "none" : effects, scene.get_string("coupling.scheme"));
}

void DemNode::receive_fluid(uint64_t step, milliseconds deadline, msgs::FluidFields& in) {
  const msgs::Expected expect{link_.bus().run_id(), step, grid_.hash(), uint32_t(grid_.cells())};
  bool got = false;
  link_.wait(
      [&] {
        for (auto& s : fluid_in_.take()) {
          if (!s.valid) continue;
          if (auto why = msgs::check(s.data, expect); !why.empty()) {
            spdlog::warn("refused FluidFields: {}", why);
            continue;
          }
          in = std::move(s.data);
          got = true;
        }
        return got;
      },
      deadline, "FluidFields for step " + std::to_string(step));
}

void DemNode::publish_snapshot(uint64_t step, double time) {
  const Particles& p = solver_.particles();
  const size_t n = p.size();
  snapshot_.header.run_id = link_.bus().run_id();
  snapshot_.header.grid_hash = grid_.hash();
  snapshot_.header.scene_hash = scene_.hash();
  snapshot_.header.step = step;
  snapshot_.header.time = time;
  snapshot_.count = uint32_t(n);
  snapshot_.position.resize(3 * n);
  snapshot_.velocity.resize(3 * n);
  snapshot_.diameter.resize(n);
  for (size_t i = 0; i < n; ++i) {
    snapshot_.position[3 * i] = p.x[i], snapshot_.position[3 * i + 1] = p.y[i],
                           snapshot_.position[3 * i + 2] = p.z[i];
    snapshot_.velocity[3 * i] = p.vx[i], snapshot_.velocity[3 * i + 1] = p.vy[i],
                           snapshot_.velocity[3 * i + 2] = p.vz[i];
    snapshot_.diameter[i] = p.diameter[i];
  }
  snapshot_out_.write(snapshot_);
}

void DemNode::run() {
  const auto ready_timeout =
      milliseconds(int64_t(scene_.get_double("coupling.ready_timeout") * 1000));
  const auto deadline = milliseconds(int64_t(scene_.get_double("coupling.step_deadline") * 1000));
  const bool semi_implicit = scene_.get_string("coupling.scheme") == "semi_implicit";
  const auto record_every = uint64_t(scene_.get_int("output.record_every"));
  // The coupler reads ParticleFields and the snapshots too when it records; volatile samples
  // written before its reader matched would be lost.
  const uint32_t readers = 1 + (record_every > 0 ? 1 : 0);
  checkpoints_.check(scene_, "dem_node");
  uint64_t first = 0;
  if (!checkpoints_.resume.empty()) {
    first = restore_checkpoint(checkpoints_.resume, scene_, grid_, solver_);
    spdlog::info("resumed from {} at step {}", checkpoints_.resume, first);
  }
  link_.handshake(
      ready_timeout,
      [&] {
        return fields_out_.matched_readers() >= readers && fluid_in_.matched_writers() >= 1 &&
               (record_every == 0 || snapshot_out_.matched_readers() >= 1);
      },
      first);

  msgs::ParticleFields out;
  out.header.run_id = link_.bus().run_id();
  out.header.grid_hash = grid_.hash();
  out.header.scene_hash = scene_.hash();
  out.cells = uint32_t(grid_.cells());
  msgs::FluidFields in;
  bool have_next = false;  // semi_implicit: u_f(t_k) arrived in the previous step
  double solver_s = 0;

  for (uint64_t k = first;; ++k) {
    const msgs::StepCommand cmd = link_.next_command(k, deadline);
    if (cmd.command == msgs::Command::stop) break;
    if (cmd.command == msgs::Command::checkpoint)
      write_checkpoint(
          (std::filesystem::path(checkpoints_.dir) / checkpoint::step_dir_name(k)).string(), scene_,
          grid_, link_.bus().run_id(), k, cmd.header.time, solver_);

    if (!have_next) receive_fluid(k, deadline, in);
    auto t0 = steady_clock::now();
    const CellSums& sums =
        solver_.couple({in.velocity.data(), in.pressure_gradient.data(), in.density, in.viscosity});
    solver_s += duration<double>(steady_clock::now() - t0).count();

    out.header.step = k;
    out.header.time = cmd.header.time;
    out.porosity = sums.porosity;
    out.solid_velocity = sums.solid_velocity;
    out.force_on_fluid = sums.force_on_fluid;
    out.beta = sums.beta;
    out.force_on_particles = {sums.force_on_particles.x(), sums.force_on_particles.y(),
                              sums.force_on_particles.z()};
    out.particle_count = uint32_t(solver_.particles().size());
    out.solid_volume = sums.solid_volume;
    fields_out_.write(out);
    if (record_every > 0 && k % record_every == 0) publish_snapshot(k, cmd.header.time);

    if (semi_implicit) {
      // The fluid advanced with eps, u_s and beta; the particles now take their forces from the
      // fluid's u_f(t_k + dt), which is also the start of the next step.
      receive_fluid(k + 1, deadline, in);
      have_next = true;
      t0 = steady_clock::now();
      solver_.refresh_fluid_forces(
          {in.velocity.data(), in.pressure_gradient.data(), in.density, in.viscosity});
      solver_s += duration<double>(steady_clock::now() - t0).count();
    }

    t0 = steady_clock::now();
    const Eigen::Vector3d impulse = solver_.advance(cmd.dt);
    solver_s += duration<double>(steady_clock::now() - t0).count();
    link_.set_solver_s(solver_s);
    link_.announce(msgs::NodeState::stepped, k, {impulse.x(), impulse.y(), impulse.z()});
    // While the fluid still steps: the weights and porosity of the next exchange.
    t0 = steady_clock::now();
    solver_.prepare_coupling();
    solver_s += duration<double>(steady_clock::now() - t0).count();
  }
  if (const auto saved = save_bed_if_asked(scene_, solver_.particles()); !saved.empty())
    spdlog::info("wrote the final bed to {}", saved);
  auto report = solver_.report();
  report["solver_s"] = solver_s;
  link_.announce(msgs::NodeState::done, 0, {}, {}, report.dump());
}

}  // namespace coflux::dem
