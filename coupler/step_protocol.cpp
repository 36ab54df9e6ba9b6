// The coupler's side of the step protocol: handshake, step commands, node statuses, Balance
// (step_protocol.hpp).
#include "coupler/step_protocol.hpp"

#include <spdlog/spdlog.h>

#include <set>

#include "coupler/run_failure.hpp"
#include "runtime/node_link.hpp"

namespace coflux::coupler {

using namespace std::chrono;
using msgs::NodeState;
using msgs::Role;

namespace {
const Role kNodes[] = {Role::fluid, Role::dem};
}  // namespace

milliseconds seconds_setting(const scene::Scene& s, const char* key) {
  return milliseconds(int64_t(s.get_double(key) * 1000));
}

StepProtocol::StepProtocol(msgs::Bus& bus, const scene::Scene& scene, uint64_t grid_hash)
    : bus_(bus),
      scene_(scene),
      grid_hash_(grid_hash),
      scene_out_(bus),
      commands_(bus),
      balance_out_(bus),
      status_in_(bus) {}

void StepProtocol::announce_scene() {
  scene_out_.write({bus_.run_id(), scene_.source_name(), scene_.canonical_text(), scene_.hash()});
}

std::vector<msgs::NodeStatus> StepProtocol::take_status() {
  std::vector<msgs::NodeStatus> out;
  const auto now = steady_clock::now();
  auto samples = status_in_.take();
  runtime::warn_refused_writers(status_in_, "NodeStatus", refused_seen_);
  for (auto& s : samples) {
    if (!s.valid) {
      liveness_.lost_writer(s.instance, now);
      continue;
    }
    if (s.data.run_id != bus_.run_id()) {
      spdlog::warn("dropped a NodeStatus of foreign run '{}'", s.data.run_id);
      ++refused_malformed_;
      continue;
    }
    if (s.data.role != Role::fluid && s.data.role != Role::dem) {
      spdlog::warn("dropped a NodeStatus with unknown role {}", int(s.data.role));
      ++refused_malformed_;
      continue;
    }
    last_writer_[s.data.role] = s.writer;
    liveness_.wrote(s.instance, s.data, s.instance_alive, now);
    if (s.data.state == NodeState::error)
      throw RunFailure(std::string(msgs::role_name(s.data.role)) + " failed: " + s.data.message);
    out.push_back(std::move(s.data));
  }
  liveness_.check(now, status_in_);
  if (runtime::interrupted()) throw RunFailure(runtime::interrupt_reason());
  return out;
}

void StepProtocol::hold_statuses() {
  for (auto& st : take_status()) status_backlog_.push_back(std::move(st));
}

void StepProtocol::refuse(const std::string& why, uint64_t first_step, double t) {
  // The other node may still be starting: give it a moment to match the command topic and
  // hear the stop too (the topic keeps no history for late readers), rather than leave it
  // waiting for a handshake that will not come.
  stop(first_step, t);
  msgs::wait_until(bus_, seconds(2), [&] { return commands_.matched_readers() >= 2; });
  stop(first_step, t);
  commands_.wait_for_acks(seconds(1));
  throw RunFailure(why);
}

void StepProtocol::handshake(uint64_t first_step, double t) {
  std::set<Role> ready;
  const auto timeout = seconds_setting(scene_, "coupling.ready_timeout");
  // Greetings every kGreetEvery until both nodes are ready (msgs::Command::hello says why).
  constexpr auto kGreetEvery = milliseconds(20);
  msgs::StepCommand hello;
  hello.header = {bus_.run_id(), first_step,
                  double(first_step) * scene_.get_double("coupling.interval"), grid_hash_,
                  scene_.hash()};
  hello.dt = scene_.get_double("coupling.interval");
  hello.command = msgs::Command::hello;
  auto greeted_at = steady_clock::now() - seconds(1);
  const bool ok = msgs::wait_until(bus_, timeout, [&] {
    if (commands_.matched_readers() >= 1 && steady_clock::now() - greeted_at > kGreetEvery) {
      commands_.write(hello);
      greeted_at = steady_clock::now();
    }
    for (const auto& st : take_status()) {
      if (st.state != NodeState::ready) continue;
      const char* who = msgs::role_name(st.role);
      if (st.protocol_version != msgs::kProtocolVersion)
        refuse(fmt::format("refusing to start: {} speaks protocol {}, the coupler {}", who,
                           st.protocol_version, msgs::kProtocolVersion),
               first_step, t);
      if (st.scene_hash != scene_.hash())
        refuse(
            fmt::format("refusing to start: {} runs scene {:016x} but the coupler has {:016x} (the "
                        "nodes were given "
                        "different scene files or --set overrides)",
                        who, st.scene_hash, scene_.hash()),
            first_step, t);
      if (st.grid_hash != grid_hash_)
        refuse(fmt::format("refusing to start: {} has grid {:016x} but the coupler has {:016x}",
                           who, st.grid_hash, grid_hash_),
               first_step, t);
      if (st.step != first_step)
        refuse(
            fmt::format("refusing to start: {} would start at step {} but the coupler at step {} "
                        "(resumed from different checkpoints, or one process without --resume?)",
                        who, st.step, first_step),
            first_step, t);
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
  // From now on the statuses come from these two participants alone (docs/protocol.md "Who may
  // write"). Any third one writing NodeStatus now is another process in the run's partition: the
  // coupler cannot tell which is the node, and does not start.
  for (Role r : kNodes)
    if (auto id = status_in_.participant_of(last_writer_[r])) participants_[r] = *id;
  const auto writers = status_in_.writer_participants();
  if (participants_.size() != 2 || writers.size() != 2 ||
      participants_[Role::fluid] == participants_[Role::dem]) {
    std::string list;
    for (const auto& id : writers) list += (list.empty() ? "" : ", ") + id.str();
    refuse(fmt::format("refusing to start: {} participants write NodeStatus in this run's "
                       "partition ({}), where the run has its two nodes: another process has "
                       "joined the run's bus (without DDS Security any process on the host can)",
                       writers.size(), list),
           first_step, t);
  }
  status_in_.accept_only({participants_[Role::fluid], participants_[Role::dem]});
  spdlog::info("fluid_node and dem_node ready; grid {:016x}, scene {:016x}", grid_hash_,
               scene_.hash());
}

void StepProtocol::release(uint64_t k, double t, double dt, const Eigen::Vector3d& source,
                           bool checkpoint) {
  msgs::StepCommand cmd;
  cmd.header = {bus_.run_id(), k, t, grid_hash_, scene_.hash()};
  cmd.dt = dt;
  cmd.command = checkpoint ? msgs::Command::checkpoint : msgs::Command::advance;
  cmd.momentum_source = {source.x(), source.y(), source.z()};
  commands_.write(cmd);
}

BalanceAudit::Interval StepProtocol::await(uint64_t k, LoopTiming& timing,
                                           const std::function<void()>& between) {
  BalanceAudit::Interval got;
  auto v3 = [](const msgs::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); };
  std::set<Role> stepped;
  timing.begin_step();
  const auto deadline = seconds_setting(scene_, "coupling.step_deadline");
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
      timing.node_stepped(st.role, st.solver_s, st.exchange_solver_s);
    }
    between();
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
  timing.end_step();
  return got;
}

msgs::Balance StepProtocol::publish_balance(uint64_t k, double t, const BalanceAudit::Interval& got,
                                            const BalanceAudit& audit) {
  msgs::Balance b;
  b.header = {bus_.run_id(), k, t, grid_hash_, scene_.hash()};
  auto w3 = [](const Eigen::Vector3d& v) { return msgs::Vec3{v.x(), v.y(), v.z()}; };
  b.impulse_particles = w3(got.particles);
  b.impulse_fluid = w3(got.fluid);
  b.impulse_boundary = w3(got.boundary);
  b.source_applied = w3(got.source);
  b.impulse_deferred = w3(got.deferred);
  b.tolerance = audit.tolerance();
  b.rel_imbalance = audit.last_rel();
  b.cum_impulse_particles = {audit.cum_particles().x(), audit.cum_particles().y(),
                             audit.cum_particles().z()};
  b.cum_impulse_fluid = {audit.cum_fluid().x(), audit.cum_fluid().y(), audit.cum_fluid().z()};
  b.cum_rel_imbalance = audit.cumulative_rel();
  balance_out_.write(b);
  return b;
}

void StepProtocol::stop(uint64_t k, double t) {
  msgs::StepCommand cmd;
  cmd.header = {bus_.run_id(), k, t, grid_hash_, scene_.hash()};
  cmd.dt = scene_.get_double("coupling.interval");
  cmd.command = msgs::Command::stop;
  commands_.write(cmd);
}

void StepProtocol::finish(uint64_t k, double t) {
  liveness_.watch_processes(false);  // the nodes now exit, after their last status
  stop(k, t);
  msgs::wait_until(bus_, seconds(10), [&] {
    for (const auto& st : take_status())
      if (st.state == NodeState::done) {
        try {
          reports_[st.role] = nlohmann::json::parse(st.report);
        } catch (const std::exception& e) {
          reports_[st.role] = {{"error", std::string("unreadable report: ") + e.what()}};
        }
        liveness_.node_finished(st.role);
        node_wall_[st.role] = st.wall_s;
      }
    return reports_.size() == 2;
  });
  if (reports_.size() != 2) throw RunFailure("a node did not report after the last step");
}

}  // namespace coflux::coupler
