#pragma once
// What every solver node shares in the step protocol (docs/protocol.md "One coupling step"), in the
// manner of preCICE's small participant interface: announce a state, wait for the coupler's next
// command, and wait for a peer's sample while watching that the coupler is still alive and that
// the user has not pressed Ctrl-C. A node that loses the coupler stops with an error instead of
// waiting forever.
#include <spdlog/spdlog.h>

#include <chrono>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "msgs/bus.hpp"
#include "msgs/messages.hpp"
#include "msgs/threaded_publisher.hpp"
#include "msgs/validate.hpp"
#include "runtime/local_process.hpp"

namespace coflux::runtime {

using namespace coflux::msgs;  // the runtime speaks the wire's types

class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// SIGINT/SIGTERM set a flag that every wait checks.
void install_interrupt_handlers();
bool interrupted();
// Why: "interrupted by the user" (SIGINT, SIGTERM), a hang-up, or the launcher's death.
std::string interrupt_reason();

class NodeLink {
 public:
  NodeLink(Bus& bus, Role role, uint64_t grid_hash, uint64_t scene_hash);

  Bus& bus() { return bus_; }
  void announce(NodeState state, uint64_t step, const AppliedImpulse& impulse = {},
                const std::string& message = {}, const std::string& report = {});

  // Until the coupler and `ready()` (the node's own endpoint checks) are matched, then announces
  // ready with the step it will run first (not 0 when resumed from a checkpoint, so the coupler
  // can refuse nodes restored from different checkpoints). Throws LinkError after `timeout`.
  void handshake(std::chrono::milliseconds timeout, const std::function<bool()>& ready,
                 uint64_t first_step = 0);

  // The coupler's command for step `expected` (stale or foreign ones are dropped with a warning).
  StepCommand next_command(uint64_t expected, std::chrono::milliseconds timeout);

  // Calls `done()` on every wake until it returns true; throws LinkError when the coupler dies,
  // sends stop, the user interrupts, or `timeout` passes (`what` says what was awaited).
  void wait(const std::function<bool()>& done, std::chrono::milliseconds timeout,
            const std::string& what);
  // The same, except that a stop ends the wait: returns false, and next_command() returns the
  // stop (for work done ahead of a step the coupler may never release).
  bool wait_unless_stopped(const std::function<bool()>& done, std::chrono::milliseconds timeout,
                           const std::string& what);

  double wall_s() const;
  // The node's cumulative time inside its solver, sent with every status from now on (the coupler
  // splits its loop's wall time with it).
  // Samples this link refused: from a writer not matched at the handshake, and malformed ones.
  uint64_t refused_foreign() const { return commands_.refused_writers(); }
  uint64_t refused_malformed() const { return malformed_commands_; }
  void set_solver_s(double s, double exchange_s = 0.0) {
    solver_s_ = s;
    exchange_solver_s_ = exchange_s;
  }

 private:
  void check_coupler();
  // The coupler's valid commands, less its greetings (Command::hello), which set greeted_.
  std::vector<Sample<StepCommand>> take_commands();
  bool greeted_ = false;
  bool wait_for(const std::function<bool()>& done, std::chrono::milliseconds timeout,
                const std::string& what, bool stop_fails);

  Bus& bus_;
  Role role_;
  std::string host_ = this_host();  // asked once: every status carries it
  uint64_t grid_hash_, scene_hash_;
  // "stepped" goes out from a sender thread: written on the node's thread it delayed the DEM's
  // next exchange (the small write wakes the coupler onto the DEM's CPU;
  // bench-results/coupling_overhead.txt, "Status from a sender thread"). Every other state is
  // flushed before announce()
  // returns, so it follows what went before it and is out when a failing node exits.
  ThreadedPublisher<NodeStatus> status_;
  Subscriber<StepCommand> commands_;
  std::vector<StepCommand> pending_;
  bool coupler_seen_ = false;
  uint64_t refused_seen_ = 0, malformed_commands_ = 0;
  double solver_s_ = 0.0, exchange_solver_s_ = 0.0;
  static constexpr std::chrono::milliseconds kCouplerGrace{2000};
  std::optional<std::chrono::steady_clock::time_point> coupler_lapsed_since_;
  // The coupler's pid when the launcher started this node beside it (COFLUX_COUPLER_PID), else 0.
  int coupler_pid_ = coupler_pid_from_env();
  bool coupler_lapse_reported_ = false;
  static int coupler_pid_from_env();
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Pins `sub` to the one participant that writes it at the handshake (docs/protocol.md "Who may
// write"): from then on samples of any other writer are dropped and counted. Throws LinkError
// when more than one participant writes `topic` in the run's partition: the run cannot tell its
// peer from another process, and does not start.
template <class T>
ParticipantId accept_only_the_one_writer(Subscriber<T>& sub, const std::string& topic,
                                         const std::string& peer) {
  const auto ids = sub.writer_participants();
  if (ids.size() != 1) {
    std::string list;
    for (const auto& id : ids) list += (list.empty() ? "" : ", ") + id.str();
    throw LinkError(std::to_string(ids.size()) + " participants write " + topic +
                    " in this run's partition (" + list + "), where the run has only its " + peer +
                    ": another process has joined the run's bus (without DDS Security any process "
                    "on the host can); refusing to start");
  }
  sub.accept_only(ids);
  return ids.front();
}

// Counts the samples a pinned subscriber refused since the last call into `seen`, with one
// warning for each new batch naming the writer's participant.
template <class T>
void warn_refused_writers(const Subscriber<T>& sub, const char* topic, uint64_t& seen) {
  const uint64_t now = sub.refused_writers();
  if (now == seen) return;
  const auto who = sub.last_refused();
  spdlog::warn(
      "refused {} {} sample(s) from participant {}, which is not this run's peer matched "
      "at the handshake",
      now - seen, topic, who ? who->str() : std::string("(already gone)"));
  seen = now;
}

// Takes every sample `sub` holds; those that pass check(sample, e) replace `into` (the last one
// wins), the others are refused with a warning naming `what` and counted in `refused`. True when
// one was taken.
template <class T>
bool take_checked(Subscriber<T>& sub, const Expected& e, const char* what, T& into,
                  uint64_t* refused = nullptr) {
  bool got = false;
  for (auto& s : sub.take()) {
    if (!s.valid) continue;
    if (auto why = check(s.data, e); !why.empty()) {
      spdlog::warn("refused {}: {}", what, why);
      if (refused) ++*refused;
      continue;
    }
    into = std::move(s.data);
    got = true;
  }
  return got;
}

}  // namespace coflux::runtime
