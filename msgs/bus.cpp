#include "msgs/bus.hpp"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iterator>
#include <mutex>
#include <thread>

#include "coflux.h"
#include "msgs/wire_traits.hpp"

namespace coflux::msgs {

namespace {

int32_t check(int32_t rc, const char* what) {
  if (rc < 0) throw BusError(std::string(what) + ": " + dds_strretcode(-rc));
  return rc;
}

// One QoS profile per topic (docs/protocol.md): lockstep data is reliable keep-all with a
// generous blocking time so a write waits rather than drops; the scene is transient-local so a
// late joiner gets it; status and commands carry a short automatic liveliness lease so that the
// death of a node is noticed within about a second.
dds_qos_t* make_qos(QosProfile profile, const std::string& partition) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(30));
  const char* parts[] = {partition.c_str()};
  dds_qset_partition(q, 1, parts);
  switch (profile) {
    case QosProfile::scene:
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case QosProfile::lockstep:
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
      break;
    case QosProfile::liveliness:
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
      dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(kLivelinessLeaseMs));
      break;
  }
  return q;
}

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

template <class T>
int32_t make_topic(Bus& bus) {
  using W = WireTraits<T>;
  return check(
      dds_create_topic(bus.participant(), W::descriptor(), W::topic_name, nullptr, nullptr),
      "dds_create_topic");
}

}  // namespace

std::string ParticipantId::str() const {
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < guid.size(); ++i) {
    if (i > 0 && i % 4 == 0) s += ':';
    s += hex[guid[i] >> 4];
    s += hex[guid[i] & 15];
  }
  return s;
}

const char* role_name(Role r) {
  switch (r) {
    case Role::coupler:
      return "coupler";
    case Role::fluid:
      return "fluid_node";
    case Role::dem:
      return "dem_node";
  }
  return "unknown node";
}

const char* state_name(NodeState s) {
  switch (s) {
    case NodeState::starting:
      return "starting";
    case NodeState::ready:
      return "ready";
    case NodeState::stepped:
      return "stepped";
    case NodeState::done:
      return "done";
    case NodeState::error:
      return "error";
  }
  return "unknown";
}

uint32_t bus_domain() {
  const char* v = std::getenv("COFLUX_DDS_DOMAIN");
  if (!v || !*v) return DDS_DOMAIN_DEFAULT;
  char* end = nullptr;
  const long d = std::strtol(v, &end, 10);
  if (*end != '\0' || d < 0 || d > kMaxRunDomain)
    throw BusError(std::string("COFLUX_DDS_DOMAIN = '") + v + "': must be a DDS domain id, 0 to " +
                   std::to_string(kMaxRunDomain));
  return uint32_t(d);
}

uint32_t run_domain(const std::string& run_id) {
  uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : run_id) h = (h ^ c) * 1099511628211ull;
  return 1 + uint32_t(h % uint64_t(kMaxRunDomain));
}

Bus::Bus(std::string run_id) : run_id_(std::move(run_id)) {
  if (run_id_.empty()) throw BusError("the run id must not be empty (it is the DDS partition)");
  participant_ = check(dds_create_participant(bus_domain(), nullptr, nullptr),
                       "dds_create_participant (is CYCLONEDDS_URI a valid configuration?)");
  waitset_ = check(dds_create_waitset(participant_), "dds_create_waitset");
}

Bus::~Bus() {
  // Deleting the participant deletes every entity it owns: one teardown place.
  if (participant_ > 0) dds_delete(participant_);
}

namespace {
// What a waitset attachment is: a reader's status (its liveliness), its read condition, or the
// guard condition of a Subscriber whose thread takes its samples. The attachment's argument is the
// entity's handle, tagged.
constexpr dds_attach_t kReadConditionTag = dds_attach_t{1} << 40, kGuardTag = dds_attach_t{1} << 41;
constexpr uint32_t kUnread =
    DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ANY_INSTANCE_STATE;
}  // namespace

bool Bus::wait(std::chrono::milliseconds timeout) {
  dds_attach_t triggered[16];
  const dds_return_t n =
      dds_waitset_wait(waitset_, triggered, std::size(triggered), DDS_MSECS(timeout.count()));
  check(n, "dds_waitset_wait");
  // A condition stays triggered until what triggered it is consumed, and a wait that does not
  // consume it (one for another topic, the handshake's) would then spin on a core the solvers
  // share. So each wakes the waits once: a liveliness change is read here (the counts
  // alive_writers() reads are not reset), and samples are marked read (the read conditions see
  // only unread ones), to be taken by the wait that wants them: every wait asks its predicate
  // before it blocks.
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, std::size(triggered)); ++i) {
    if (triggered[i] & kGuardTag) {
      // A Subscriber's thread took samples (Taking::on_arrival); they wait in its queue.
      dds_set_guardcondition(dds_entity_t(triggered[i] & ~kGuardTag), false);
    } else if (triggered[i] & kReadConditionTag) {
      const auto condition = dds_entity_t(triggered[i] & ~kReadConditionTag);
      ddsi_serdata* seen[16];
      dds_sample_info_t info[16];
      // The mask is explicit: readcdr may not apply the condition's own, and would then return the
      // same read samples on every call.
      for (dds_return_t m = dds_return_t(std::size(seen)); m == dds_return_t(std::size(seen));) {
        m = check(dds_readcdr(condition, seen, std::size(seen), info, kUnread), "dds_readcdr");
        for (dds_return_t j = 0; j < m; ++j) ddsi_serdata_unref(seen[j]);
      }
    } else {
      dds_liveliness_changed_status_t st;
      dds_get_liveliness_changed_status(dds_entity_t(triggered[i]), &st);
    }
  }
  if (n > 0) ++wakeups_;
  return n > 0;
}

template <class T>
Publisher<T>::Publisher(Bus& bus, Channel channel) {
  topic_ = make_topic<T>(bus);
  QosPtr qos(make_qos(WireTraits<T>::profile, bus.partition(channel)));
  writer_ =
      check(dds_create_writer(bus.participant(), topic_, qos.get(), nullptr), "dds_create_writer");
}

template <class T>
void Publisher<T>::write(const T& msg) {
  typename WireTraits<T>::Wire wire;
  std::memset(&wire, 0, sizeof wire);
  WireTraits<T>::to_wire(msg, wire);  // borrows msg's buffers: no copy before serialization
  check(dds_write(writer_, &wire), "dds_write");
}

template <class T>
bool Publisher<T>::wait_for_acks(std::chrono::milliseconds timeout) {
  return dds_wait_for_acks(writer_, DDS_MSECS(timeout.count())) == DDS_RETCODE_OK;
}

template <class T>
uint32_t Publisher<T>::matched_readers() const {
  dds_publication_matched_status_t st;
  check(dds_get_publication_matched_status(writer_, &st), "dds_get_publication_matched_status");
  return st.current_count;
}

// Taking::on_arrival: a thread waits on a waitset of its own for the reader's samples and takes
// them as they come; a guard condition on the bus's waitset wakes the bus's waits when it has.
template <class T>
struct Subscriber<T>::Arrivals {
  int32_t waitset = 0, stop = 0, ready = 0;  // ready is on the bus's waitset
  std::mutex m;
  std::vector<Sample<T>> taken;
  std::exception_ptr failure;
  std::thread thread;
};

template <class T>
Subscriber<T>::Subscriber(Bus& bus, Channel channel, Taking taking) {
  topic_ = make_topic<T>(bus);
  QosPtr qos(make_qos(WireTraits<T>::profile, bus.partition(channel)));
  reader_ =
      check(dds_create_reader(bus.participant(), topic_, qos.get(), nullptr), "dds_create_reader");
  read_condition_ = check(dds_create_readcondition(reader_, kUnread), "dds_create_readcondition");
  check(dds_set_status_mask(reader_, DDS_LIVELINESS_CHANGED_STATUS), "dds_set_status_mask");
  status_condition_ = reader_;
  check(dds_waitset_attach(bus.waitset(), reader_, reader_), "dds_waitset_attach");
  if (taking == Taking::on_take) {
    check(dds_waitset_attach(bus.waitset(), read_condition_, read_condition_ | kReadConditionTag),
          "dds_waitset_attach");
    return;
  }
  arrivals_ = std::make_unique<Arrivals>();
  Arrivals& a = *arrivals_;
  a.waitset = check(dds_create_waitset(bus.participant()), "dds_create_waitset");
  check(dds_waitset_attach(a.waitset, read_condition_, 0), "dds_waitset_attach");
  a.stop = check(dds_create_guardcondition(bus.participant()), "dds_create_guardcondition");
  check(dds_waitset_attach(a.waitset, a.stop, a.stop), "dds_waitset_attach");
  a.ready = check(dds_create_guardcondition(bus.participant()), "dds_create_guardcondition");
  check(dds_waitset_attach(bus.waitset(), a.ready, a.ready | kGuardTag), "dds_waitset_attach");
  a.thread = std::thread([this, &a] {
    try {
      for (;;) {
        check(dds_waitset_wait(a.waitset, nullptr, 0, DDS_INFINITY), "dds_waitset_wait");
        bool stopping = false;
        check(dds_read_guardcondition(a.stop, &stopping), "dds_read_guardcondition");
        if (stopping) return;
        auto samples = take_from_reader();
        if (samples.empty()) continue;
        std::lock_guard lock(a.m);
        for (auto& s : samples) a.taken.push_back(std::move(s));
        dds_set_guardcondition(a.ready, true);  // under the lock: take() resets it with the queue
      }
    } catch (...) {
      std::lock_guard lock(a.m);
      a.failure = std::current_exception();
      dds_set_guardcondition(a.ready, true);
    }
  });
}

template <class T>
Subscriber<T>::~Subscriber() {
  if (!arrivals_) return;
  dds_set_guardcondition(arrivals_->stop, true);
  arrivals_->thread.join();
}

template <class T>
std::vector<Sample<T>> Subscriber<T>::take() {
  if (!arrivals_) return take_from_reader();
  Arrivals& a = *arrivals_;
  std::vector<Sample<T>> out;
  std::lock_guard lock(a.m);
  if (a.failure) std::rethrow_exception(a.failure);
  out.swap(a.taken);
  dds_set_guardcondition(a.ready, false);
  return out;
}

template <class T>
std::vector<Sample<T>> Subscriber<T>::take_from_reader() {
  std::vector<Sample<T>> out;
  constexpr size_t kBatch = 16;
  void* buf[kBatch];
  dds_sample_info_t info[kBatch];
  for (;;) {
    std::fill(std::begin(buf), std::end(buf), nullptr);  // null buffers: Cyclone loans them
    const dds_return_t n = check(dds_take(reader_, buf, info, kBatch, kBatch), "dds_take");
    std::lock_guard accept_lock(accept_mutex_);
    for (dds_return_t i = 0; i < n; ++i) {
      // A writer that is no peer of the handshake: its sample is dropped before it is read.
      if (info[i].publication_handle != 0 && !accepted(info[i].publication_handle)) {
        ++refused_writers_;
        continue;
      }
      Sample<T> s;
      s.valid = info[i].valid_data;
      s.writer = info[i].publication_handle;
      s.instance = info[i].instance_handle;
      s.instance_alive = info[i].instance_state == DDS_IST_ALIVE;
      if (s.valid)
        WireTraits<T>::from_wire(*static_cast<const typename WireTraits<T>::Wire*>(buf[i]), s.data);
      out.push_back(std::move(s));
    }
    if (n > 0) dds_return_loan(reader_, buf, n);
    if (n < static_cast<dds_return_t>(kBatch)) break;
  }
  // Reading the status resets its trigger, so the waitset does not spin on an old change.
  dds_liveliness_changed_status_t st;
  dds_get_liveliness_changed_status(reader_, &st);
  return out;
}

template <class T>
uint32_t Subscriber<T>::matched_writers() const {
  dds_subscription_matched_status_t st;
  check(dds_get_subscription_matched_status(reader_, &st), "dds_get_subscription_matched_status");
  return st.current_count;
}

namespace {
std::optional<ParticipantId> participant_of_writer(int32_t reader, uint64_t writer) {
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, writer);
  if (!ep) return std::nullopt;
  ParticipantId id;
  static_assert(sizeof id.guid == sizeof ep->participant_key.v);
  std::memcpy(id.guid.data(), ep->participant_key.v, id.guid.size());
  dds_builtintopic_free_endpoint(ep);
  return id;
}
}  // namespace

template <class T>
std::vector<ParticipantId> Subscriber<T>::writer_participants() const {
  dds_instance_handle_t handles[64];
  const dds_return_t n = check(dds_get_matched_publications(reader_, handles, std::size(handles)),
                               "dds_get_matched_publications");
  std::vector<ParticipantId> out;
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, std::size(handles)); ++i)
    if (auto id = participant_of_writer(reader_, handles[i]);
        id && std::find(out.begin(), out.end(), *id) == out.end())
      out.push_back(*id);
  return out;
}

template <class T>
std::optional<ParticipantId> Subscriber<T>::participant_of(uint64_t writer) const {
  return participant_of_writer(reader_, writer);
}

template <class T>
void Subscriber<T>::accept_only(std::vector<ParticipantId> ids) {
  std::lock_guard lock(accept_mutex_);
  accepted_participants_ = std::move(ids);
  writer_accepted_.clear();
  // The writers matched now are looked up at once: a peer's writer that is deleted (its node
  // exits) before its last samples are taken cannot be looked up then.
  dds_instance_handle_t handles[64];
  const dds_return_t n = dds_get_matched_publications(reader_, handles, std::size(handles));
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, std::size(handles)); ++i)
    accepted(handles[i]);
}

template <class T>
bool Subscriber<T>::accepted(uint64_t writer) {
  if (!accepted_participants_) return true;
  if (auto it = writer_accepted_.find(writer); it != writer_accepted_.end()) return it->second;
  // A writer no longer matched when its sample is taken cannot be placed: it is refused.
  const auto id = participant_of_writer(reader_, writer);
  const bool ok = id && std::find(accepted_participants_->begin(), accepted_participants_->end(),
                                  *id) != accepted_participants_->end();
  if (!ok && id) last_refused_ = id;
  if (id) writer_accepted_[writer] = ok;
  return ok;
}

template <class T>
uint64_t Subscriber<T>::refused_writers() const {
  std::lock_guard lock(accept_mutex_);
  return refused_writers_;
}

template <class T>
std::optional<ParticipantId> Subscriber<T>::last_refused() const {
  std::lock_guard lock(accept_mutex_);
  return last_refused_;
}

template <class T>
uint32_t Subscriber<T>::alive_writers() const {
  dds_liveliness_changed_status_t st;
  check(dds_get_liveliness_changed_status(reader_, &st), "dds_get_liveliness_changed_status");
  return st.alive_count;
}

#define COFLUX_INSTANTIATE(T)  \
  template class Publisher<T>; \
  template class Subscriber<T>;
COFLUX_INSTANTIATE(Scene)
COFLUX_INSTANTIATE(StepCommand)
COFLUX_INSTANTIATE(FluidFields)
COFLUX_INSTANTIATE(FieldRequest)
COFLUX_INSTANTIATE(ParticleFields)
COFLUX_INSTANTIATE(ParticleSnapshot)
COFLUX_INSTANTIATE(NodeStatus)
COFLUX_INSTANTIATE(Balance)
#undef COFLUX_INSTANTIATE

}  // namespace coflux::msgs
