#include "launch/replay_node.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "common/scene_grid.hpp"
#include "msgs/record_copy.hpp"
#include "msgs/validate.hpp"

namespace coflux::launch {

using namespace std::chrono;
using msgs::Role;

ReplayNode::ReplayNode(msgs::Bus& bus, const scene::Scene& scene, const Recording& rec, Role as)
    : scene_(scene),
      rec_(rec),
      as_(as),
      link_(bus, as, grid_from_scene(scene).hash(), scene.hash()) {
  // The live side may run another scene (coflux replay --set), but on the recording's grid, clock
  // and scheme, with the same arrays exchanged.
  if (scene.hash() != rec.scene_hash()) {
    const auto recorded = scene::Scene::load_text(rec.scene_text(), rec.path());
    auto differs = [&](const char* what) {
      throw std::runtime_error(rec.path() + ": the scene given has another " + what +
                               " than the recorded one; a replay keeps the recording's");
    };
    if (grid_from_scene(scene).hash() != grid_from_scene(recorded).hash()) differs("grid");
    if (scene.get_double("coupling.interval") != recorded.get_double("coupling.interval"))
      differs("coupling.interval");
    if (scene.get_string("coupling.scheme") != recorded.get_string("coupling.scheme"))
      differs("coupling.scheme");
    const ExchangedFields a = exchanged_fields(scene), b = exchanged_fields(recorded);
    if (a.pressure_gradient != b.pressure_gradient || a.implicit_drag != b.implicit_drag)
      differs("set of exchanged arrays (an effect that reads the pressure gradient?)");
  }
  if (rec.record_every() != 1)
    throw std::runtime_error(rec.path() + ": recorded every " + std::to_string(rec.record_every()) +
                             " steps; a replay needs every step (output.record_every = 1)");
  if (rec.scheme() == "semi_implicit")
    throw std::runtime_error(rec.path() +
                             ": replay of the semi_implicit scheme is not supported yet "
                             "(its fluid publishes u_f(t_k + dt) within step k)");
}

void ReplayNode::note(uint64_t k, const std::string& field, const std::vector<double>& live,
                      const std::vector<double>& rec) {
  if (first_) return;
  if (live.size() != rec.size()) {
    first_ = FirstDifference{k, field + " (length)", 0, double(live.size()), double(rec.size())};
    return;
  }
  // Bit for bit: equal doubles have equal bytes (the one NaN that gets past the sample checks is
  // a pressure drop not measured, the same quiet NaN on both sides).
  if (std::memcmp(live.data(), rec.data(), live.size() * sizeof(double)) == 0) return;
  for (size_t i = 0; i < live.size(); ++i)
    if (std::memcmp(&live[i], &rec[i], sizeof(double)) != 0) {
      first_ = FirstDifference{k, field, i, live[i], rec[i]};
      return;
    }
}

template <>
void ReplayNode::compare(uint64_t k, const msgs::ParticleFields& live,
                         const msgs::ParticleFields& rec) {
  note(k, "porosity", live.porosity, rec.porosity);
  note(k, "solid_velocity", live.solid_velocity, rec.solid_velocity);
  note(k, "force_on_fluid", live.force_on_fluid, rec.force_on_fluid);
  note(k, "beta", live.beta, rec.beta);
  note(k, "force_on_particles", {live.force_on_particles.begin(), live.force_on_particles.end()},
       {rec.force_on_particles.begin(), rec.force_on_particles.end()});
  note(k, "particle_count", {double(live.particle_count)}, {double(rec.particle_count)});
  note(k, "solid_volume", {live.solid_volume}, {rec.solid_volume});
  ++compared_;
}

template <>
void ReplayNode::compare(uint64_t k, const msgs::FluidFields& live, const msgs::FluidFields& rec) {
  note(k, "velocity", live.velocity, rec.velocity);
  note(k, "pressure_gradient", live.pressure_gradient, rec.pressure_gradient);
  note(k, "density", {live.density}, {rec.density});
  note(k, "viscosity", {live.viscosity}, {rec.viscosity});
  note(k, "pressure_drop", {live.pressure_drop}, {rec.pressure_drop});
  ++compared_;
}

nlohmann::json ReplayNode::verdict() const {
  nlohmann::json j = {{"as", as_ == Role::fluid ? "fluid" : "dem"},
                      {"recording", rec_.path()},
                      {"steps_compared", compared_},
                      {"identical", !first_.has_value()}};
  if (first_) {
    char live[32], rec[32];
    std::snprintf(live, sizeof live, "%.17g", first_->live);
    std::snprintf(rec, sizeof rec, "%.17g", first_->recorded);
    j["first_difference"] = {{"step", first_->step},
                             {"field", first_->field},
                             {"index", first_->index},
                             {"live", live},
                             {"recorded", rec}};
  }
  return j;
}

void ReplayNode::run() {
  msgs::Bus& bus = link_.bus();
  const Grid grid = grid_from_scene(scene_);
  const auto ready_timeout =
      milliseconds(int64_t(scene_.get_double("coupling.ready_timeout") * 1000));
  const auto deadline = milliseconds(int64_t(scene_.get_double("coupling.step_deadline") * 1000));
  // The coupler records the replayed side's copies too, as it would the node's.
  const auto record_every = uint64_t(scene_.get_int("output.record_every"));
  const bool recorded = record_every > 0;
  auto recorded_step = [&](uint64_t k) { return recorded && k % record_every == 0; };
  const bool fluid = as_ == Role::fluid;

  // The replayed side's endpoints: what it published, and what it read from the live side.
  std::unique_ptr<msgs::Publisher<msgs::FluidFields>> fluid_out;
  std::unique_ptr<msgs::Publisher<msgs::ParticleFields>> particles_out;
  std::unique_ptr<msgs::RecordCopy<msgs::FluidFields>> fluid_copy;
  std::unique_ptr<msgs::RecordCopy<msgs::ParticleFields>> particles_copy;
  std::unique_ptr<msgs::RecordCopy<msgs::ParticleSnapshot>> snapshot_out;
  std::unique_ptr<msgs::Subscriber<msgs::FluidFields>> fluid_in;
  std::unique_ptr<msgs::Subscriber<msgs::ParticleFields>> particles_in;
  if (fluid) {
    fluid_out = std::make_unique<msgs::Publisher<msgs::FluidFields>>(bus);
    if (recorded) fluid_copy = std::make_unique<msgs::RecordCopy<msgs::FluidFields>>(bus);
    particles_in = std::make_unique<msgs::Subscriber<msgs::ParticleFields>>(bus);
  } else {
    particles_out = std::make_unique<msgs::Publisher<msgs::ParticleFields>>(bus);
    if (recorded) particles_copy = std::make_unique<msgs::RecordCopy<msgs::ParticleFields>>(bus);
    if (rec_.has_particles() && recorded)
      snapshot_out = std::make_unique<msgs::RecordCopy<msgs::ParticleSnapshot>>(bus);
    fluid_in = std::make_unique<msgs::Subscriber<msgs::FluidFields>>(bus);
  }
  link_.handshake(ready_timeout, [&] {
    if (fluid)
      return fluid_out->matched_readers() >= 1 && particles_in->matched_writers() >= 1 &&
             (!fluid_copy || fluid_copy->matched_readers() >= 1);
    return particles_out->matched_readers() >= 1 && fluid_in->matched_writers() >= 1 &&
           (!particles_copy || particles_copy->matched_readers() >= 1) &&
           (!snapshot_out || snapshot_out->matched_readers() >= 1);
  });
  spdlog::info("replaying {} from {} ({} recorded steps)", fluid ? "fluid_node" : "dem_node",
               rec_.path(), rec_.rows());

  auto stamp = [&](msgs::Header& h, uint64_t k, double t) {
    h = {bus.run_id(), k, t, grid.hash(), scene_.hash()};
  };
  msgs::FluidFields fl, live_fl;
  msgs::ParticleFields pf, live_pf;
  msgs::ParticleSnapshot snap;
  for (uint64_t k = 0;; ++k) {
    const msgs::StepCommand cmd = link_.next_command(k, deadline);
    if (cmd.command == msgs::Command::stop) break;
    if (k >= rec_.rows() || k >= rec_.balance_rows())
      throw std::runtime_error("the recording ends at step " + std::to_string(rec_.rows()) +
                               "; the coupler asks for step " + std::to_string(k));
    const msgs::Expected expect{
        bus.run_id(), k, grid.hash(), uint32_t(grid.cells()), exchanged_fields(scene_), {}};
    auto receive = [&](auto& sub, auto& into, const char* what) {
      bool got = false;
      link_.wait([&] { return got = msgs::take_checked(*sub, expect, what, into) || got; },
                 deadline, std::string(what) + " for step " + std::to_string(k));
    };
    if (fluid) {
      rec_.fluid(k, fl);
      stamp(fl.header, k, cmd.header.time);
      fluid_out->write(fl);
      if (fluid_copy && recorded_step(k)) fluid_copy->post(fl);
      receive(particles_in, live_pf, "ParticleFields");
      rec_.particle_fields(k, pf);
      compare(k, live_pf, pf);
      link_.announce(msgs::NodeState::stepped, k, rec_.impulse_fluid(k));
    } else {
      receive(fluid_in, live_fl, "FluidFields");
      rec_.fluid(k, fl);
      compare(k, live_fl, fl);
      rec_.particle_fields(k, pf);
      stamp(pf.header, k, cmd.header.time);
      particles_out->write(pf);
      if (particles_copy && recorded_step(k)) particles_copy->post(pf);
      if (snapshot_out && recorded_step(k)) {
        rec_.snapshot(k, snap);
        stamp(snap.header, k, cmd.header.time);
        snapshot_out->post(snap);
      }
      link_.announce(msgs::NodeState::stepped, k, rec_.impulse_particles(k));
    }
    if (first_ && compared_ == k + 1 && first_->step == k)
      spdlog::warn("step {}: live {} differs from the record at [{}]: {:.17g} vs {:.17g}", k,
                   first_->field, first_->index, first_->live, first_->recorded);
  }
  nlohmann::json report = {{"metrics", nlohmann::json::object()},
                           {"effects", nlohmann::json::object()},
                           {"counters", {{"replayed_steps", compared_}}},
                           {"replay", verdict()}};
  // The coupler's record is complete before "done".
  if (fluid_copy) fluid_copy->flush();
  if (particles_copy) particles_copy->flush();
  if (snapshot_out) snapshot_out->flush();
  link_.announce(msgs::NodeState::done, 0, {}, {}, report.dump());
}

}  // namespace coflux::launch
