// coupler.json, the coupler's account of a run (run_summary.hpp).
#include "coupler/run_summary.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>

#include "common/atomic_file.hpp"

namespace coflux::coupler {

using msgs::Role;

nlohmann::json RunSummary::to_json() const {
  nlohmann::json j;
  j["scene"] = scene;
  j["scene_file"] = scene_file;
  j["run_id"] = run_id;
  j["status"] = status;
  j["error"] = error;
  j["steps"] = steps;
  j["sim_time"] = sim_time;
  j["wall_s"] = {{"coupler", coupler_wall_s}};
  for (Role r : {Role::fluid, Role::dem})
    if (node_wall.count(r)) j["wall_s"][r == Role::fluid ? "fluid" : "dem"] = node_wall.at(r);
  j["scheme"] = scheme;
  // one_way: the fluid receives nothing, so the relative imbalance is 1 by definition whenever the
  // particles felt the fluid; `enforced` false says the coupler did not hand it back.
  j["balance"] = {
      {"max_rel_imbalance", audit.max_rel()},
      {"cumulative_rel_imbalance", audit.cumulative_rel()},
      {"enforced", audit.enforcing()},
      {"tolerance", audit.tolerance()},
      {"deferred_at_end", {audit.deferred().x(), audit.deferred().y(), audit.deferred().z()}},
      {"cum_impulse_particles",
       {audit.cum_particles().x(), audit.cum_particles().y(), audit.cum_particles().z()}},
      {"cum_impulse_fluid", {audit.cum_fluid().x(), audit.cum_fluid().y(), audit.cum_fluid().z()}}};
  if (record)
    j["record"] = {
        {"file", record->file}, {"every", record->every}, {"thread_busy_s", record->thread_busy_s}};
  j["checkpoints"] = {
      {"every", checkpoints.every},
      {"dir", checkpoints.dir},
      {"written", checkpoints.written},
      {"resumed_from",
       checkpoints.resumed_from ? nlohmann::json(*checkpoints.resumed_from) : nlohmann::json()},
      {"first_step", checkpoints.first_step}};
  // The coupled loop's wall time split; "overhead" is what the solvers' critical path does not
  // explain: the exchange over DDS, waiting, recording and checkpoints.
  const double overhead = timing.loop_s - timing.solver_critical_s;
  j["timing"] = {{"loop_s", timing.loop_s},
                 {"wait_s", timing.wait_s},
                 {"record_s", timing.record_s},
                 {"record_drain_s", timing.record_drain_s},
                 {"checkpoint_s", timing.checkpoint_s},
                 {"solver_critical_s", timing.solver_critical_s},
                 {"overhead_s", overhead},
                 {"overhead_share", timing.loop_s > 0 ? overhead / timing.loop_s : 0.0},
                 {"wakeups", wakeups}};
  nlohmann::json metrics = nlohmann::json::object(), effects = nlohmann::json::object();
  for (const auto& [role, rep] : reports) {
    const std::string side = role == Role::fluid ? "fluid" : "dem";
    if (rep.contains("metrics")) metrics.update(rep["metrics"]);
    effects[side] = rep.value("effects", nlohmann::json::object());
    j["counters"][side] = rep.value("counters", nlohmann::json::object());
    j["solver_s"][side] = rep.value("solver_s", 0.0);
    if (rep.contains("timing")) j["timing"][side] = rep["timing"];
    // Which code ran the side, on how many processes or threads (docs/liggghts.md).
    if (rep.contains("engine")) j["engine"][side] = rep["engine"];
  }
  // Every sample refused by any process of the run: of a writer that is not the run's peer, and
  // malformed ones (a run with a non-zero "total" was disturbed, though its result stands).
  nlohmann::json refused = {
      {"coupler",
       {{"foreign_writer", this->refused.foreign_writer}, {"malformed", this->refused.malformed}}}};
  uint64_t foreign = this->refused.foreign_writer, malformed = this->refused.malformed;
  for (const auto& [role, rep] : reports)
    if (rep.contains("refused")) {
      refused[role == Role::fluid ? "fluid" : "dem"] = rep["refused"];
      foreign += rep["refused"].value("foreign_writer", uint64_t(0));
      malformed += rep["refused"].value("malformed", uint64_t(0));
    }
  refused["foreign_writer"] = foreign;
  refused["malformed"] = malformed;
  j["refused"] = refused;
  j["metrics"] = metrics;
  j["checks"] = checks.is_array() ? checks : nlohmann::json::array();
  j["effects"] = effects;
  return j;
}

void RunSummary::write(const std::string& out_dir) const {
  const nlohmann::json j = to_json();
  // One line on stdout first: the launcher reads the account there, so a disk too full for the
  // file (or the log) does not lose it.
  std::printf("result %s\n",
              j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  std::fflush(stdout);
  try {
    write_file_atomically(out_dir + "/coupler.json",
                          j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
}

}  // namespace coflux::coupler
