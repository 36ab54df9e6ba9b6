#include "coupler/coupler.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "common/scene_grid.hpp"
#include "coupler/checkpoint.hpp"
#include "msgs/validate.hpp"
#include "runtime/node_link.hpp"
#include "runtime/node_options.hpp"

namespace coflux::coupler {

using namespace std::chrono;
using msgs::NodeState;
using msgs::Role;

namespace {
const Role kNodes[] = {Role::fluid, Role::dem};

// coupling.balance_tolerance, or the scheme's own: in semi_implicit the fluid takes the drag
// implicitly on its faces and the particles at their own positions, two discretizations of one
// force that differ within an interval (docs/protocol.md, "The momentum audit"); there the check
// catches a lost side or a sign, and the hand-back balances the sum.
double balance_tolerance(const scene::Scene& s) {
  if (s.has("coupling.balance_tolerance")) return s.get_double("coupling.balance_tolerance");
  return s.get_string("coupling.scheme") == "semi_implicit" ? 0.5 : 1e-10;
}

milliseconds seconds_key(const scene::Scene& s, const char* key) {
  return milliseconds(int64_t(s.get_double(key) * 1000));
}
}  // namespace

Coupler::Coupler(msgs::Bus& bus, const scene::Scene& scene, CouplerOptions options)
    : bus_(bus),
      scene_(scene),
      opt_(std::move(options)),
      grid_hash_(grid_from_scene(scene).hash()),
      grid_cells_(uint32_t(grid_from_scene(scene).cells())),
      exchanged_(exchanged_fields(scene)),
      scene_out_(bus),
      commands_(bus),
      balance_out_(bus),
      status_in_(bus),
      scheme_(scene.get_string("coupling.scheme")),
      audit_(scheme_ != "one_way" && !opt_.audit_only, balance_tolerance(scene)) {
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
  if (!opt_.out_dir.empty() && scene.get_int("output.record_every") > 0) {
    record_ = std::make_unique<RecordWriter>(
        std::make_unique<Recorder>(opt_.out_dir, scene, grid_from_scene(scene), bus.run_id(),
                                   resumed_ ? &resumed_->state : nullptr));
    // Before the Scene goes out: the nodes wait for these readers before they announce ready.
    // Taken as they arrive: the loop that releases the steps then only picks them up (1.6 MB a
    // step of copies out of DDS in the 20,000-bead bench).
    const auto on_arrival = msgs::Taking::on_arrival;
    fluid_in_ = std::make_unique<msgs::Subscriber<msgs::FluidFields>>(bus, msgs::Channel::record,
                                                                      on_arrival);
    particles_in_ = std::make_unique<msgs::Subscriber<msgs::ParticleFields>>(
        bus, msgs::Channel::record, on_arrival);
    snapshots_in_ = std::make_unique<msgs::Subscriber<msgs::ParticleSnapshot>>(
        bus, msgs::Channel::record, on_arrival);
  }
  scene_out_.write({bus.run_id(), scene.source_name(), scene.canonical_text(), scene.hash()});
}

namespace {
// A sample of a step from `lo` (the oldest the record waits for) to `hi`: the fluid's u_f(t_k + dt)
// goes out at the end of step k, and the DEM exchanges ahead with it in the explicit and one-way
// schemes. Anything else is refused as stale or from the future.
msgs::Expected expected_for(uint64_t sample_step, uint64_t lo, uint64_t hi,
                            const std::string& run_id, uint64_t grid_hash, uint32_t cells,
                            const ExchangedFields& fields) {
  return {run_id,    sample_step < lo ? lo : sample_step > hi ? hi : sample_step,
          grid_hash, cells,
          fields,    {}};
}
}  // namespace

void Coupler::take_fields() {
  if (!record_) return;
  const uint32_t cells = grid_cells_;
  const uint64_t lo = pending_.empty() ? steps_done_ : pending_.front().step, hi = steps_done_ + 1;
  for (auto& s : fluid_in_->take()) {
    if (!s.valid) continue;
    const auto e =
        expected_for(s.data.header.step, lo, hi, bus_.run_id(), grid_hash_, cells, exchanged_);
    if (auto why = msgs::check(s.data, e); !why.empty()) {
      spdlog::warn("record: refused FluidFields: {}", why);
      continue;
    }
    fluid_by_step_[s.data.header.step] = std::move(s.data);
  }
  for (auto& s : particles_in_->take()) {
    if (!s.valid) continue;
    const auto e =
        expected_for(s.data.header.step, lo, hi, bus_.run_id(), grid_hash_, cells, exchanged_);
    if (auto why = msgs::check(s.data, e); !why.empty()) {
      spdlog::warn("record: refused ParticleFields: {}", why);
      continue;
    }
    particles_by_step_[s.data.header.step] = std::move(s.data);
  }
  for (auto& s : snapshots_in_->take()) {
    if (!s.valid) continue;
    const auto e =
        expected_for(s.data.header.step, lo, hi, bus_.run_id(), grid_hash_, 0, exchanged_);
    if (auto why = msgs::check(s.data, e, s.data.count); !why.empty()) {
      spdlog::warn("record: refused ParticleSnapshot: {}", why);
      continue;
    }
    snapshot_by_step_[s.data.header.step] = std::move(s.data);
  }
}

bool Coupler::have_fields(uint64_t k) const {
  if (!record_ || !record_->recorder().records(k)) return true;
  if (!fluid_by_step_.count(k) || !particles_by_step_.count(k)) return false;
  // The snapshot must be there too on the steps whose particles are recorded, unless the DEM side
  // publishes none (a replayed DEM whose recording had no particles, a side of one's own).
  return !record_->recorder().records_snapshot(k) || snapshot_by_step_.count(k) ||
         snapshots_in_->matched_writers() == 0;
}

void Coupler::flush_records() {
  take_fields();
  while (!pending_.empty() && have_fields(pending_.front().step)) {
    record(pending_.front().step, pending_.front().balance);
    pending_.pop_front();
  }
}

void Coupler::wait_records(size_t left) {
  flush_records();
  if (pending_.size() <= left) return;
  const auto deadline = seconds_key(scene_, "coupling.step_deadline");
  const bool ok = msgs::wait_until(bus_, deadline, [&] {
    for (auto& st : take_status()) status_backlog_.push_back(std::move(st));
    flush_records();
    return pending_.size() <= left;
  });
  if (!ok)
    throw RunFailure(fmt::format(
        "the fields of step {} for the record did not arrive within the step deadline of "
        "{} s (coupling.step_deadline)",
        pending_.front().step, deadline.count() / 1000.0));
}

void Coupler::record(uint64_t k, const msgs::Balance& b) {
  if (!record_) return;
  RecordWriter::Step s;
  s.balance = b;
  if (record_->recorder().records(k)) {
    s.fluid = std::move(fluid_by_step_.at(k));
    s.particles = std::move(particles_by_step_.at(k));
    if (auto snap = snapshot_by_step_.find(k); snap != snapshot_by_step_.end())
      s.snapshot = std::move(snap->second);
  }
  record_->push(std::move(s));
  fluid_by_step_.erase(fluid_by_step_.begin(), fluid_by_step_.upper_bound(k));
  particles_by_step_.erase(particles_by_step_.begin(), particles_by_step_.upper_bound(k));
  snapshot_by_step_.erase(snapshot_by_step_.begin(), snapshot_by_step_.upper_bound(k));
}

void Coupler::check_local_processes(steady_clock::time_point now) {
  if (now - processes_checked_ < kProcessCheck) return;
  processes_checked_ = now;
  for (const auto& [role, proc] : node_process_) {
    if (reports_.count(role) || host_.empty() || proc.first != host_) continue;
    if (runtime::local_process_state(proc.second) != runtime::ProcessState::gone) {
      gone_since_.erase(role);
      continue;
    }
    const auto since = gone_since_.emplace(role, now).first->second;
    if (now - since > kProcessGrace)
      throw RunFailure(std::string(msgs::role_name(role)) + " died: process " +
                       std::to_string(proc.second) + " is gone (killed or crashed?)");
  }
}

std::vector<msgs::NodeStatus> Coupler::take_status() {
  std::vector<msgs::NodeStatus> out;
  const auto now = steady_clock::now();
  for (auto& s : status_in_.take()) {
    if (!s.valid) {
      // The instance lost its last writer: the node's process is gone, or starved of CPU past
      // its lease; only a lapse that lasts (below) is taken as its death.
      auto it = instance_role_.find(s.instance);
      if (it != instance_role_.end() && !reports_.count(it->second))
        lapsed_since_.emplace(it->second, now);
      continue;
    }
    if (s.data.run_id != bus_.run_id()) {
      spdlog::warn("dropped a NodeStatus of foreign run '{}'", s.data.run_id);
      continue;
    }
    if (s.data.role != Role::fluid && s.data.role != Role::dem) {
      spdlog::warn("dropped a NodeStatus with unknown role {}", int(s.data.role));
      continue;
    }
    instance_role_[s.instance] = s.data.role;
    node_process_[s.data.role] = {s.data.host, s.data.pid};
    lapsed_since_.erase(s.data.role);  // it wrote: whatever lapsed is back
    // ...unless its writer lapsed while this sample was still unread (a coupler busy for longer
    // than the lease): then the sample carries the lapse, and no invalid sample follows.
    if (!s.instance_alive && !reports_.count(s.data.role)) lapsed_since_.emplace(s.data.role, now);
    if (s.data.state == NodeState::error)
      throw RunFailure(std::string(msgs::role_name(s.data.role)) + " failed: " + s.data.message);
    out.push_back(std::move(s.data));
  }
  if (watch_processes_) check_local_processes(now);
  if (!lapsed_since_.empty()) {
    // Every node's writer alive again: the lapse was a stall, not a death. Asked only once every
    // lapse is kLapseSettle old: Cyclone marks the lapsed instance (the invalid sample) before it
    // lowers the reader's count of alive writers, so a count read at once can still hold the
    // lapsed writer (seen: a SIGSTOPped DEM taken for a stall, never named, 1 run in ~20 under
    // load).
    const bool settled = std::all_of(lapsed_since_.begin(), lapsed_since_.end(),
                                     [&](const auto& l) { return now - l.second >= kLapseSettle; });
    if (settled && status_in_.alive_writers() >= instance_role_.size()) lapsed_since_.clear();
    for (const auto& [role, since] : lapsed_since_) {
      if (now - since <= kNodeGrace || reports_.count(role)) continue;
      const char* who = msgs::role_name(role);
      const auto proc = node_process_.find(role);
      if (proc != node_process_.end() && !host_.empty() && proc->second.first == host_) {
        // On this host the kernel knows better than the lease: a starved node runs on (a stuck
        // one meets the step deadline), a stopped or dead one is named now.
        const int pid = proc->second.second;
        switch (runtime::local_process_state(pid)) {
          case runtime::ProcessState::running:
            continue;
          case runtime::ProcessState::stopped:
            throw RunFailure(std::string(who) + " is stopped (process " + std::to_string(pid) +
                             " in state T, by SIGSTOP or a debugger) and its DDS liveliness "
                             "lapsed");
          case runtime::ProcessState::gone:
            throw RunFailure(std::string(who) + " died: process " + std::to_string(pid) +
                             " is gone and its DDS liveliness lapsed (killed or crashed?)");
        }
      }
      throw RunFailure(std::string(who) +
                       " died: its DDS liveliness lapsed and did not come back (process killed "
                       "or crashed?)");
    }
  }
  if (runtime::interrupted()) throw RunFailure("interrupted by the user");
  return out;
}

void Coupler::refuse(const std::string& why) {
  // The other node may still be starting: give it a moment to match the command topic and
  // hear the stop too (the topic keeps no history for late readers), rather than leave it
  // waiting for a handshake that will not come.
  stop_nodes(first_step_);
  msgs::wait_until(bus_, seconds(2), [&] { return commands_.matched_readers() >= 2; });
  stop_nodes(first_step_);
  commands_.wait_for_acks(seconds(1));
  throw RunFailure(why);
}

void Coupler::handshake() {
  std::set<Role> ready;
  const auto timeout = seconds_key(scene_, "coupling.ready_timeout");
  // Greetings until both nodes are ready (msgs::Command::hello says why), every 20 ms.
  msgs::StepCommand hello;
  hello.header = {bus_.run_id(), first_step_,
                  double(first_step_) * scene_.get_double("coupling.interval"), grid_hash_,
                  scene_.hash()};
  hello.dt = scene_.get_double("coupling.interval");
  hello.command = msgs::Command::hello;
  auto greeted_at = steady_clock::now() - seconds(1);
  const bool ok = msgs::wait_until(bus_, timeout, [&] {
    if (commands_.matched_readers() >= 1 && steady_clock::now() - greeted_at > milliseconds(20)) {
      commands_.write(hello);
      greeted_at = steady_clock::now();
    }
    for (const auto& st : take_status()) {
      if (st.state != NodeState::ready) continue;
      const char* who = msgs::role_name(st.role);
      if (st.protocol_version != msgs::kProtocolVersion)
        refuse(fmt::format("refusing to start: {} speaks protocol {}, the coupler {}", who,
                           st.protocol_version, msgs::kProtocolVersion));
      if (st.scene_hash != scene_.hash())
        refuse(
            fmt::format("refusing to start: {} runs scene {:016x} but the coupler has {:016x} (the "
                        "nodes were given "
                        "different scene files or --set overrides)",
                        who, st.scene_hash, scene_.hash()));
      if (st.grid_hash != grid_hash_)
        refuse(fmt::format("refusing to start: {} has grid {:016x} but the coupler has {:016x}",
                           who, st.grid_hash, grid_hash_));
      if (st.step != first_step_)
        refuse(fmt::format(
            "refusing to start: {} would start at step {} but the coupler at step {} (resumed "
            "from different checkpoints, or one process without --resume?)",
            who, st.step, first_step_));
      ready.insert(st.role);
    }
    return ready.size() == 2 && commands_.matched_readers() >= 2;
  });
  if (!ok) {
    std::string missing;
    for (Role r : kNodes)
      if (!ready.count(r))
        missing += std::string(missing.empty() ? "" : " and ") + msgs::role_name(r);
    throw RunFailure("no ready " + (missing.empty() ? std::string("command readers") : missing) +
                     " within " + std::to_string(timeout.count() / 1000.0) +
                     " s (started? same run id and DDS configuration?)");
  }
  spdlog::info("fluid_node and dem_node ready; grid {:016x}, scene {:016x}", grid_hash_,
               scene_.hash());
}

void Coupler::release(uint64_t k, double t, double dt, const Eigen::Vector3d& source,
                      bool checkpoint) {
  msgs::StepCommand cmd;
  cmd.header = {bus_.run_id(), k, t, grid_hash_, scene_.hash()};
  cmd.dt = dt;
  cmd.command = checkpoint ? msgs::Command::checkpoint : msgs::Command::advance;
  cmd.momentum_source = {source.x(), source.y(), source.z()};
  commands_.write(cmd);
}

BalanceAudit::Interval Coupler::await(uint64_t k) {
  BalanceAudit::Interval got;
  auto v3 = [](const msgs::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); };
  std::set<Role> stepped;
  std::map<Role, double> step_solver_s, step_exchange_s;
  const auto deadline = seconds_key(scene_, "coupling.step_deadline");
  const bool ok = msgs::wait_until(bus_, deadline, [&] {
    std::vector<msgs::NodeStatus> statuses = std::move(status_backlog_);
    status_backlog_.clear();
    for (auto& st : take_status()) statuses.push_back(std::move(st));
    for (const auto& st : statuses) {
      if (st.state != NodeState::stepped || st.step != k) continue;
      if (st.role == Role::dem) {
        got.particles = v3(st.impulse);
        got.deferred = v3(st.impulse_deferred);
      } else {
        got.fluid = v3(st.impulse);
        got.boundary = v3(st.impulse_boundary);
        got.source = v3(st.source_applied);
      }
      stepped.insert(st.role);
      step_solver_s[st.role] = st.solver_s - timing_.solver_s[st.role];
      timing_.solver_s[st.role] = st.solver_s;
      step_exchange_s[st.role] = st.exchange_solver_s - timing_.exchange_solver_s[st.role];
      timing_.exchange_solver_s[st.role] = st.exchange_solver_s;
    }
    flush_records();
    return stepped.size() == 2;
  });
  if (!ok) {
    for (Role r : kNodes)
      if (!stepped.count(r))
        throw RunFailure(
            fmt::format("{} did not finish step {} within the step deadline of {} s "
                        "(coupling.step_deadline): stuck?",
                        msgs::role_name(r), k, deadline.count() / 1000.0));
  }
  const double f = step_solver_s[Role::fluid], d = step_solver_s[Role::dem];
  const double x = step_exchange_s[Role::dem];  // the fluid's step starts once this is done
  timing_.solver_critical_s += scheme_ == "semi_implicit" ? f + d : std::max(x + f, d);
  return got;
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
      audit_, record_ ? &record_->drain() : nullptr);
  ++checkpoints_written_;
  spdlog::info("checkpoint of step {} in {}", k, dir);
}

void Coupler::stop_nodes(uint64_t k) {
  msgs::StepCommand cmd;
  cmd.header = {bus_.run_id(), k, sim_time_, grid_hash_, scene_.hash()};
  cmd.dt = scene_.get_double("coupling.interval");
  cmd.command = msgs::Command::stop;
  commands_.write(cmd);
}

void Coupler::finish() {
  watch_processes_ = false;  // the nodes now exit, after their last status
  stop_nodes(steps_done_);
  msgs::wait_until(bus_, seconds(10), [&] {
    for (const auto& st : take_status())
      if (st.state == NodeState::done) {
        try {
          reports_[st.role] = nlohmann::json::parse(st.report);
        } catch (const std::exception& e) {
          reports_[st.role] = {{"error", std::string("unreadable report: ") + e.what()}};
        }
        node_wall_[st.role] = st.wall_s;
      }
    return reports_.size() == 2;
  });
  if (reports_.size() != 2) throw RunFailure("a node did not report after the last step");
}

void Coupler::progress(uint64_t k, uint64_t n, double t, bool last) {
  const auto now = steady_clock::now();
  if (!last && now - last_progress_ < milliseconds(500)) return;
  last_progress_ = now;
  const double wall = duration<double>(now - start_).count();
  // From the steps this process has run: a resumed run's earlier steps took none of its wall.
  const uint64_t done = k > first_step_ ? k - first_step_ : 0;
  const double eta = done > 0 ? wall / double(done) * double(n - k) : 0.0;
  if (opt_.progress) {
    std::printf("progress step %llu/%llu t=%.6g s wall=%.1f s eta=%.1f s\n", (unsigned long long)k,
                (unsigned long long)n, t, wall, eta);
    std::fflush(stdout);
  } else {
    spdlog::info("step {}/{}  t = {:.4g} s  ETA {:.1f} s", k, n, t, eta);
  }
}

int Coupler::run() {
  try {
    handshake();
    watch_processes_ = true;
    const double dt = scene_.get_double("coupling.interval");
    const uint64_t n = runtime::coupling_steps(scene_);
    if (n == 0) scene_.fail("scene.duration", "is shorter than one coupling interval");
    if (first_step_ >= n)
      throw RunFailure(
          fmt::format("the checkpoint is of step {}, the scene's last step is {}", first_step_, n));
    start_ = steady_clock::now();
    auto checkpoint_at = [&](uint64_t k) {
      return runtime::checkpoint_due(k, first_step_, checkpoint_every_);
    };
    // A resumed run hands the fluid the correction the checkpointed audit still owed it.
    release(first_step_, double(first_step_) * dt, dt, audit_.pending_source(),
            checkpoint_at(first_step_));
    auto t0 = steady_clock::now();
    for (uint64_t k = first_step_; k < n; ++k) {
      const double t = double(k) * dt;
      const BalanceAudit::Interval got = await(k);
      const auto t1 = steady_clock::now();
      // Before the audit takes step k: the checkpoint holds the state at t_k, and every step
      // before k is recorded (the record's length is that of steps < k).
      if (checkpoint_at(k)) {
        wait_records(0);
        write_checkpoint_file(k, t);
      }
      const auto t2 = steady_clock::now();
      const Eigen::Vector3d source = audit_.add(got);
      steps_done_ = k + 1;
      sim_time_ = double(k + 1) * dt;

      msgs::Balance b;
      b.header = {bus_.run_id(), k, t, grid_hash_, scene_.hash()};
      auto w3 = [](const Eigen::Vector3d& v) { return msgs::Vec3{v.x(), v.y(), v.z()}; };
      b.impulse_particles = w3(got.particles);
      b.impulse_fluid = w3(got.fluid);
      b.impulse_boundary = w3(got.boundary);
      b.source_applied = w3(got.source);
      b.impulse_deferred = w3(got.deferred);
      b.tolerance = audit_.tolerance();
      b.rel_imbalance = audit_.last_rel();
      b.cum_impulse_particles = {audit_.cum_particles().x(), audit_.cum_particles().y(),
                                 audit_.cum_particles().z()};
      b.cum_impulse_fluid = {audit_.cum_fluid().x(), audit_.cum_fluid().y(),
                             audit_.cum_fluid().z()};
      b.cum_rel_imbalance = audit_.cumulative_rel();
      balance_out_.write(b);
      if (audit_.interval_exceeded() || audit_.cumulative_exceeded()) {
        // The step that broke the law is recorded before the run ends on it.
        if (record_) {
          pending_.push_back({k, b});
          wait_records(0);
        }
        check_balance(k);
      }
      // The next step goes out before step k is recorded, without waiting for its fields: the
      // nodes compute while their copies arrive and the record thread compresses and writes, so
      // the record costs wall time only when it falls kRecordLag steps behind.
      if (k + 1 < n) release(k + 1, double(k + 1) * dt, dt, source, checkpoint_at(k + 1));
      const auto t3 = steady_clock::now();
      if (record_) {
        pending_.push_back({k, b});
        wait_records(kRecordLag);
      }
      const auto t4 = steady_clock::now();
      timing_.wait_s += std::chrono::duration<double>(t1 - t0).count();
      timing_.checkpoint_s += std::chrono::duration<double>(t2 - t1).count();
      timing_.record_s += std::chrono::duration<double>(t4 - t3).count();
      progress(k + 1, n, sim_time_, k + 1 == n);
      t0 = steady_clock::now();
    }
    // From the first release to the last record, what the split above shares out.
    if (record_) {
      const auto t3 = steady_clock::now();
      wait_records(0);
      record_->drain();
      timing_.record_drain_s = std::chrono::duration<double>(steady_clock::now() - t3).count();
      timing_.record_s += timing_.record_drain_s;
    }
    timing_.loop_s = std::chrono::duration<double>(steady_clock::now() - start_).count();
    finish();
    if (record_) record_->drain().write_xdmf();
    write_result("ok", "");
    spdlog::info("done: {} steps, {} s simulated, max relative imbalance {:.3g}", steps_done_,
                 sim_time_, audit_.max_rel());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    // The split of the steps that did run (it would read as a negative overhead otherwise).
    if (timing_.loop_s == 0.0 && steps_done_ > first_step_)
      timing_.loop_s = std::chrono::duration<double>(steady_clock::now() - start_).count();
    try {
      stop_nodes(steps_done_);
    } catch (const std::exception&) {
    }
    try {
      if (record_) record_->drain().write_xdmf();  // the steps recorded before the failure
    } catch (const std::exception& x) {
      spdlog::error("could not write run.xdmf: {}", x.what());
    }
    write_result("error", e.what());
    return 1;
  }
}

void Coupler::write_result(const std::string& status, const std::string& error) {
  nlohmann::json j;
  j["scene"] = scene_.get_string("scene.name");
  j["scene_file"] = scene_.source_name();
  j["run_id"] = bus_.run_id();
  j["status"] = status;
  j["error"] = error;
  j["steps"] = steps_done_;
  j["sim_time"] = sim_time_;
  j["wall_s"] = {{"coupler", duration<double>(steady_clock::now() - start_).count()}};
  for (Role r : kNodes)
    if (node_wall_.count(r)) j["wall_s"][r == Role::fluid ? "fluid" : "dem"] = node_wall_[r];
  j["scheme"] = scheme_;
  // one_way: the fluid receives nothing, so the relative imbalance is 1 by definition whenever the
  // particles felt the fluid; `enforced` false says the coupler did not hand it back.
  j["balance"] = {
      {"max_rel_imbalance", audit_.max_rel()},
      {"cumulative_rel_imbalance", audit_.cumulative_rel()},
      {"enforced", audit_.enforcing()},
      {"tolerance", audit_.tolerance()},
      {"deferred_at_end", {audit_.deferred().x(), audit_.deferred().y(), audit_.deferred().z()}},
      {"cum_impulse_particles",
       {audit_.cum_particles().x(), audit_.cum_particles().y(), audit_.cum_particles().z()}},
      {"cum_impulse_fluid",
       {audit_.cum_fluid().x(), audit_.cum_fluid().y(), audit_.cum_fluid().z()}}};
  if (record_)
    j["record"] = {{"file", record_->recorder().path()},
                   {"every", record_->recorder().every()},
                   {"thread_busy_s", record_->busy_s()}};
  j["checkpoints"] = {{"every", checkpoint_every_},
                      {"dir", checkpoint_dir_},
                      {"written", checkpoints_written_},
                      {"resumed_from", resumed_ ? nlohmann::json(opt_.resume) : nlohmann::json()},
                      {"first_step", first_step_}};
  // The coupled loop's wall time split; "overhead" is what the solvers' critical path does not
  // explain: the exchange over DDS, waiting, recording and checkpoints.
  const double overhead = timing_.loop_s - timing_.solver_critical_s;
  j["timing"] = {{"loop_s", timing_.loop_s},
                 {"wait_s", timing_.wait_s},
                 {"record_s", timing_.record_s},
                 {"record_drain_s", timing_.record_drain_s},
                 {"checkpoint_s", timing_.checkpoint_s},
                 {"solver_critical_s", timing_.solver_critical_s},
                 {"overhead_s", overhead},
                 {"overhead_share", timing_.loop_s > 0 ? overhead / timing_.loop_s : 0.0},
                 {"wakeups", bus_.wakeups()}};
  nlohmann::json metrics = nlohmann::json::object(), effects = nlohmann::json::object();
  for (auto& [role, rep] : reports_) {
    const std::string side = role == Role::fluid ? "fluid" : "dem";
    if (rep.contains("metrics")) metrics.update(rep["metrics"]);
    effects[side] = rep.value("effects", nlohmann::json::object());
    j["counters"][side] = rep.value("counters", nlohmann::json::object());
    j["solver_s"][side] = rep.value("solver_s", 0.0);
    if (rep.contains("timing")) j["timing"][side] = rep["timing"];
  }
  j["metrics"] = metrics;
  j["effects"] = effects;
  if (opt_.out_dir.empty()) return;
  std::ofstream f(opt_.out_dir + "/coupler.json");
  f << j.dump(2) << "\n";
  if (!f) spdlog::error("could not write {}/coupler.json", opt_.out_dir);
}

}  // namespace coflux::coupler
