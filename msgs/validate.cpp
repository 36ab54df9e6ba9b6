#include "msgs/validate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace coflux::msgs {

namespace {

// `from`, `to`: the values that must be finite (a FluidFields sample carries only some cells).
template <class Real>
std::string check_array(const char* name, const std::vector<Real>& v, size_t expected_len,
                        size_t from = 0, size_t to = SIZE_MAX) {
  if (v.size() != expected_len)
    return std::string(name) + " has " + std::to_string(v.size()) + " values, expected " +
           std::to_string(expected_len);
  for (size_t i = from; i < std::min(to, v.size()); ++i)
    if (!std::isfinite(v[i]))
      return std::string(name) + "[" + std::to_string(i) + "] is not finite (" +
             std::to_string(v[i]) + ")";
  return {};
}

std::string check_finite3(const char* name, const Vec3& v) {
  for (double x : v)
    if (!std::isfinite(x)) return std::string(name) + " is not finite";
  return {};
}

// An optional array is as long as the grid asks when the scene's exchange carries it, and empty
// when it does not (common/exchanged_fields.hpp).
std::string check_optional(const char* name, const std::vector<double>& v, size_t len, bool carried,
                           size_t from = 0, size_t to = SIZE_MAX) {
  if (carried || v.empty()) return check_array(name, v, carried ? len : 0, from, to);
  return std::string(name) + " has " + std::to_string(v.size()) +
         " values, expected none (this scene's exchange does not carry it)";
}

}  // namespace

std::string version_mismatch(uint32_t theirs) {
  if (theirs == kProtocolVersion) return {};
  return "protocol version " + std::to_string(theirs) + " (this side speaks " +
         std::to_string(kProtocolVersion) + ")";
}

std::string check(const Header& h, const Expected& e) {
  if (h.run_id != e.run_id)
    return "foreign run id '" + h.run_id + "' (this run is '" + e.run_id + "')";
  if (auto v = version_mismatch(h.protocol_version); !v.empty()) return v;
  if (h.step < e.step)
    return "stale step " + std::to_string(h.step) + " (expected " + std::to_string(e.step) + ")";
  if (h.step > e.step)
    return "step " + std::to_string(h.step) + " from the future (expected " +
           std::to_string(e.step) + ")";
  if (h.grid_hash != e.grid_hash) return "grid hash differs from this node's grid";
  if (!std::isfinite(h.time)) return "time is not finite";
  return {};
}

// The fields checks look at the sample itself (run id, shape, finiteness) before its step, so
// that the reason given for a malformed sample does not depend on when it arrived.
std::string check(const FluidFields& m, const Expected& e) {
  if (m.header.run_id != e.run_id) return check(m.header, e);
  if (m.cells != e.cells)
    return "cells = " + std::to_string(m.cells) + ", the grid has " + std::to_string(e.cells);
  if (!(std::isfinite(m.density) && m.density > 0)) return "fluid density is not a positive number";
  if (!(std::isfinite(m.viscosity) && m.viscosity > 0))
    return "fluid viscosity is not a positive number";
  if (std::isinf(m.pressure_drop)) return "pressure_drop is infinite";  // NaN: not measured
  if (!m.malformed.empty()) return m.malformed;
  auto range = [](const CellRange& r) {
    return r.all() ? std::string("every cell")
                   : "cells [" + std::to_string(r.first) + ", " +
                         std::to_string(uint64_t{r.first} + r.count) + ")";
  };
  if (!m.sent.covers(e.needed))
    return "carries " + range(m.sent) + ", the particles need " + range(e.needed);
  const size_t from = m.sent.all() ? 0 : 3 * size_t{m.sent.first},
               to = m.sent.all() ? SIZE_MAX : from + 3 * size_t{m.sent.count};
  if (auto r = check_array("velocity", m.velocity, 3 * size_t{e.cells}, from, to); !r.empty())
    return r;
  if (auto r = check_optional("pressure_gradient", m.pressure_gradient, 3 * size_t{e.cells},
                              e.fields.pressure_gradient, from, to);
      !r.empty())
    return r;
  if (!m.pressure.empty())
    if (auto r = check_array("pressure", m.pressure, e.cells); !r.empty()) return r;
  return check(m.header, e);
}

std::string check(const FieldRequest& m, const Expected& e) {
  if (auto r = check(m.header, e); !r.empty()) return r;
  if (m.cells.all() || uint64_t{m.cells.first} + m.cells.count > e.cells)
    return "cells [" + std::to_string(m.cells.first) + ", " +
           std::to_string(uint64_t{m.cells.first} + m.cells.count) + ") are not a span of the " +
           std::to_string(e.cells) + " cells";
  return {};
}

std::string check(const ParticleFields& m, const Expected& e) {
  if (m.header.run_id != e.run_id) return check(m.header, e);
  if (m.cells != e.cells)
    return "cells = " + std::to_string(m.cells) + ", the grid has " + std::to_string(e.cells);
  if (!m.malformed.empty()) return m.malformed;
  if (auto r = check_array("porosity", m.porosity, e.cells); !r.empty()) return r;
  for (size_t i = 0; i < m.porosity.size(); ++i)
    if (m.porosity[i] < 0.0 || m.porosity[i] > 1.0)
      return "porosity[" + std::to_string(i) + "] = " + std::to_string(m.porosity[i]) +
             " is outside [0, 1]";
  if (auto r = check_optional("solid_velocity", m.solid_velocity, 3 * size_t{e.cells},
                              e.fields.implicit_drag);
      !r.empty())
    return r;
  if (auto r = check_array("force_on_fluid", m.force_on_fluid, 3 * size_t{e.cells}); !r.empty())
    return r;
  if (auto r = check_optional("beta", m.beta, e.cells, e.fields.implicit_drag); !r.empty())
    return r;
  if (auto r = check_finite3("force_on_particles", m.force_on_particles); !r.empty()) return r;
  if (!(std::isfinite(m.solid_volume) && m.solid_volume >= 0))
    return "solid volume is not a non-negative number";
  return check(m.header, e);
}

std::string check(const ParticleSnapshot& m, const Expected& e, uint32_t particles) {
  if (auto r = check(m.header, e); !r.empty()) return r;
  if (m.count != particles)
    return "count = " + std::to_string(m.count) + ", expected " + std::to_string(particles) +
           " particles";
  if (auto r = check_array("position", m.position, 3 * size_t{particles}); !r.empty()) return r;
  if (auto r = check_array("velocity", m.velocity, 3 * size_t{particles}); !r.empty()) return r;
  if (auto r = check_array("diameter", m.diameter, particles); !r.empty()) return r;
  for (size_t i = 0; i < m.diameter.size(); ++i)
    if (!(m.diameter[i] > 0)) return "diameter[" + std::to_string(i) + "] is not positive";
  if (m.id.size() != particles)
    return "id has " + std::to_string(m.id.size()) + " values, expected " +
           std::to_string(particles);
  if (auto r = check_array("spin", m.spin, 3 * size_t{particles}); !r.empty()) return r;
  if (!m.fluid_force.empty())
    if (auto r = check_array("fluid_force", m.fluid_force, 3 * size_t{particles}); !r.empty())
      return r;
  return {};
}

std::string check(const StepCommand& m, const Expected& e) {
  if (m.header.run_id != e.run_id) return "foreign run id '" + m.header.run_id + "'";
  if (auto v = version_mismatch(m.header.protocol_version); !v.empty()) return v;
  if (m.header.step < e.step) return "stale step " + std::to_string(m.header.step);
  if (!(std::isfinite(m.dt) && m.dt > 0)) return "interval dt is not a positive number";
  if (m.command != Command::advance && m.command != Command::checkpoint &&
      m.command != Command::stop && m.command != Command::hello)
    return "unknown command " + std::to_string(int(m.command));
  if (auto r = check_finite3("momentum_source", m.momentum_source); !r.empty()) return r;
  return {};
}

}  // namespace coflux::msgs
