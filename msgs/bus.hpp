#pragma once
// The only door to DDS. A Bus is one participant in the run's partition; Publisher<T> and
// Subscriber<T> are typed endpoints with the QoS profile of their topic (bus.cpp). Solvers
// and nodes include this header and messages.hpp, never dds.h.
#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "msgs/messages.hpp"

namespace coflux::msgs {

class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The DDS domain a process's bus joins: $COFLUX_DDS_DOMAIN, else the configuration's default.
// `coflux run` gives each run its own (run_domain), so the participants of two runs on one host
// never meet: no discovery across runs, no handshakes a run's authority refuses (docs/protocol.md,
// "Partitions and the run id"). Throws BusError for a value that is no domain id.
inline constexpr long kMaxRunDomain = 200;
uint32_t bus_domain();  // DDS's default domain is 0xffffffff
// 1 + FNV-1a(run id) mod 200.
uint32_t run_domain(const std::string& run_id);

// A participant's DDS GUID: which process (which participant) a sample's writer belongs to.
struct ParticipantId {
  std::array<uint8_t, 16> guid{};
  bool operator==(const ParticipantId&) const = default;
  auto operator<=>(const ParticipantId&) const = default;
  std::string str() const;  // hex, as Cyclone's tools print a GUID
};

// A taken sample with what the bus knows of where it came from. A sample that is not `valid`
// carries no data: its instance lost all its writers (the node died) or was disposed.
template <class T>
struct Sample {
  T data;
  bool valid = true;
  uint64_t writer = 0;    // publication handle of the writer that sent it
  uint64_t instance = 0;  // instance handle (keyed topics: one per node)
  // The instance still has a live writer. A writer that dies while its last sample is unread
  // marks that sample instead of sending an invalid one.
  bool instance_alive = true;
};

// Which partition of the run an endpoint is in. The peers exchange their fields on `exchange`; each
// side sends the coupler its copy of the recorded ones on `record`, after the peer has its own, so
// that the copy's transmission never lies between a field and the peer waiting for it (a DDS
// writer sends to every matched reader before its write returns).
enum class Channel { exchange, record };

class Bus {
 public:
  // The run id is also the DDS partition, so two runs on one machine never see each other.
  explicit Bus(std::string run_id);
  ~Bus();
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  const std::string& run_id() const { return run_id_; }
  std::string partition(Channel c) const {
    return c == Channel::record ? run_id_ + ".record" : run_id_;
  }
  // Blocks until a subscriber of this bus has a sample or a liveliness change, or the timeout
  // passes; returns false on timeout.
  bool wait(std::chrono::milliseconds timeout);
  // How often wait() returned because a condition held: about one per sample or liveliness change
  // (a wait that spun would count thousands a step).
  uint64_t wakeups() const { return wakeups_; }

  int32_t participant() const { return participant_; }
  int32_t waitset() const { return waitset_; }

 private:
  std::string run_id_;
  int32_t participant_ = 0;
  int32_t waitset_ = 0;
  uint64_t wakeups_ = 0;
};

template <class T>
class Publisher {
 public:
  explicit Publisher(Bus& bus, Channel channel = Channel::exchange);
  void write(const T& msg);
  uint32_t matched_readers() const;
  // Blocks until every matched reader acknowledged what was written, or the timeout passes; true
  // when all did.
  bool wait_for_acks(std::chrono::milliseconds timeout);

 private:
  int32_t topic_ = 0;
  int32_t writer_ = 0;
};

// When a Subscriber's samples are copied out of DDS (deserialized into the C++ types). `on_take`:
// by take(), on the caller's thread. `on_arrival`: by a thread of its own as soon as each arrives;
// take() then only hands over what that thread holds. For a large sample that arrives while its
// reader still computes (the DEM's FluidFields arrive during its advance): the copies then leave
// the solver's path. The thread may run on any CPU: kept off the reader's, it waited for the busy
// one when the reader itself was waiting for the sample (bench-results/coupling_overhead.txt,
// "Arrival thread placement").
enum class Taking { on_take, on_arrival };

template <class T>
class Subscriber {
 public:
  explicit Subscriber(Bus& bus, Channel channel = Channel::exchange,
                      Taking taking = Taking::on_take);
  ~Subscriber();
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;
  // Takes every sample waiting, in arrival order.
  std::vector<Sample<T>> take();
  uint32_t matched_writers() const;
  // Writers of this topic that are alive now (liveliness), and the handle of the last one whose
  // liveliness changed.
  uint32_t alive_writers() const;

  // The participants whose writers of this topic are matched now, each once.
  std::vector<ParticipantId> writer_participants() const;
  // The participant a writer (Sample::writer) belongs to, while it is matched.
  std::optional<ParticipantId> participant_of(uint64_t writer) const;
  // From now on take() hands over only samples whose writer belongs to one of `ids` (the peers
  // matched at the handshake, docs/protocol.md "Who may write"); every other sample is dropped and
  // counted. Without security this is what keeps another process on the host from steering a run.
  void accept_only(std::vector<ParticipantId> ids);
  // Samples dropped because their writer was not accepted, and the last such writer's participant.
  uint64_t refused_writers() const;
  std::optional<ParticipantId> last_refused() const;

 private:
  int32_t topic_ = 0;
  int32_t reader_ = 0;
  int32_t read_condition_ = 0;
  int32_t status_condition_ = 0;
  std::vector<Sample<T>> take_from_reader();
  bool accepted(uint64_t writer);  // under accept_mutex_
  mutable std::mutex accept_mutex_;
  std::optional<std::vector<ParticipantId>> accepted_participants_;
  std::map<uint64_t, bool> writer_accepted_;  // by publication handle, once looked up
  uint64_t refused_writers_ = 0;
  std::optional<ParticipantId> last_refused_;
  struct Arrivals;  // Taking::on_arrival's thread and what it took
  std::unique_ptr<Arrivals> arrivals_;
};

// Blocks (on the bus's waitset) until `ready()` is true or the timeout passes.
template <class Pred>
bool wait_until(Bus& bus, std::chrono::milliseconds timeout, Pred ready) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!ready()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    bus.wait(std::min(left, std::chrono::milliseconds(50)));
  }
  return true;
}

}  // namespace coflux::msgs
