#include "fluid_node/node/fluid_node.hpp"

#include <spdlog/spdlog.h>

#include <limits>

#include "common/scene_grid.hpp"
#include "fluid_node/solver/checkpoint.hpp"

namespace coflux::fluid {

using namespace std::chrono;

FluidNode::FluidNode(msgs::Bus& bus, const scene::Scene& scene,
                     runtime::CheckpointOptions checkpoints)
    : scene_(scene),
      grid_(grid_from_scene(scene)),
      model_(make_fluid_model(scene)),
      checkpoints_(std::move(checkpoints)),
      participant_(bus, scene, {checkpoints_.dir}),
      pressure_drop_(scene) {
  spdlog::info("fluid model '{}' on {}x{}x{} cells, {} coupling", model_->name(), grid_.n[0],
               grid_.n[1], grid_.n[2], scene.get_string("coupling.scheme"));
}

void FluidNode::run() {
  participant::Participant<msgs::Role::fluid>& p = participant_;
  const bool one_way = scene_.get_string("coupling.scheme") == "one_way";
  checkpoints_.check(scene_, "fluid_node");
  uint64_t first = 0;
  if (!checkpoints_.resume.empty()) {
    first = restore_checkpoint(checkpoints_.resume, scene_, grid_, *model_, pressure_drop_);
    spdlog::info("resumed from {} at step {}", checkpoints_.resume, first);
  }
  p.initialize(first);

  msgs::FluidFields out;
  msgs::ParticleFields in;
  // The pressure gradient goes out only when the particles read it, and is computed only when it
  // goes out or the bed's pressure-drop probe reads it.
  const bool sends_gradient = p.exchanged().pressure_gradient;
  const bool computes_gradient = sends_gradient || pressure_drop_.active();
  std::vector<double> unsent_gradient;
  double solver_s = 0;
  // Where the node's wall time goes, for the coupling-overhead benchmark's breakdown.
  double advance_s = 0, fields_s = 0, publish_s = 0, wait_s = 0;

  // one_way: the fluid ignores the particles, so its model sees no particle at all (eps = 1, no
  // force, no drag coefficient); the ParticleFields are still awaited and checked, to keep the
  // lockstep and the record.
  const size_t nc = grid_.cells();
  const std::vector<double> ones(nc, 1.0), zeros3(3 * nc, 0.0), zeros(nc, 0.0);
  const ParticleView no_particles{ones.data(), zeros3.data(), zeros3.data(), zeros.data()};

  // The cell-centred fields are the solver's work (solver_s); their send is the exchange's.
  auto publish = [&](uint64_t step, double time) {
    const auto t0 = steady_clock::now();
    out.density = model_->density();
    out.viscosity = model_->viscosity();
    std::vector<double>& gradient = sends_gradient ? out.pressure_gradient : unsent_gradient;
    if (!sends_gradient) out.pressure_gradient.clear();
    out.pressure_drop = std::numeric_limits<double>::quiet_NaN();
    if (computes_gradient) {
      model_->fields(out.velocity, gradient);
      if (pressure_drop_.active()) {
        out.pressure_drop = pressure_drop_.pressure_drop(gradient);
        pressure_drop_.sample(time, out.pressure_drop);
      }
    } else {
      model_->velocity_field(out.velocity);
    }
    out.pressure.clear();
    const auto t1 = steady_clock::now();
    solver_s += duration<double>(t1 - t0).count();
    fields_s += duration<double>(t1 - t0).count();
    // publish() rebuilds `out` before its next send. The pressure goes to the record alone, made
    // once the particle side has its fields.
    p.send_consuming(step, time, out,
                     [&](msgs::FluidFields& o) { model_->pressure_field(o.pressure); });
    publish_s += duration<double>(steady_clock::now() - t1).count();
  };

  for (participant::Step s; p.advance(s);) {
    const auto tw = steady_clock::now();
    if (s.checkpoint)
      write_checkpoint(p.checkpoint_dir(s.k), scene_, grid_, p.bus().run_id(), s.k, s.time, *model_,
                       pressure_drop_);
    // u_f(t_k) went out at the end of the previous step (or goes out here, for the first one, also
    // of a resumed run), and u_f(t_k + dt) goes out after the advance, with the step number k + 1
    // it starts: semi_implicit needs it within step k, and in the other schemes the particle side
    // finds it waiting when step k + 1 is released.
    if (s.k == first) publish(s.k, s.time);
    p.receive(s.k, in);

    const auto t0 = steady_clock::now();
    wait_s += duration<double>(t0 - tw).count();
    // An array the scene's exchange leaves out (common/exchanged_fields.hpp) is no array at all.
    auto array = [](const std::vector<double>& v) { return v.empty() ? nullptr : v.data(); };
    const ParticleView view = one_way ? no_particles
                                      : ParticleView{array(in.porosity), array(in.solid_velocity),
                                                     array(in.force_on_fluid), array(in.beta)};
    const Eigen::Vector3d ms(s.momentum_source[0], s.momentum_source[1], s.momentum_source[2]);
    const AppliedMomentum applied = model_->advance(s.dt, view, ms);
    const auto t1 = steady_clock::now();
    solver_s += duration<double>(t1 - t0).count();
    advance_s += duration<double>(t1 - t0).count();
    // t_{k+1} as the coupler computes it, (k + 1) dt, so the record's times do not depend on
    // which step published the fields.
    publish(s.k + 1, double(s.k + 1) * s.dt);
    p.set_solver_s(solver_s);
    auto v3 = [](const Eigen::Vector3d& v) { return msgs::Vec3{v.x(), v.y(), v.z()}; };
    p.complete(s.k, {v3(applied.from_particles), v3(applied.boundary), v3(applied.source)});
  }
  auto report = model_->report();
  pressure_drop_.report(report["metrics"]);
  report["solver_s"] = solver_s;
  report["timing"] = {
      {"advance_s", advance_s},
      {"fields_s", fields_s},
      {"publish_s", publish_s},
      {"wait_s", wait_s},
      {"requested_sends", p.partial_sends()},
      {"mean_cells_requested",
       p.partial_sends() ? double(p.cells_sent()) / double(p.partial_sends()) : 0.0}};
  report["model"] = model_->name();
  p.finalize(std::move(report));
}

}  // namespace coflux::fluid
