// The coupled loop: the checks at start, the steps in order, the momentum audit, checkpoints and
// the run's end (coupler.hpp).
#include "coupler/coupler.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "common/atomic_file.hpp"
#include "common/scene_grid.hpp"
#include "coupler/checkpoint.hpp"
#include "coupler/run_checks.hpp"
#include "coupler/run_summary.hpp"
#include "runtime/node_options.hpp"

namespace coflux::coupler {

using namespace std::chrono;

namespace {
// coupling.balance_tolerance, or the scheme's own: in semi_implicit the fluid takes the drag
// implicitly on its faces and the particles at their own positions, two discretizations of one
// force that differ within an interval (docs/protocol.md, "The momentum audit"); there the check
// catches a lost side or a sign, and the hand-back balances the sum.
double balance_tolerance(const scene::Scene& s) {
  if (s.has("coupling.balance_tolerance")) return s.get_double("coupling.balance_tolerance");
  return s.get_string("coupling.scheme") == "semi_implicit" ? 0.5 : 1e-10;
}

// code_Saturne's porous equations carry the pressure gradient's share on the particles' volume at
// the gradient they solve, the particles took it at the one before (docs/saturne.md, "The
// momentum audit"): the two differ while the flow changes, so the audit reports without handing
// back unless the scene sets a tolerance.
bool audit_enforced(const scene::Scene& s) {
  if (s.get_string("coupling.scheme") == "one_way") return false;
  return s.get_string("fluid.engine") != "code_saturne" || s.has("coupling.balance_tolerance");
}
}  // namespace

Coupler::Coupler(msgs::Bus& bus, const scene::Scene& scene, CouplerOptions options)
    : bus_(bus),
      scene_(scene),
      opt_(std::move(options)),
      grid_hash_(grid_from_scene(scene).hash()),
      scheme_(scene.get_string("coupling.scheme")),
      protocol_(bus, scene, grid_hash_),
      audit_(audit_enforced(scene) && !opt_.audit_only, balance_tolerance(scene)),
      timing_(scheme_ == "semi_implicit"),
      progress_(opt_.progress) {
  checkpoint_every_ = uint64_t(scene.get_int("output.checkpoint_every"));
  checkpoint_dir_ = !opt_.checkpoint_dir.empty() ? opt_.checkpoint_dir
                    : opt_.out_dir.empty()       ? std::string()
                                                 : opt_.out_dir + "/checkpoints";
  // The nodes wait for the record's readers before they say ready, and only a coupler with --out
  // has them: without, the handshake would time out with nothing said.
  if (opt_.out_dir.empty() && scene.get_int("output.record_every") > 0)
    throw RunFailure(
        "output.record_every = " + std::to_string(scene.get_int("output.record_every")) +
        " asks for a record but the coupler has no --out: give it --out DIR, or "
        "--set output.record_every=0 on every process");
  if (checkpoint_every_ > 0 && checkpoint_dir_.empty())
    throw RunFailure(
        "output.checkpoint_every = " + std::to_string(checkpoint_every_) +
        " asks for checkpoints but the coupler has neither --out nor --checkpoint-dir");
  if (!opt_.resume.empty()) {
    resumed_ = read_checkpoint(opt_.resume, scene, grid_hash_);
    audit_.load_state(resumed_->state);
    first_step_ = steps_done_ = resumed_->header.step;
    sim_time_ = resumed_->header.time;
    if (resumed_->state.count("record.present") == 0 && !opt_.out_dir.empty() &&
        scene.get_int("output.record_every") > 0)
      throw RunFailure(opt_.resume +
                       ": the run was not recorded, so it cannot continue its record");
  }
  // Before the Scene goes out: the nodes wait for the record's readers before they announce ready.
  if (!opt_.out_dir.empty() && scene.get_int("output.record_every") > 0)
    record_ = std::make_unique<RecordPacing>(bus, scene, opt_.out_dir,
                                             resumed_ ? &resumed_->state : nullptr,
                                             seconds_setting(scene, "coupling.step_deadline"));
  protocol_.announce_scene();
}

void Coupler::wait_records(size_t left) {
  record_->wait(left, steps_done_, [&] { protocol_.hold_statuses(); });
}

void Coupler::check_balance(uint64_t k) const {
  const bool interval = audit_.interval_exceeded();
  if (!interval && !audit_.cumulative_exceeded()) return;
  const auto& i = audit_.last();
  auto v = [](const Eigen::Vector3d& x) {
    return fmt::format("({:.9g}, {:.9g}, {:.9g})", x.x(), x.y(), x.z());
  };
  if (interval)
    throw RunFailure(fmt::format(
        "Newton's third law broken at step {}: the particles took {} N s from the fluid, the "
        "fluid's equations {} and its boundaries {}; relative imbalance {:.3g} exceeds "
        "coupling.balance_tolerance = {:.3g}",
        k, v(i.particles), v(i.fluid), v(i.boundary), audit_.last_rel(), audit_.tolerance()));
  throw RunFailure(fmt::format(
      "Newton's third law broken over steps 0 to {}: the particles took {} N s in all, the fluid "
      "{} (hand-backs included); relative imbalance {:.3g} exceeds coupling.balance_tolerance = "
      "{:.3g}",
      k, v(audit_.cum_particles()), v(audit_.cum_fluid()), audit_.cumulative_rel(),
      audit_.tolerance()));
}

void Coupler::write_checkpoint_file(uint64_t k, double t) {
  // Both nodes reported step k, which they announce only once their checkpoint file is in place;
  // the audit and the record are still as they were before step k.
  const std::string dir =
      (std::filesystem::path(checkpoint_dir_) / checkpoint::step_dir_name(k)).string();
  write_checkpoint(
      dir, {"coupler", k, t, scene_.hash(), grid_hash_, scene_.canonical_text(), bus_.run_id()},
      audit_, record_ ? &record_->writer().drain() : nullptr);
  ++checkpoints_written_;
  spdlog::info("checkpoint of step {} in {}", k, dir);
}

int Coupler::run() {
  try {
    protocol_.handshake(first_step_, sim_time_);
    if (record_)
      record_->accept_only(protocol_.node_participants().at(msgs::Role::fluid),
                           protocol_.node_participants().at(msgs::Role::dem));
    protocol_.watch_processes(true);
    const double dt = scene_.get_double("coupling.interval");
    const uint64_t n = runtime::coupling_steps(scene_);
    if (n == 0) scene_.fail("scene.duration", "is shorter than one coupling interval");
    if (first_step_ >= n)
      throw RunFailure(
          fmt::format("the checkpoint is of step {}, the scene's last step is {}", first_step_, n));
    start_ = steady_clock::now();
    progress_.begin(first_step_, start_);
    auto checkpoint_at = [&](uint64_t k) {
      return runtime::checkpoint_due(k, first_step_, checkpoint_every_);
    };
    auto flush_records = [&] {
      if (record_) record_->flush(steps_done_);
    };
    // A resumed run hands the fluid the correction the checkpointed audit still owed it.
    protocol_.release(first_step_, double(first_step_) * dt, dt, audit_.pending_source(),
                      checkpoint_at(first_step_));
    auto t0 = steady_clock::now();
    for (uint64_t k = first_step_; k < n; ++k) {
      const double t = double(k) * dt;
      const BalanceAudit::Interval got = protocol_.await(k, timing_, flush_records);
      const auto t1 = steady_clock::now();
      // Before the audit takes step k: the checkpoint holds the state at t_k, and every step
      // before k is recorded (the record's length is that of steps < k).
      if (checkpoint_at(k)) {
        if (record_) wait_records(0);
        write_checkpoint_file(k, t);
      }
      const auto t2 = steady_clock::now();
      const Eigen::Vector3d source = audit_.add(got);
      steps_done_ = k + 1;
      sim_time_ = double(k + 1) * dt;
      const msgs::Balance b = protocol_.publish_balance(k, t, got, audit_);
      if (audit_.interval_exceeded() || audit_.cumulative_exceeded()) {
        // The step that broke the law is recorded before the run ends on it.
        if (record_) {
          record_->add(k, b);
          wait_records(0);
        }
        check_balance(k);
      }
      // The next step goes out before step k is recorded, without waiting for its fields: the
      // nodes compute while their copies arrive and the record thread compresses and writes, so
      // the record costs wall time only when it falls RecordPacing::kLag steps behind.
      if (k + 1 < n) protocol_.release(k + 1, double(k + 1) * dt, dt, source, checkpoint_at(k + 1));
      const auto t3 = steady_clock::now();
      if (record_) {
        record_->add(k, b);
        wait_records(RecordPacing::kLag);
      }
      const auto t4 = steady_clock::now();
      timing_.wait_s += duration<double>(t1 - t0).count();
      timing_.checkpoint_s += duration<double>(t2 - t1).count();
      timing_.record_s += duration<double>(t4 - t3).count();
      progress_.step(k + 1, n, sim_time_, k + 1 == n);
      t0 = steady_clock::now();
    }
    // From the first release to the last record, what the split above shares out.
    if (record_) {
      const auto t3 = steady_clock::now();
      wait_records(0);
      record_->writer().drain();
      timing_.record_drain_s = duration<double>(steady_clock::now() - t3).count();
      timing_.record_s += timing_.record_drain_s;
    }
    timing_.loop_s = duration<double>(steady_clock::now() - start_).count();
    protocol_.finish(steps_done_, sim_time_);
    if (record_) record_->writer().drain().write_xdmf();
    write_result("ok", "");
    spdlog::info("done: {} steps, {} s simulated, max relative imbalance {:.3g}", steps_done_,
                 sim_time_, audit_.max_rel());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    // The split of the steps that did run (it would read as a negative overhead otherwise).
    if (timing_.loop_s == 0.0 && steps_done_ > first_step_)
      timing_.loop_s = duration<double>(steady_clock::now() - start_).count();
    try {
      protocol_.stop(steps_done_, sim_time_);
    } catch (const std::exception&) {
    }
    try {
      if (record_) record_->writer().drain().write_xdmf();  // the steps recorded before the failure
    } catch (const std::exception& x) {
      spdlog::error("could not write run.xdmf: {}", x.what());
    }
    write_result("error", e.what());
    return 1;
  }
}

nlohmann::json Coupler::checks() const {
  nlohmann::json metrics = nlohmann::json::object(), references = nlohmann::json::object();
  for (const auto& [role, rep] : protocol_.reports()) {
    if (rep.contains("metrics")) metrics.update(rep["metrics"]);
    if (rep.contains("references")) references.update(rep["references"]);
  }
  return run_checks(scene_, metrics, references);
}

void Coupler::write_result(const std::string& status, const std::string& error) {
  std::optional<RunSummary::Record> record;
  if (record_)
    record = RunSummary::Record{record_->writer().recorder().path(),
                                record_->writer().recorder().every(), record_->writer().busy_s()};
  const RunSummary summary{
      .scene = scene_.get_string("scene.name"),
      .scene_file = scene_.source_name(),
      .run_id = bus_.run_id(),
      .status = status,
      .error = error,
      .scheme = scheme_,
      .steps = steps_done_,
      .sim_time = sim_time_,
      .coupler_wall_s = duration<double>(steady_clock::now() - start_).count(),
      .node_wall = protocol_.node_wall(),
      .audit = audit_,
      .record = record,
      .checkpoints = {.every = checkpoint_every_,
                      .dir = checkpoint_dir_,
                      .written = checkpoints_written_,
                      .resumed_from =
                          resumed_ ? std::optional<std::string>(opt_.resume) : std::nullopt,
                      .first_step = first_step_},
      .timing = timing_,
      .wakeups = bus_.wakeups(),
      .reports = protocol_.reports(),
      .checks = checks(),
      .refused = {.foreign_writer =
                      protocol_.refused_foreign() + (record_ ? record_->refused_foreign() : 0),
                  .malformed = protocol_.refused_malformed() +
                               (record_ ? record_->refused_malformed() : 0)}};
  if (opt_.out_dir.empty()) return;
  summary.write(opt_.out_dir);
  // Started by `coflux run` whose launcher is gone (killed): no one else will write the run's
  // summary, so the coupler writes it, with the reason it stopped.
  if (const char* launcher = std::getenv("COFLUX_LAUNCHER_PID");
      launcher && std::atoi(launcher) != int(::getppid())) {
    auto j = summary.to_json();
    j["status"] = "error";
    j["out_dir"] = opt_.out_dir;
    try {
      write_file_atomically(opt_.out_dir + "/summary.json",
                            j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
    }
  }
}

}  // namespace coflux::coupler
