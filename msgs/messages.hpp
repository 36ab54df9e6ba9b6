#pragma once
// C++ mirrors of the wire types in coflux.idl. Solvers and nodes use these; only the bus
// implementation sees the generated C types, so nothing outside msgs/ includes dds.h.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace coflux::msgs {

using Vec3 = std::array<double, 3>;

// The wire's version (docs/protocol.md, "Versions"): every Header and NodeStatus carries it, and a
// sample or node of another version is refused with both numbers.
inline constexpr uint32_t kProtocolVersion = 5;

enum class Role : int32_t { coupler = 0, fluid = 1, dem = 2 };
enum class NodeState : int32_t { starting = 0, ready = 1, stepped = 2, done = 3, error = 4 };
// checkpoint: write the state at t_k to the checkpoint folder step_<k>
// (common/h5/checkpoint_file.hpp) before anything else, then go on as with advance.
// `hello`: the coupler's greeting while it waits for the nodes. A node announces ready only once
// one reached it: Cyclone drops a reliable writer's data until the reader has its first heartbeat,
// so the first real command could otherwise wait for the writer's next one (~0.2 s, measured in
// about one run in four of bench/coupling_overhead).
enum class Command : int32_t { advance = 0, checkpoint = 1, stop = 2, hello = 3 };

const char* role_name(Role r);  // "coupler", "fluid_node", "dem_node"
const char* state_name(NodeState s);

struct Header {
  std::string run_id;
  uint64_t step = 0;
  double time = 0.0;
  uint64_t grid_hash = 0;
  uint64_t scene_hash = 0;
  uint32_t protocol_version = kProtocolVersion;
};

struct Scene {
  std::string run_id;
  std::string source;
  std::string text;
  uint64_t hash = 0;
};

struct StepCommand {
  Header header;
  double dt = 0.0;
  Command command = Command::advance;
  Vec3 momentum_source{};
};

// Cells [first, first + count) of the grid; count 0: every cell.
struct CellRange {
  uint32_t first = 0;
  uint32_t count = 0;
  bool all() const { return count == 0; }
  bool covers(const CellRange& r) const {
    return all() || (!r.all() && r.first >= first && r.first + r.count <= first + count);
  }
};

struct FluidFields {
  Header header;
  uint32_t cells = 0;
  double density = 0.0;
  double viscosity = 0.0;
  std::vector<double> velocity;           // 3 per cell
  std::vector<double> pressure_gradient;  // 3 per cell
  // Pa, the bed's, for the record (a run whose particles do not read the gradient does not send
  // it, and its plots would have none); NaN when the fluid does not measure it.
  double pressure_drop = std::numeric_limits<double>::quiet_NaN();
  // Pa, 1 per cell, every cell, for the record only: the participant strips it from the exchange's
  // sample and keeps it in the record's copy; empty when the fluid gives none.
  std::vector<double> pressure;
  // Writing: the cells the peer asked for (FieldRequest), the only ones that cross the bus.
  // Received: the cells that did; the arrays are whole-grid, NaN in the cells that were not sent.
  CellRange sent;
  // Set on receipt when the sample's span cannot be laid out on its grid: why it is refused.
  std::string malformed;
};

struct FieldRequest {
  Header header;
  CellRange cells;
};

struct ParticleFields {
  Header header;
  uint32_t cells = 0;
  std::vector<double> porosity;  // 1 per cell
  // docs/protocol.md, "The interphase momentum": per cell totals.
  std::vector<double> solid_velocity;  // 3 per cell, m/s (semi_implicit)
  std::vector<double> force_on_fluid;  // 3 per cell, N, taken explicitly
  std::vector<double> beta;            // 1 per cell, kg/s (semi_implicit)
  Vec3 force_on_particles{};
  uint32_t particle_count = 0;
  double solid_volume = 0.0;
  // Set on receipt when the sample's cell span (coflux.idl) cannot be laid out on its grid: the
  // reason validation refuses it with.
  std::string malformed;
};

struct ParticleSnapshot {
  Header header;
  uint32_t count = 0;
  // Single precision (coflux.idl says why).
  std::vector<float> position;     // 3 per particle
  std::vector<float> velocity;     // 3 per particle
  std::vector<float> diameter;     // 1 per particle
  std::vector<uint32_t> id;        // 1 per particle
  std::vector<float> spin;         // 3 per particle
  std::vector<float> fluid_force;  // 3 per particle, or none
};

// A side's momentum for one interval as its own discretization applied it (NodeStatus).
struct AppliedImpulse {
  Vec3 on_equations{};  // N s: on the fluid's solved faces, or on the particles
  Vec3 boundary{};      // N s of the particles' force a fluid boundary took
  Vec3 source{};        // N s of the coupler's hand-back the fluid applied
  Vec3 deferred{};      // N s of on_equations whose reaction reaches the fluid next interval
};

struct NodeStatus {
  std::string run_id;
  Role role = Role::coupler;
  NodeState state = NodeState::starting;
  uint64_t step = 0;
  uint64_t grid_hash = 0;
  uint64_t scene_hash = 0;
  // N s, as each side's discretization applied it this interval (docs/protocol.md, "The momentum
  // audit"): impulse on its own equations, impulse_boundary what a boundary took instead,
  // source_applied the hand-back the fluid put in.
  Vec3 impulse{};
  Vec3 impulse_boundary{};
  Vec3 source_applied{};
  Vec3 impulse_deferred{};
  uint32_t protocol_version = kProtocolVersion;
  double wall_s = 0.0;
  double solver_s = 0.0;
  // The part of solver_s that computed fields the peer's step cannot start without (the DEM's
  // fluid forces, ahead of the fluid's step in the explicit and one-way schemes).
  double exchange_solver_s = 0.0;
  std::string message;
  std::string report;
  std::string host;  // gethostname() of the node, and its process id
  int32_t pid = 0;
};

struct Balance {
  Header header;
  Vec3 impulse_particles{};
  Vec3 impulse_fluid{};
  Vec3 impulse_boundary{};
  Vec3 source_applied{};
  Vec3 impulse_deferred{};
  double rel_imbalance = 0.0;
  double tolerance = 0.0;
  Vec3 cum_impulse_particles{};
  Vec3 cum_impulse_fluid{};
  double cum_rel_imbalance = 0.0;
};

}  // namespace coflux::msgs
