#include "msgs/bus.hpp"

#include <dds/dds.h>

#include <algorithm>
#include <cstring>

#include "coflux.h"
#include "msgs/wire_traits.hpp"

namespace coflux::msgs {

namespace {

int32_t check(int32_t rc, const char* what) {
  if (rc < 0) throw BusError(std::string(what) + ": " + dds_strretcode(-rc));
  return rc;
}

// One QoS profile per topic (DESIGN.md, DDS-NOTES.md): lockstep data is reliable keep-all with a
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

Bus::Bus(std::string run_id) : run_id_(std::move(run_id)) {
  if (run_id_.empty()) throw BusError("the run id must not be empty (it is the DDS partition)");
  participant_ = check(dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr),
                       "dds_create_participant (is CYCLONEDDS_URI a valid configuration?)");
  waitset_ = check(dds_create_waitset(participant_), "dds_create_waitset");
}

Bus::~Bus() {
  // Deleting the participant deletes every entity it owns: one teardown place.
  if (participant_ > 0) dds_delete(participant_);
}

bool Bus::wait(std::chrono::milliseconds timeout) {
  const dds_return_t n = dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(timeout.count()));
  check(n, "dds_waitset_wait");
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

template <class T>
Subscriber<T>::Subscriber(Bus& bus, Channel channel) {
  topic_ = make_topic<T>(bus);
  QosPtr qos(make_qos(WireTraits<T>::profile, bus.partition(channel)));
  reader_ =
      check(dds_create_reader(bus.participant(), topic_, qos.get(), nullptr), "dds_create_reader");
  read_condition_ =
      check(dds_create_readcondition(reader_, DDS_ANY_STATE), "dds_create_readcondition");
  check(dds_waitset_attach(bus.waitset(), read_condition_, read_condition_), "dds_waitset_attach");
  check(dds_set_status_mask(reader_, DDS_LIVELINESS_CHANGED_STATUS), "dds_set_status_mask");
  status_condition_ = reader_;
  check(dds_waitset_attach(bus.waitset(), reader_, reader_), "dds_waitset_attach");
}

template <class T>
std::vector<Sample<T>> Subscriber<T>::take() {
  std::vector<Sample<T>> out;
  constexpr size_t kBatch = 16;
  void* buf[kBatch];
  dds_sample_info_t info[kBatch];
  for (;;) {
    std::fill(std::begin(buf), std::end(buf), nullptr);  // null buffers: Cyclone loans them
    const dds_return_t n = check(dds_take(reader_, buf, info, kBatch, kBatch), "dds_take");
    for (dds_return_t i = 0; i < n; ++i) {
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
