#include "runtime/node_link.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>

#include "msgs/validate.hpp"
#include "runtime/local_process.hpp"

namespace coflux::runtime {

namespace {
volatile std::sig_atomic_t g_interrupted = 0, g_signal = 0;
void on_signal(int sig) {
  g_interrupted = 1;
  g_signal = sig;
}
pid_t g_parent = 0;  // the parent when the handlers were installed
}  // namespace

void install_interrupt_handlers() {
  g_parent = ::getppid();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGHUP, on_signal);
  // A launcher that is gone leaves the pipe of the coupler's progress lines without a reader: the
  // write fails (EPIPE) instead of killing the process before it has stopped the run.
  std::signal(SIGPIPE, SIG_IGN);
}
bool interrupted() { return g_interrupted != 0; }

std::string interrupt_reason() {
  // A parent that is gone has made this process init's (or a subreaper's) child: the launcher was
  // killed, and its death signal (SIGTERM) is what interrupted.
  if (g_parent > 1 && ::getppid() != g_parent)
    return "the launcher that started the run (pid " + std::to_string(g_parent) +
           ") is gone (killed?): the run stops with it";
  if (g_signal == SIGHUP) return "hung up (SIGHUP: the terminal closed?)";
  return "interrupted by the user";
}

NodeLink::NodeLink(Bus& bus, Role role, uint64_t grid_hash, uint64_t scene_hash)
    : bus_(bus),
      role_(role),
      grid_hash_(grid_hash),
      scene_hash_(scene_hash),
      status_(bus, Channel::exchange),
      commands_(bus) {}

double NodeLink::wall_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void NodeLink::announce(NodeState state, uint64_t step, const AppliedImpulse& impulse,
                        const std::string& message, const std::string& report) {
  NodeStatus s;
  s.run_id = bus_.run_id();
  s.role = role_;
  s.state = state;
  s.step = step;
  s.grid_hash = grid_hash_;
  s.scene_hash = scene_hash_;
  s.impulse = impulse.on_equations;
  s.impulse_boundary = impulse.boundary;
  s.source_applied = impulse.source;
  s.impulse_deferred = impulse.deferred;
  s.wall_s = wall_s();
  s.solver_s = solver_s_;
  s.exchange_solver_s = exchange_solver_s_;
  s.message = message;
  s.report = report;
  s.host = host_;
  s.pid = int32_t(::getpid());
  status_.post_swapping(s);
  if (state != NodeState::stepped) status_.flush();
}

void NodeLink::handshake(std::chrono::milliseconds timeout, const std::function<bool()>& ready,
                         uint64_t first_step) {
  // A coupler that refuses the run (its peer's scene differs, say) stops it before this node is
  // ready, and may be gone by then: its stop, or its disappearance, ends the wait.
  bool matched = false;
  const Expected e{bus_.run_id(), first_step, grid_hash_, 0, {}, {}};
  const bool ok = wait_until(bus_, timeout, [&] {
    if (interrupted()) throw LinkError("interrupted before the run started");
    for (auto& s : take_commands()) {
      if (auto why = check(s.data, e); !why.empty()) {
        spdlog::warn("dropped a StepCommand: {}", why);
        continue;
      }
      if (s.data.command == Command::stop)
        throw LinkError("the coupler stopped the run before it started (see its log)");
      pending_.push_back(std::move(s.data));
    }
    if (commands_.matched_writers() >= 1) {
      matched = true;
      coupler_lapsed_since_.reset();
    } else if (matched) {
      const auto now = std::chrono::steady_clock::now();
      if (!coupler_lapsed_since_) coupler_lapsed_since_ = now;
      if (now - *coupler_lapsed_since_ > kCouplerGrace)
        throw LinkError("the coupler left before the run started (see its log)");
    }
    return status_.matched_readers() >= 1 && commands_.matched_writers() >= 1 && greeted_ &&
           ready();
  });
  coupler_lapsed_since_.reset();
  if (!ok)
    throw LinkError("no coupler or peer found within " + std::to_string(timeout.count() / 1000.0) +
                    " s (is the coupler running with the same run id and DDS configuration?)");
  coupler_seen_ = true;
  // Commands come from the coupler's participant alone from now on.
  accept_only_the_one_writer(commands_, "StepCommand", "coupler");
  announce(NodeState::ready, first_step);
}

std::vector<Sample<StepCommand>> NodeLink::take_commands() {
  auto samples = commands_.take();
  warn_refused_writers(commands_, "StepCommand", refused_seen_);
  std::erase_if(samples, [&](const Sample<StepCommand>& s) {
    if (!s.valid) return true;
    if (s.data.command != Command::hello) return false;
    // The coupler's commands reach this node from now on without delay; greetings still in
    // flight after the handshake are dropped here too.
    if (s.data.header.run_id == bus_.run_id()) greeted_ = true;
    return true;
  });
  return samples;
}

int NodeLink::coupler_pid_from_env() {
  const char* v = std::getenv("COFLUX_COUPLER_PID");
  return v ? std::atoi(v) : 0;
}

void NodeLink::check_coupler() {
  if (interrupted()) throw LinkError("interrupted");
  if (!coupler_seen_) return;
  // A coupler starved of CPU for longer than the lease (a loaded 2-core machine) lapses and then
  // comes back; only a lapse that lasts is taken as its death. The coupler itself watches the
  // nodes without such grace, so a dead node is still noticed within the lease.
  if (commands_.alive_writers() > 0) {
    coupler_lapsed_since_.reset();
    coupler_lapse_reported_ = false;
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (!coupler_lapsed_since_) coupler_lapsed_since_ = now;
  if (now - *coupler_lapsed_since_ <= kCouplerGrace) return;
  // Started by `coflux run` beside the coupler: the kernel knows whether it is dead or only
  // starved (a niced run beside full-priority work can sit off the CPU for seconds).
  if (coupler_pid_ > 0) {
    if (local_process_state(coupler_pid_) != ProcessState::gone) {
      if (!coupler_lapse_reported_)
        spdlog::warn(
            "the coupler's liveliness lapsed over {} s ago but its process {} is alive "
            "(off the CPU?): waiting for it",
            kCouplerGrace.count() / 1000.0, coupler_pid_);
      coupler_lapse_reported_ = true;
      return;
    }
    throw LinkError("the coupler (pid " + std::to_string(coupler_pid_) +
                    ") is gone: its liveliness lapsed and the process has exited");
  }
  throw LinkError("the coupler is gone (its liveliness lapsed and did not come back)");
}

StepCommand NodeLink::next_command(uint64_t expected, std::chrono::milliseconds timeout) {
  std::optional<StepCommand> found;
  const Expected e{bus_.run_id(), expected, grid_hash_, 0, {}, {}};
  auto take = [&] {
    for (auto& s : take_commands()) {
      // A stop of this run ends it whatever step it names: a coupler interrupted while this node
      // was already a step further names the steps it saw done.
      Expected for_this = e;
      if (s.data.command == Command::stop) for_this.step = s.data.header.step;
      if (auto why = check(s.data, for_this); !why.empty()) {
        spdlog::warn("dropped a StepCommand: {}", why);
        ++malformed_commands_;
        continue;
      }
      pending_.push_back(std::move(s.data));
    }
    for (auto it = pending_.begin(); it != pending_.end(); ++it)
      if (it->header.step == expected || it->command == Command::stop) {
        found = std::move(*it);
        pending_.erase(it);
        return true;
      }
    return false;
  };
  if (!take()) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!take()) {
      check_coupler();
      if (std::chrono::steady_clock::now() > end)
        throw LinkError("no command for step " + std::to_string(expected) + " within " +
                        std::to_string(timeout.count() / 1000.0) + " s");
      bus_.wait(std::chrono::milliseconds(100));
    }
  }
  return *found;
}

void NodeLink::wait(const std::function<bool()>& done, std::chrono::milliseconds timeout,
                    const std::string& what) {
  wait_for(done, timeout, what, true);
}

bool NodeLink::wait_unless_stopped(const std::function<bool()>& done,
                                   std::chrono::milliseconds timeout, const std::string& what) {
  return wait_for(done, timeout, what, false);
}

bool NodeLink::wait_for(const std::function<bool()>& done, std::chrono::milliseconds timeout,
                        const std::string& what, bool stop_fails) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    check_coupler();
    // A stop while waiting means the coupler has given up on this step (another node failed), or,
    // for work done ahead, that the run is over.
    bool stopped = false;
    for (auto& s : take_commands())
      if (s.data.header.run_id == bus_.run_id()) {
        if (s.data.command == Command::stop && stop_fails)
          throw LinkError("the coupler stopped the run while this node waited for " + what);
        stopped = stopped || s.data.command == Command::stop;
        pending_.push_back(std::move(s.data));
      }
    if (stopped) return false;
    if (std::chrono::steady_clock::now() > end)
      throw LinkError("no " + what + " within " + std::to_string(timeout.count() / 1000.0) + " s");
    bus_.wait(std::chrono::milliseconds(100));
  }
  return true;
}

}  // namespace coflux::runtime
