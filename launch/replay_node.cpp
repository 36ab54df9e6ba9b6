#include "launch/replay_node.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "common/scene_grid.hpp"
#include "msgs/validate.hpp"
#include "participant/participant.hpp"

namespace coflux::launch {

using namespace std::chrono;
using msgs::Role;

ReplayNode::ReplayNode(msgs::Bus& bus, const scene::Scene& scene, const Recording& rec, Role as)
    : scene_(scene), rec_(rec), as_(as), bus_(bus) {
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

void ReplayNode::run() { as_ == Role::fluid ? run_as_fluid(bus_) : run_as_dem(bus_); }

void ReplayNode::check_recorded(uint64_t k) const {
  if (k >= rec_.rows() || k >= rec_.balance_rows())
    throw std::runtime_error("the recording ends at step " + std::to_string(rec_.rows()) +
                             "; the coupler asks for step " + std::to_string(k));
}

namespace {
nlohmann::json replay_report(uint64_t compared, const nlohmann::json& verdict) {
  return {{"metrics", nlohmann::json::object()},
          {"effects", nlohmann::json::object()},
          {"counters", {{"replayed_steps", compared}}},
          {"replay", verdict}};
}
}  // namespace

void ReplayNode::run_as_fluid(msgs::Bus& bus) {
  participant::Participant<Role::fluid> p(bus, scene_);
  p.initialize();
  spdlog::info("replaying fluid_node from {} ({} recorded steps)", rec_.path(), rec_.rows());
  msgs::FluidFields fl;
  msgs::ParticleFields pf, live_pf;
  for (participant::Step s; p.advance(s);) {
    check_recorded(s.k);
    rec_.fluid(s.k, fl);
    p.send_consuming(s.k, s.time, fl);
    p.receive(s.k, live_pf);
    rec_.particle_fields(s.k, pf);
    compare(s.k, live_pf, pf);
    p.complete(s.k, rec_.impulse_fluid(s.k));
    if (first_ && compared_ == s.k + 1 && first_->step == s.k)
      spdlog::warn("step {}: live dem_node differs from the record at {}[{}]: {:.17g} vs {:.17g}",
                   s.k, first_->field, first_->index, first_->live, first_->recorded);
  }
  p.finalize(replay_report(compared_, verdict()));
}

void ReplayNode::run_as_dem(msgs::Bus& bus) {
  // The recorded particles go to the record with the replayed fields, as dem_node sends them.
  participant::Participant<Role::dem> p(bus, scene_, {"", rec_.has_particles()});
  p.initialize();
  spdlog::info("replaying dem_node from {} ({} recorded steps)", rec_.path(), rec_.rows());
  msgs::FluidFields fl, live_fl;
  msgs::ParticleFields pf;
  msgs::ParticleSnapshot snap;
  for (participant::Step s; p.advance(s);) {
    check_recorded(s.k);
    p.receive(s.k, live_fl);
    rec_.fluid(s.k, fl);
    compare(s.k, live_fl, fl);
    rec_.particle_fields(s.k, pf);
    p.send(s.k, s.time, pf);
    if (rec_.has_particles() && p.recorded(s.k)) {
      if (p.snapshot_recorded(s.k) && !rec_.snapshot_of_step(s.k, snap))
        throw std::runtime_error(rec_.path() + " holds no particle snapshot of step " +
                                 std::to_string(s.k) + ", which the scene records");
      p.send_record(s.k, s.time, pf, snap);
    }
    p.complete(s.k, rec_.impulse_particles(s.k));
    if (first_ && compared_ == s.k + 1 && first_->step == s.k)
      spdlog::warn("step {}: live fluid_node differs from the record at {}[{}]: {:.17g} vs {:.17g}",
                   s.k, first_->field, first_->index, first_->live, first_->recorded);
  }
  p.finalize(replay_report(compared_, verdict()));
}

}  // namespace coflux::launch
