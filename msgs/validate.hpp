#pragma once
// Checks every received sample before a node uses it (docs/protocol.md: "Nodes reject a sample with
// the wrong run id, step, grid hash, array length or a non-finite value, and say why"). Each check
// returns an empty string for a good sample and the reason otherwise.
#include <cstdint>
#include <string>

#include "common/exchanged_fields.hpp"
#include "msgs/messages.hpp"

namespace coflux::msgs {

struct Expected {
  std::string run_id;
  uint64_t step = 0;
  uint64_t grid_hash = 0;
  uint32_t cells = 0;
  ExchangedFields fields;  // the optional arrays: full when carried, empty when not
  // The cells a FluidFields sample must carry: those the DEM asked for (FieldRequest), or all.
  CellRange needed;
};

// Empty when `theirs` is this build's kProtocolVersion, else why a peer of it is refused.
std::string version_mismatch(uint32_t theirs);
std::string check(const Header& h, const Expected& e);
std::string check(const FluidFields& m, const Expected& e);
std::string check(const ParticleFields& m, const Expected& e);
std::string check(const StepCommand& m, const Expected& e);
// A request names a span inside the grid; Expected::cells is the grid's.
std::string check(const FieldRequest& m, const Expected& e);
// `particles` is the count the snapshot must have (the DEM's particle count); Expected::cells is
// not used.
std::string check(const ParticleSnapshot& m, const Expected& e, uint32_t particles);

}  // namespace coflux::msgs
