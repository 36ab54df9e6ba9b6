#include "fluid_node/fluid_node.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "common/exchanged_fields.hpp"
#include "common/h5/checkpoint_file.hpp"
#include "common/scene_grid.hpp"
#include "fluid_node/checkpoint.hpp"
#include "msgs/validate.hpp"

namespace coflux::fluid {

using namespace std::chrono;

FluidNode::FluidNode(msgs::Bus& bus, const scene::Scene& scene, msgs::CheckpointOptions checkpoints)
    : scene_(scene),
      grid_(grid_from_scene(scene)),
      model_(make_fluid_model(scene)),
      link_(bus, msgs::Role::fluid, grid_.hash(), scene.hash()),
      checkpoints_(std::move(checkpoints)),
      fields_out_(bus),
      particles_in_(bus),
      requests_in_(bus),
      pressure_drop_(scene) {
  if (scene.get_int("output.record_every") > 0)
    record_out_ = std::make_unique<msgs::RecordCopy<msgs::FluidFields>>(bus);
  spdlog::info("fluid model '{}' on {}x{}x{} cells, {} coupling", model_->name(), grid_.n[0],
               grid_.n[1], grid_.n[2], scene.get_string("coupling.scheme"));
}

msgs::CellRange FluidNode::requested_cells(uint64_t step) {
  msgs::CellRange cells;  // every cell, unless the DEM asked for fewer in time
  const msgs::Expected e{link_.bus().run_id(), step, grid_.hash(), uint32_t(grid_.cells()), {}, {}};
  for (auto& s : requests_in_.take()) {
    if (!s.valid || (s.data.header.run_id == e.run_id && s.data.header.step < step)) continue;
    if (auto why = msgs::check(s.data, e); !why.empty()) {
      spdlog::warn("refused FieldRequest: {}", why);
      continue;
    }
    cells = s.data.cells;
  }
  return cells;
}

void FluidNode::run() {
  const auto ready_timeout =
      milliseconds(int64_t(scene_.get_double("coupling.ready_timeout") * 1000));
  const auto deadline = milliseconds(int64_t(scene_.get_double("coupling.step_deadline") * 1000));
  const std::string scheme = scene_.get_string("coupling.scheme");
  // The coupler reads its copy of the fields when it records; volatile samples written before its
  // reader matched would be lost.
  const auto record_every = uint64_t(scene_.get_int("output.record_every"));
  checkpoints_.check(scene_, "fluid_node");
  uint64_t first = 0;
  if (!checkpoints_.resume.empty()) {
    first = restore_checkpoint(checkpoints_.resume, scene_, grid_, *model_, pressure_drop_);
    spdlog::info("resumed from {} at step {}", checkpoints_.resume, first);
  }
  link_.handshake(
      ready_timeout,
      [&] {
        return fields_out_.matched_readers() >= 1 && particles_in_.matched_writers() >= 1 &&
               (!record_out_ || record_out_->matched_readers() >= 1);
      },
      first);

  msgs::FluidFields out;
  out.header.run_id = link_.bus().run_id();
  out.header.grid_hash = grid_.hash();
  out.header.scene_hash = scene_.hash();
  out.cells = uint32_t(grid_.cells());
  out.density = model_->density();
  out.viscosity = model_->viscosity();
  msgs::ParticleFields in;
  // The pressure gradient goes out only when the particles read it, and is computed only when it
  // goes out or the bed's pressure-drop probe reads it.
  const ExchangedFields exchanged = exchanged_fields(scene_);
  const bool computes_gradient = exchanged.pressure_gradient || pressure_drop_.active();
  std::vector<double> unsent_gradient;
  std::vector<double>& gradient =
      exchanged.pressure_gradient ? out.pressure_gradient : unsent_gradient;
  double solver_s = 0;
  // Where the node's wall time goes, for the coupling-overhead benchmark's breakdown.
  double advance_s = 0, fields_s = 0, publish_s = 0, wait_s = 0;
  uint64_t partial_sends = 0, cells_sent = 0;  // FluidFields that carried only the requested cells

  // one_way: the fluid ignores the particles, so its model sees no particle at all (eps = 1, no
  // force, no drag coefficient); the ParticleFields are still awaited and checked, to keep the
  // lockstep and the record.
  const size_t nc = grid_.cells();
  const std::vector<double> ones(nc, 1.0), zeros3(3 * nc, 0.0), zeros(nc, 0.0);
  const ParticleView no_particles{ones.data(), zeros3.data(), zeros3.data(), zeros.data()};

  // The cell-centred fields are the solver's work (solver_s); their write is the exchange's.
  auto publish = [&](uint64_t step, double time) {
    const auto t0 = steady_clock::now();
    out.header.step = step;
    out.header.time = time;
    if (computes_gradient) {
      model_->fields(out.velocity, gradient);
      if (pressure_drop_.active()) {
        out.pressure_drop = pressure_drop_.pressure_drop(gradient);
        pressure_drop_.sample(time, out.pressure_drop);
      }
    } else {
      model_->velocity_field(out.velocity);
    }
    const auto t1 = steady_clock::now();
    solver_s += duration<double>(t1 - t0).count();
    fields_s += duration<double>(t1 - t0).count();
    out.sent = requested_cells(step);
    if (!out.sent.all()) ++partial_sends, cells_sent += out.sent.count;
    fields_out_.write(out);
    out.sent = {};
    // publish() rebuilds `out` before its next write.
    if (record_out_ && step % record_every == 0) record_out_->post_swapping(out);
    publish_s += duration<double>(steady_clock::now() - t1).count();
  };

  for (uint64_t k = first;; ++k) {
    const auto tw = steady_clock::now();
    const msgs::StepCommand cmd = link_.next_command(k, deadline);
    if (cmd.command == msgs::Command::stop) break;
    if (cmd.command == msgs::Command::checkpoint)
      write_checkpoint(
          (std::filesystem::path(checkpoints_.dir) / checkpoint::step_dir_name(k)).string(), scene_,
          grid_, link_.bus().run_id(), k, cmd.header.time, *model_, pressure_drop_);

    // u_f(t_k) went out at the end of the previous step (or goes out here, for the first one, also
    // of a resumed run), and u_f(t_k + dt) goes out after the advance, with the step number k + 1
    // it starts: semi_implicit needs it within step k, and in the other schemes the DEM finds it
    // waiting when step k + 1 is released instead of waiting for the fluid to hear of that step
    // (the state it is computed from is the same either way).
    if (k == first) publish(k, cmd.header.time);

    const msgs::Expected expect{link_.bus().run_id(),    k,         grid_.hash(),
                                uint32_t(grid_.cells()), exchanged, {}};
    bool got = false;
    link_.wait(
        [&] {
          return got = msgs::take_checked(particles_in_, expect, "ParticleFields", in) || got;
        },
        deadline, "ParticleFields for step " + std::to_string(k));

    const auto t0 = steady_clock::now();
    wait_s += duration<double>(t0 - tw).count();
    const ParticleView view = scheme == "one_way"
                                  ? no_particles
                                  : ParticleView{in.porosity.data(), in.solid_velocity.data(),
                                                 in.force_on_fluid.data(), in.beta.data()};
    const Eigen::Vector3d ms(cmd.momentum_source[0], cmd.momentum_source[1],
                             cmd.momentum_source[2]);
    const AppliedMomentum applied = model_->advance(cmd.dt, view, ms);
    const auto t1 = steady_clock::now();
    solver_s += duration<double>(t1 - t0).count();
    advance_s += duration<double>(t1 - t0).count();
    // t_{k+1} as the coupler computes it, (k + 1) dt, so the record's times do not depend on
    // which step published the fields.
    publish(k + 1, double(k + 1) * cmd.dt);
    link_.set_solver_s(solver_s);
    auto v3 = [](const Eigen::Vector3d& v) { return msgs::Vec3{v.x(), v.y(), v.z()}; };
    link_.announce(msgs::NodeState::stepped, k,
                   {v3(applied.from_particles), v3(applied.boundary), v3(applied.source)});
  }
  auto report = model_->report();
  pressure_drop_.report(report["metrics"]);
  report["solver_s"] = solver_s;
  report["timing"] = {{"advance_s", advance_s},
                      {"fields_s", fields_s},
                      {"publish_s", publish_s},
                      {"wait_s", wait_s},
                      {"wakeups", link_.bus().wakeups()}};
  report["model"] = model_->name();
  // How many of its FluidFields carried only the cells the DEM asked for, and how many a time.
  report["timing"]["requested_sends"] = partial_sends;
  report["timing"]["mean_cells_requested"] =
      partial_sends ? double(cells_sent) / double(partial_sends) : 0.0;
  if (record_out_) record_out_->flush();  // the coupler's record is complete before "done"
  link_.announce(msgs::NodeState::done, 0, {}, {}, report.dump());
}

}  // namespace coflux::fluid
