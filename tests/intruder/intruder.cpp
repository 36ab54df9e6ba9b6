// intruder: what a stranger on the host can do to a run, written from msgs/coflux.idl and
// docs/protocol.md alone (the types idlc makes of the IDL and Cyclone's C API; no coflux code).
//
// It reads with the partition wildcard "*", so it needs no run id: the scene every run keeps for
// late joiners, the coupler's commands and the fluid's fields. Then, on each coupling step it sees
// released, it forges in turn one of the four samples that steered an unsecured run before the
// nodes accepted only their handshake's peers (docs/reliability.md):
//   stop          a StepCommand stop for the step (the run would end, blaming a node);
//   status_error  a NodeStatus error for dem_node (the run would fail with the intruder's text);
//   future_step   the fluid's fields of the step after (the run would fall out of step);
//   shifted_flow  the fluid's fields of the step, well formed, the water 0.05 m/s faster (the run
//                 would end ok with a wrong terminal velocity).
// At the end it says what it read and how many of its samples reached a reader of the run
// (`delivered`): the run must have refused exactly those (summary.json "refused"), and under DDS
// Security (the default) it must read and deliver nothing.
// With --blind it forges without having read anything (on a secured run it reads nothing): stops
// and error statuses for steps 1, 2, ..., one every 20 ms. Its writers are made when it first
// forges, so that a run whose handshake it would disturb (an unsecured run refuses to start beside
// a stranger) is not disturbed by a probe of a run already going.
//   intruder [--partition P] [--count N] [--blind] [--give-up-after S]
#include <dds/dds.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "coflux.h"

namespace {

// docs/protocol.md "Enumerations".
constexpr int32_t kRoleDem = 2, kStateError = 4, kCommandAdvance = 0, kCommandStop = 2;

int32_t checked(int32_t rc, const char* what) {
  if (rc < 0) {
    std::fprintf(stderr, "intruder: %s: %s\n", what, dds_strretcode(-rc));
    std::exit(3);
  }
  return rc;
}

// docs/protocol.md "QoS profiles": the profile of each topic, so that the run's endpoints match.
dds_qos_t* qos(const char* partition, bool scene, bool lease) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(30));
  const char* parts[] = {partition};
  dds_qset_partition(q, 1, parts);
  if (scene) {
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  } else {
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  }
  if (lease) dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(500));
  return q;
}

struct Endpoint {
  dds_entity_t topic, entity;
};

Endpoint make(dds_entity_t pp, const dds_topic_descriptor_t* desc, const char* name,
              const char* partition, bool scene, bool lease, bool writer) {
  Endpoint e;
  e.topic = checked(dds_create_topic(pp, desc, name, nullptr, nullptr), "dds_create_topic");
  dds_qos_t* q = qos(partition, scene, lease);
  e.entity = writer ? checked(dds_create_writer(pp, e.topic, q, nullptr), "dds_create_writer")
                    : checked(dds_create_reader(pp, e.topic, q, nullptr), "dds_create_reader");
  dds_delete_qos(q);
  return e;
}

// The readers a writer of ours reaches, less our own (they share the wildcard partition).
uint32_t run_readers(dds_entity_t writer, const dds_guid_t& ours) {
  dds_instance_handle_t h[64];
  const dds_return_t n = dds_get_matched_subscriptions(writer, h, 64);
  uint32_t count = 0;
  for (dds_return_t i = 0; i < n && i < 64; ++i) {
    dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(writer, h[i]);
    if (!ep) continue;
    if (std::memcmp(ep->participant_key.v, ours.v, sizeof ours.v) != 0) ++count;
    dds_builtintopic_free_endpoint(ep);
  }
  return count;
}

// The publication handles of our own writers: what our readers take of them is not the run's.
std::set<dds_instance_handle_t> g_own_writers;

// Takes every sample of `reader` into the caller's hands: `each(const T&)` for the valid ones
// that are not our own.
template <class T, class Each>
size_t take_all(dds_entity_t reader, Each each) {
  size_t n_all = 0;
  for (;;) {
    void* buf[16] = {};
    dds_sample_info_t info[16];
    const dds_return_t n = checked(dds_take(reader, buf, info, 16, 16), "dds_take");
    for (dds_return_t i = 0; i < n; ++i)
      if (info[i].valid_data && !g_own_writers.count(info[i].publication_handle)) {
        each(*static_cast<const T*>(buf[i]));
        ++n_all;
      }
    if (n > 0) dds_return_loan(reader, buf, n);
    if (n < 16) return n_all;
  }
}

// A deep copy of a FluidFields sample (its sequences are the reader's loan).
struct FluidCopy {
  coflux_wire_FluidFields f{};
  std::string run_id;
  std::vector<double> velocity, gradient;
  bool have = false;
  void keep(const coflux_wire_FluidFields& from) {
    f = from;
    run_id = from.header.run_id;
    velocity.assign(from.velocity._buffer, from.velocity._buffer + from.velocity._length);
    gradient.assign(from.pressure_gradient._buffer,
                    from.pressure_gradient._buffer + from.pressure_gradient._length);
    have = true;
  }
  // The sample to write, pointing into this copy's buffers.
  coflux_wire_FluidFields view() {
    coflux_wire_FluidFields v = f;
    v.header.run_id = run_id.data();
    v.velocity = {uint32_t(velocity.size()), uint32_t(velocity.size()), velocity.data(), false};
    v.pressure_gradient = {uint32_t(gradient.size()), uint32_t(gradient.size()), gradient.data(),
                           false};
    return v;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Reads and forges a coflux run's samples as a stranger on the host would (a test)"};
  std::string partition = "*";
  int count = 40;
  double give_up_s = 60;
  app.add_option("--partition", partition, "where it writes: a run id, or * (every run)");
  app.add_option("--count", count, "samples to forge (in turn, one per released step)");
  app.add_option("--give-up-after", give_up_s, "seconds to try for");
  bool blind = false;
  app.add_flag("--blind", blind, "forge stops and error statuses without reading a step first");
  long domain = -1;
  app.add_option("--domain", domain, "the DDS domain (default: the configuration's)")
      ->check(CLI::Range(0, 230));
  CLI11_PARSE(app, argc, argv);

  const dds_entity_t pp =
      checked(dds_create_participant(domain < 0 ? DDS_DOMAIN_DEFAULT : dds_domainid_t(domain),
                                     nullptr, nullptr),
              "participant");
  dds_guid_t ours;
  checked(dds_get_guid(pp, &ours), "dds_get_guid");

  const auto scenes_in =
      make(pp, &coflux_wire_Scene_desc, "coflux_Scene", "*", true, false, false).entity;
  const auto commands_in =
      make(pp, &coflux_wire_StepCommand_desc, "coflux_StepCommand", "*", false, true, false).entity;
  const auto fluid_in =
      make(pp, &coflux_wire_FluidFields_desc, "coflux_FluidFields", "*", false, false, false)
          .entity;
  const char* p = partition.c_str();
  dds_entity_t commands_out = 0, status_out = 0, fluid_out = 0;
  auto make_writers = [&] {
    if (commands_out) return;
    commands_out =
        make(pp, &coflux_wire_StepCommand_desc, "coflux_StepCommand", p, false, true, true).entity;
    status_out =
        make(pp, &coflux_wire_NodeStatus_desc, "coflux_NodeStatus", p, false, true, true).entity;
    fluid_out =
        make(pp, &coflux_wire_FluidFields_desc, "coflux_FluidFields", p, false, false, true).entity;
    for (auto w : {commands_out, status_out, fluid_out}) {
      dds_instance_handle_t h = 0;
      checked(dds_get_instance_handle(w, &h), "dds_get_instance_handle");
      g_own_writers.insert(h);
    }
    // Matched before the first sample goes out: a volatile sample reaches only matched readers.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  };
  if (blind) make_writers();

  std::set<std::string> runs_seen;
  size_t scenes_seen = 0, commands_seen = 0, fields_seen = 0, scene_bytes = 0;
  FluidCopy last_fluid;
  auto read_all = [&](std::vector<coflux_wire_StepCommand>* released,
                      std::vector<std::string>* released_runs) {
    scenes_seen += take_all<coflux_wire_Scene>(scenes_in, [&](const coflux_wire_Scene& s) {
      runs_seen.insert(s.run_id);
      scene_bytes += std::strlen(s.text);
    });
    fields_seen += take_all<coflux_wire_FluidFields>(
        fluid_in, [&](const coflux_wire_FluidFields& f) { last_fluid.keep(f); });
    commands_seen +=
        take_all<coflux_wire_StepCommand>(commands_in, [&](const coflux_wire_StepCommand& c) {
          runs_seen.insert(c.header.run_id);
          if (released && c.command == kCommandAdvance && c.header.step > 0) {
            released->push_back(c);
            released_runs->push_back(c.header.run_id);
          }
        });
  };

  const auto start = std::chrono::steady_clock::now();
  auto left = [&] {
    return std::chrono::steady_clock::now() - start <
           std::chrono::milliseconds(int64_t(1000 * give_up_s));
  };
  static const char* kinds[] = {"stop", "status_error", "future_step", "shifted_flow"};
  int forged = 0;
  uint64_t delivered = 0;
  while (forged < count && left()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::vector<coflux_wire_StepCommand> released;
    std::vector<std::string> released_runs;
    read_all(&released, &released_runs);
    if (blind) {
      std::this_thread::sleep_for(std::chrono::milliseconds(15));
      coflux_wire_StepCommand c{};
      c.header.step = uint64_t(forged / 2 + 1);
      c.header.protocol_version = 3;
      c.dt = 1e-3;
      c.command = kCommandAdvance;
      released = {c};
      released_runs = {partition};
    }
    if (!released.empty()) make_writers();
    for (size_t i = 0; i < released.size() && forged < count; ++i) {
      const coflux_wire_StepCommand& c = released[i];
      std::string run = released_runs[i];
      const int kind = blind ? forged % 2 : forged % 4;
      if (kind >= 2 && !last_fluid.have) continue;  // nothing to copy the fields from yet
      if (kind == 0) {
        coflux_wire_StepCommand stop = c;
        stop.header.run_id = run.data();
        stop.command = kCommandStop;
        delivered += run_readers(commands_out, ours);
        checked(dds_write(commands_out, &stop), "dds_write StepCommand");
      } else if (kind == 1) {
        coflux_wire_NodeStatus st{};
        st.run_id = run.data();
        st.role = kRoleDem;
        st.state = kStateError;
        st.step = c.header.step;
        st.grid_hash = c.header.grid_hash;
        st.scene_hash = c.header.scene_hash;
        st.protocol_version = c.header.protocol_version;
        std::string message = "the intruder says dem_node failed";
        std::string host = "intruder";
        st.message = message.data();
        st.report = const_cast<char*>("");
        st.host = host.data();
        delivered += run_readers(status_out, ours);
        checked(dds_write(status_out, &st), "dds_write NodeStatus");
      } else {
        coflux_wire_FluidFields f = last_fluid.view();
        f.header.step = c.header.step + (kind == 2 ? 1 : 0);
        f.header.time = c.header.time + (kind == 2 ? c.dt : 0.0);
        std::vector<double> shifted = last_fluid.velocity;
        if (kind == 3)
          for (size_t j = 2; j < shifted.size(); j += 3) shifted[j] += 0.05;
        f.velocity._buffer = shifted.data();
        delivered += run_readers(fluid_out, ours);
        checked(dds_write(fluid_out, &f), "dds_write FluidFields");
      }
      std::printf("forged %s at step %llu of %s\n", kinds[kind], (unsigned long long)c.header.step,
                  run.c_str());
      std::fflush(stdout);
      ++forged;
    }
  }
  // Every reader it reached acknowledged what it was sent.
  if (commands_out)
    for (auto w : {commands_out, status_out, fluid_out}) dds_wait_for_acks(w, DDS_SECS(5));
  read_all(nullptr, nullptr);
  std::printf(
      "intruder: runs seen %zu, scenes seen %zu (%zu bytes of scene text), commands seen %zu, "
      "fluid fields seen %zu, forged %d, delivered %llu\n",
      runs_seen.size(), scenes_seen, scene_bytes, commands_seen, fields_seen, forged,
      (unsigned long long)delivered);
  dds_delete(pp);
  return forged >= count ? 0 : 1;
}
