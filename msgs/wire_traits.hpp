#pragma once
// Private to msgs/: how each C++ message maps onto its generated C type, its topic name and its
// QoS profile. Writing borrows the C++ buffers (the C sequences point into the vectors and are
// never released by us); reading copies out of Cyclone's loaned sample.
#include <algorithm>
#include <cstring>
#include <limits>
#include <tuple>

#include "coflux.h"
#include "msgs/cell_span.hpp"
#include "msgs/messages.hpp"

namespace coflux::msgs {

enum class QosProfile { scene, lockstep, liveliness };
inline constexpr int kLivelinessLeaseMs = 500;

namespace wire {

inline char* borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }
inline std::string own(const char* s) { return s ? std::string(s) : std::string(); }

// A vector lent to a DDS sequence of its element type (dds_sequence_double, _float, _uint32):
// no copy before serialization, and DDS does not free it.
template <class T, class Seq>
void borrow(const std::vector<T>& v, Seq& seq) {
  seq._buffer = const_cast<T*>(v.data());
  seq._length = seq._maximum = static_cast<uint32_t>(v.size());
  seq._release = false;
}
template <class Seq, class T>
void own(const Seq& seq, std::vector<T>& v) {
  v.assign(seq._buffer, seq._buffer + seq._length);
}
// The cells of `span` of a whole-grid array with `per` values per cell. An empty array (left out)
// and a malformed one go as they are: the receiver's validation names what is wrong with it.
inline void borrow_span(const std::vector<double>& v, unsigned per, uint32_t cells, CellSpan span,
                        dds_sequence_double& seq) {
  borrow(v, seq);
  if (v.size() != size_t{per} * cells) return;
  seq._buffer += size_t{per} * span.first;
  seq._length = seq._maximum = per * span.count;
}
inline void copy3(const Vec3& a, double (&b)[3]) { std::copy(a.begin(), a.end(), b); }
inline void copy3(const double (&b)[3], Vec3& a) { std::copy(b, b + 3, a.begin()); }

inline void to_wire(const Header& h, coflux_wire_Header& w) {
  w.run_id = borrow(h.run_id);
  w.step = h.step;
  w.time = h.time;
  w.grid_hash = h.grid_hash;
  w.scene_hash = h.scene_hash;
  w.protocol_version = h.protocol_version;
}
inline void from_wire(const coflux_wire_Header& w, Header& h) {
  h.run_id = own(w.run_id);
  h.step = w.step;
  h.time = w.time;
  h.grid_hash = w.grid_hash;
  h.scene_hash = w.scene_hash;
  h.protocol_version = w.protocol_version;
}

}  // namespace wire

template <class T>
struct WireTraits;

template <>
struct WireTraits<Scene> {
  using Wire = coflux_wire_Scene;
  static constexpr const char* topic_name = "coflux_Scene";
  static constexpr QosProfile profile = QosProfile::scene;
  static const dds_topic_descriptor_t* descriptor() { return &coflux_wire_Scene_desc; }
  static void to_wire(const Scene& m, Wire& w) {
    w.run_id = wire::borrow(m.run_id);
    w.source = wire::borrow(m.source);
    w.text = wire::borrow(m.text);
    w.hash = m.hash;
  }
  static void from_wire(const Wire& w, Scene& m) {
    m.run_id = wire::own(w.run_id);
    m.source = wire::own(w.source);
    m.text = wire::own(w.text);
    m.hash = w.hash;
  }
};

template <>
struct WireTraits<StepCommand> {
  using Wire = coflux_wire_StepCommand;
  static constexpr const char* topic_name = "coflux_StepCommand";
  static constexpr QosProfile profile = QosProfile::liveliness;
  static const dds_topic_descriptor_t* descriptor() { return &coflux_wire_StepCommand_desc; }
  static void to_wire(const StepCommand& m, Wire& w) {
    wire::to_wire(m.header, w.header);
    w.dt = m.dt;
    w.command = static_cast<int32_t>(m.command);
    wire::copy3(m.momentum_source, w.momentum_source);
  }
  static void from_wire(const Wire& w, StepCommand& m) {
    wire::from_wire(w.header, m.header);
    m.dt = w.dt;
    m.command = static_cast<Command>(w.command);
    wire::copy3(w.momentum_source, m.momentum_source);
  }
};

template <>
struct WireTraits<FluidFields> {
  using Wire = coflux_wire_FluidFields;
  static constexpr const char* topic_name = "coflux_FluidFields";
  static constexpr QosProfile profile = QosProfile::lockstep;
  static const dds_topic_descriptor_t* descriptor() { return &coflux_wire_FluidFields_desc; }
  static void to_wire(const FluidFields& m, Wire& w) {
    wire::to_wire(m.header, w.header);
    w.cells = m.cells;
    w.density = m.density;
    w.viscosity = m.viscosity;
    w.pressure_drop = m.pressure_drop;
    const bool part = !m.sent.all() && uint64_t{m.sent.first} + m.sent.count <= m.cells;
    const wire::CellSpan span =
        part ? wire::CellSpan{m.sent.first, m.sent.count} : wire::CellSpan{0, m.cells};
    w.first_cell = span.first;
    w.span_cells = span.count;
    wire::borrow_span(m.velocity, 3, m.cells, span, w.velocity);
    wire::borrow_span(m.pressure_gradient, 3, m.cells, span, w.pressure_gradient);
    wire::borrow(m.pressure, w.pressure);  // every cell or none, whatever the span
  }
  static void from_wire(const Wire& w, FluidFields& m) {
    wire::from_wire(w.header, m.header);
    m.cells = w.cells;
    m.density = w.density;
    m.viscosity = w.viscosity;
    m.pressure_drop = w.pressure_drop;
    m.malformed.clear();
    wire::own(w.pressure, m.pressure);
    const wire::CellSpan span{w.first_cell, w.span_cells};
    m.sent = {span.first, span.count == w.cells ? 0u : span.count};
    if (uint64_t{span.first} + span.count > w.cells || (w.cells > 0 && span.count == 0)) {
      m.malformed = wire::span_outside(span, w.cells);
    } else if (span.count == w.cells) {  // whole-grid: as it came, for validation to judge
      wire::own(w.velocity, m.velocity);
      wire::own(w.pressure_gradient, m.pressure_gradient);
    } else {
      // The cells not sent are NaN: a force computed from one by mistake is NaN, and the fluid's
      // validation refuses it; nothing is silently fed a made-up value.
      constexpr double unsent = std::numeric_limits<double>::quiet_NaN();
      for (auto [name, seq, out] :
           {std::tuple{"velocity", &w.velocity, &m.velocity},
            std::tuple{"pressure_gradient", &w.pressure_gradient, &m.pressure_gradient}}) {
        const std::string why =
            wire::expand(seq->_buffer, seq->_length, span, w.cells, 3, unsent, *out);
        if (!why.empty() && m.malformed.empty()) m.malformed = std::string(name) + ": " + why;
      }
    }
  }
};

template <>
struct WireTraits<FieldRequest> {
  using Wire = coflux_wire_FieldRequest;
  static constexpr const char* topic_name = "coflux_FieldRequest";
  static constexpr QosProfile profile = QosProfile::lockstep;
  static const dds_topic_descriptor_t* descriptor() { return &coflux_wire_FieldRequest_desc; }
  static void to_wire(const FieldRequest& m, Wire& w) {
    wire::to_wire(m.header, w.header);
    w.first_cell = m.cells.first;
    w.span_cells = m.cells.count;
  }
  static void from_wire(const Wire& w, FieldRequest& m) {
    wire::from_wire(w.header, m.header);
    m.cells = {w.first_cell, w.span_cells};
  }
};

template <>
struct WireTraits<ParticleFields> {
  using Wire = coflux_wire_ParticleFields;
  static constexpr const char* topic_name = "coflux_ParticleFields";
  static constexpr QosProfile profile = QosProfile::lockstep;
  static const dds_topic_descriptor_t* descriptor() { return &coflux_wire_ParticleFields_desc; }
  static void to_wire(const ParticleFields& m, Wire& w) {
    wire::to_wire(m.header, w.header);
    w.cells = m.cells;
    const wire::SpanArray arrays[] = {{&m.porosity, 1, 1.0},
                                      {&m.solid_velocity, 3, 0.0},
                                      {&m.force_on_fluid, 3, 0.0},
                                      {&m.beta, 1, 0.0}};
    const wire::CellSpan span = wire::occupied_span(arrays, std::size(arrays), m.cells);
    w.first_cell = span.first;
    w.span_cells = span.count;
    wire::borrow_span(m.porosity, 1, m.cells, span, w.porosity);
    wire::borrow_span(m.solid_velocity, 3, m.cells, span, w.solid_velocity);
    wire::borrow_span(m.force_on_fluid, 3, m.cells, span, w.force_on_fluid);
    wire::borrow_span(m.beta, 1, m.cells, span, w.beta);
    wire::copy3(m.force_on_particles, w.force_on_particles);
    w.particle_count = m.particle_count;
    w.solid_volume = m.solid_volume;
  }
  static void from_wire(const Wire& w, ParticleFields& m) {
    wire::from_wire(w.header, m.header);
    m.cells = w.cells;
    m.malformed.clear();
    const wire::CellSpan span{w.first_cell, w.span_cells};
    if (uint64_t{span.first} + span.count > w.cells || (w.cells > 0 && span.count == 0)) {
      m.malformed = wire::span_outside(span, w.cells);
    } else if (span.count == w.cells) {  // whole-grid: as it came, for validation to judge
      wire::own(w.porosity, m.porosity);
      wire::own(w.solid_velocity, m.solid_velocity);
      wire::own(w.force_on_fluid, m.force_on_fluid);
      wire::own(w.beta, m.beta);
    } else {
      auto lay_out = [&](const char* name, const dds_sequence_double& seq, unsigned per,
                         double empty, std::vector<double>& out) {
        const std::string why =
            wire::expand(seq._buffer, seq._length, span, w.cells, per, empty, out);
        if (!why.empty() && m.malformed.empty()) m.malformed = std::string(name) + ": " + why;
      };
      lay_out("porosity", w.porosity, 1, 1.0, m.porosity);
      lay_out("solid_velocity", w.solid_velocity, 3, 0.0, m.solid_velocity);
      lay_out("force_on_fluid", w.force_on_fluid, 3, 0.0, m.force_on_fluid);
      lay_out("beta", w.beta, 1, 0.0, m.beta);
    }
    wire::copy3(w.force_on_particles, m.force_on_particles);
    m.particle_count = w.particle_count;
    m.solid_volume = w.solid_volume;
  }
};

template <>
struct WireTraits<ParticleSnapshot> {
  using Wire = coflux_wire_ParticleSnapshot;
  static constexpr const char* topic_name = "coflux_ParticleSnapshot";
  static constexpr QosProfile profile = QosProfile::lockstep;
  static const dds_topic_descriptor_t* descriptor() { return &coflux_wire_ParticleSnapshot_desc; }
  static void to_wire(const ParticleSnapshot& m, Wire& w) {
    wire::to_wire(m.header, w.header);
    w.count = m.count;
    wire::borrow(m.position, w.position);
    wire::borrow(m.velocity, w.velocity);
    wire::borrow(m.diameter, w.diameter);
    wire::borrow(m.id, w.id);
    wire::borrow(m.spin, w.spin);
    wire::borrow(m.fluid_force, w.fluid_force);
  }
  static void from_wire(const Wire& w, ParticleSnapshot& m) {
    wire::from_wire(w.header, m.header);
    m.count = w.count;
    wire::own(w.position, m.position);
    wire::own(w.velocity, m.velocity);
    wire::own(w.diameter, m.diameter);
    wire::own(w.id, m.id);
    wire::own(w.spin, m.spin);
    wire::own(w.fluid_force, m.fluid_force);
  }
};

template <>
struct WireTraits<NodeStatus> {
  using Wire = coflux_wire_NodeStatus;
  static constexpr const char* topic_name = "coflux_NodeStatus";
  static constexpr QosProfile profile = QosProfile::liveliness;
  static const dds_topic_descriptor_t* descriptor() { return &coflux_wire_NodeStatus_desc; }
  static void to_wire(const NodeStatus& m, Wire& w) {
    w.run_id = wire::borrow(m.run_id);
    w.role = static_cast<int32_t>(m.role);
    w.state = static_cast<int32_t>(m.state);
    w.step = m.step;
    w.grid_hash = m.grid_hash;
    w.scene_hash = m.scene_hash;
    wire::copy3(m.impulse, w.impulse);
    wire::copy3(m.impulse_boundary, w.impulse_boundary);
    wire::copy3(m.source_applied, w.source_applied);
    wire::copy3(m.impulse_deferred, w.impulse_deferred);
    w.protocol_version = m.protocol_version;
    w.wall_s = m.wall_s;
    w.solver_s = m.solver_s;
    w.exchange_solver_s = m.exchange_solver_s;
    w.message = wire::borrow(m.message);
    w.report = wire::borrow(m.report);
    w.host = wire::borrow(m.host);
    w.pid = m.pid;
  }
  static void from_wire(const Wire& w, NodeStatus& m) {
    m.run_id = wire::own(w.run_id);
    m.role = static_cast<Role>(w.role);
    m.state = static_cast<NodeState>(w.state);
    m.step = w.step;
    m.grid_hash = w.grid_hash;
    m.scene_hash = w.scene_hash;
    wire::copy3(w.impulse, m.impulse);
    wire::copy3(w.impulse_boundary, m.impulse_boundary);
    wire::copy3(w.source_applied, m.source_applied);
    wire::copy3(w.impulse_deferred, m.impulse_deferred);
    m.protocol_version = w.protocol_version;
    m.wall_s = w.wall_s;
    m.solver_s = w.solver_s;
    m.exchange_solver_s = w.exchange_solver_s;
    m.message = wire::own(w.message);
    m.report = wire::own(w.report);
    m.host = wire::own(w.host);
    m.pid = w.pid;
  }
};

template <>
struct WireTraits<Balance> {
  using Wire = coflux_wire_Balance;
  static constexpr const char* topic_name = "coflux_Balance";
  static constexpr QosProfile profile = QosProfile::lockstep;
  static const dds_topic_descriptor_t* descriptor() { return &coflux_wire_Balance_desc; }
  static void to_wire(const Balance& m, Wire& w) {
    wire::to_wire(m.header, w.header);
    wire::copy3(m.impulse_particles, w.impulse_particles);
    wire::copy3(m.impulse_fluid, w.impulse_fluid);
    wire::copy3(m.impulse_boundary, w.impulse_boundary);
    wire::copy3(m.source_applied, w.source_applied);
    wire::copy3(m.impulse_deferred, w.impulse_deferred);
    w.rel_imbalance = m.rel_imbalance;
    w.tolerance = m.tolerance;
    wire::copy3(m.cum_impulse_particles, w.cum_impulse_particles);
    wire::copy3(m.cum_impulse_fluid, w.cum_impulse_fluid);
    w.cum_rel_imbalance = m.cum_rel_imbalance;
  }
  static void from_wire(const Wire& w, Balance& m) {
    wire::from_wire(w.header, m.header);
    wire::copy3(w.impulse_particles, m.impulse_particles);
    wire::copy3(w.impulse_fluid, m.impulse_fluid);
    wire::copy3(w.impulse_boundary, m.impulse_boundary);
    wire::copy3(w.source_applied, m.source_applied);
    wire::copy3(w.impulse_deferred, m.impulse_deferred);
    m.rel_imbalance = w.rel_imbalance;
    m.tolerance = w.tolerance;
    wire::copy3(w.cum_impulse_particles, m.cum_impulse_particles);
    wire::copy3(w.cum_impulse_fluid, m.cum_impulse_fluid);
    m.cum_rel_imbalance = w.cum_rel_imbalance;
  }
};

}  // namespace coflux::msgs
