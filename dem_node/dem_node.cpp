#include "dem_node/dem_node.hpp"

#include <spdlog/spdlog.h>

#include "common/scene_grid.hpp"
#include "msgs/validate.hpp"

namespace coflux::dem {

using namespace std::chrono;

DemNode::DemNode(msgs::Bus& bus, const scene::Scene& scene)
    : scene_(scene),
      grid_(grid_from_scene(scene)),
      solver_(scene, grid_),
      link_(bus, msgs::Role::dem, grid_.hash(), scene.hash()),
      fields_out_(bus),
      fluid_in_(bus) {
  std::string effects;
  for (const auto& e : solver_.active_effects()) effects += (effects.empty() ? "" : ", ") + e;
  spdlog::info("{} particles; active effects: {}", solver_.particles().size(), effects.empty() ? "none" : effects);
}

void DemNode::run() {
  const auto ready_timeout = milliseconds(int64_t(scene_.get_double("coupling.ready_timeout") * 1000));
  const auto deadline = milliseconds(int64_t(scene_.get_double("coupling.step_deadline") * 1000));
  link_.handshake(ready_timeout, [&] {
    return fields_out_.matched_readers() >= 1 && fluid_in_.matched_writers() >= 1;
  });

  msgs::ParticleFields out;
  out.header.run_id = link_.bus().run_id();
  out.header.grid_hash = grid_.hash();
  out.header.scene_hash = scene_.hash();
  out.cells = uint32_t(grid_.cells());
  msgs::FluidFields in;
  double solver_s = 0;

  for (uint64_t k = 0;; ++k) {
    const msgs::StepCommand cmd = link_.next_command(k, deadline);
    if (cmd.command == msgs::Command::stop) break;

    const msgs::Expected expect{link_.bus().run_id(), k, grid_.hash(), uint32_t(grid_.cells())};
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
        deadline, "FluidFields for step " + std::to_string(k));

    auto t0 = steady_clock::now();
    const CellSums& sums = solver_.couple({in.velocity.data(), in.pressure_gradient.data(), in.density, in.viscosity});
    solver_s += duration<double>(steady_clock::now() - t0).count();

    out.header.step = k;
    out.header.time = cmd.header.time;
    out.porosity = sums.porosity;
    out.solid_velocity = sums.solid_velocity;
    out.force_on_fluid = sums.force_on_fluid;
    out.beta = sums.beta;
    out.force_on_particles = {sums.force_on_particles.x(), sums.force_on_particles.y(), sums.force_on_particles.z()};
    out.particle_count = uint32_t(solver_.particles().size());
    out.solid_volume = sums.solid_volume;
    fields_out_.write(out);

    t0 = steady_clock::now();
    const Eigen::Vector3d impulse = solver_.advance(cmd.dt);
    solver_s += duration<double>(steady_clock::now() - t0).count();
    link_.announce(msgs::NodeState::stepped, k, {impulse.x(), impulse.y(), impulse.z()});
  }
  auto report = solver_.report();
  report["solver_s"] = solver_s;
  link_.announce(msgs::NodeState::done, 0, {}, {}, report.dump());
}

}  // namespace coflux::dem
