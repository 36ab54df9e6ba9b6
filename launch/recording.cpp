#include "launch/recording.hpp"

#include <algorithm>
#include <limits>

#include "coupler/record_layout.hpp"

namespace coflux::launch {

namespace {
msgs::Vec3 to3(const std::vector<double>& v) { return {v.at(0), v.at(1), v.at(2)}; }
}  // namespace

Recording::Recording(const std::string& path) : path_(path), file_(h5::File::open_read(path)) {
  const std::string format = file_.root().string_attribute("format");
  if (format != record::kFormat)
    throw h5::Error(path + ": record format '" + format + "', this build reads '" +
                    record::kFormat + "'");
}

std::string Recording::scene_text() const {
  return file_.root().open_group("scene").string_attribute("canonical");
}
uint64_t Recording::scene_hash() const {
  return file_.root().open_group("scene").u64_attribute("hash").at(0);
}
std::string Recording::scheme() const { return file_.root().string_attribute("scheme"); }
uint64_t Recording::record_every() const {
  return file_.root().u64_attribute("record_every").at(0);
}
uint64_t Recording::grid_hash() const {
  return file_.root().open_group("grid").u64_attribute("hash").at(0);
}
// A killed run's datasets may run ahead of their data (HDF5 can write a grown extent before the
// chunk it grew into); the root attribute complete_rows counts the rows flushed whole.
uint64_t Recording::complete_rows(size_t which, uint64_t extent) const {
  if (!file_.root().has_attribute("complete_rows")) return extent;
  return std::min(extent, file_.root().u64_attribute("complete_rows").at(which));
}
uint64_t Recording::rows() const {
  return complete_rows(0, file_.root().open_group("steps").open_dataset("step").rows());
}
uint64_t Recording::balance_rows() const {
  return complete_rows(1, file_.root().open_group("balance").open_dataset("step").rows());
}
bool Recording::has_particles() const {
  return file_.root().open_group("particles").has("position");
}

void Recording::read_step(uint64_t row, msgs::Header& h) const {
  const h5::Group steps = file_.root().open_group("steps");
  std::vector<uint64_t> step;
  std::vector<double> time;
  steps.open_dataset("step").read_row(row, step);
  steps.open_dataset("time").read_row(row, time);
  h.step = step.at(0);
  h.time = time.at(0);
}

namespace {
void read_if_recorded(const h5::Group& g, const char* name, uint64_t row,
                      std::vector<double>& out) {
  if (g.has(name))
    g.open_dataset(name).read_row(row, out);
  else
    out.clear();
}
}  // namespace

void Recording::fluid(uint64_t row, msgs::FluidFields& out) const {
  const h5::Group f = file_.root().open_group("fields").open_group("fluid");
  std::vector<double> scalar;
  read_step(row, out.header);
  f.open_dataset("velocity").read_row(row, out.velocity);
  // Arrays the run's exchange left out (common/exchanged_fields.hpp) are not in the record.
  read_if_recorded(f, "pressure_gradient", row, out.pressure_gradient);
  read_if_recorded(f, "pressure", row, out.pressure);  // the record's alone: replayed into its copy
  out.cells = uint32_t(out.velocity.size() / 3);
  f.open_dataset("density").read_row(row, scalar);
  out.density = scalar.at(0);
  f.open_dataset("viscosity").read_row(row, scalar);
  out.viscosity = scalar.at(0);
  out.pressure_drop = std::numeric_limits<double>::quiet_NaN();  // a record older than the set
  if (f.has("pressure_drop")) {
    f.open_dataset("pressure_drop").read_row(row, scalar);
    out.pressure_drop = scalar.at(0);
  }
}

void Recording::particle_fields(uint64_t row, msgs::ParticleFields& out) const {
  const h5::Group p = file_.root().open_group("fields").open_group("particles");
  std::vector<uint64_t> u;
  std::vector<double> v;
  read_step(row, out.header);
  p.open_dataset("porosity").read_row(row, out.porosity);
  out.cells = uint32_t(out.porosity.size());
  read_if_recorded(p, "solid_velocity", row, out.solid_velocity);
  p.open_dataset("force_on_fluid").read_row(row, out.force_on_fluid);
  read_if_recorded(p, "beta", row, out.beta);
  p.open_dataset("force_on_particles").read_row(row, v);
  out.force_on_particles = to3(v);
  p.open_dataset("particle_count").read_row(row, u);
  out.particle_count = uint32_t(u.at(0));
  p.open_dataset("solid_volume").read_row(row, v);
  out.solid_volume = v.at(0);
}

bool Recording::snapshot_of_step(uint64_t step, msgs::ParticleSnapshot& out) const {
  if (!has_particles()) return false;
  const h5::Group p = file_.root().open_group("particles");
  // A record written before the snapshots had their own cadence holds one per recorded step.
  const std::vector<uint64_t> steps =
      p.has("step") ? p.open_dataset("step").read_all_u64()
                    : file_.root().open_group("steps").open_dataset("step").read_all_u64();
  const auto at = std::lower_bound(steps.begin(), steps.end(), step);
  if (at == steps.end() || *at != step) return false;
  snapshot(uint64_t(at - steps.begin()), out);
  out.header.step = step;
  return true;
}

void Recording::snapshot(uint64_t row, msgs::ParticleSnapshot& out) const {
  const h5::Group p = file_.root().open_group("particles");
  read_step(row, out.header);
  p.open_dataset("position").read_row(row, out.position);
  p.open_dataset("velocity").read_row(row, out.velocity);
  p.open_dataset("diameter").read_row(row, out.diameter);
  out.count = uint32_t(out.diameter.size());
  // Records of protocol 4 have each bead's id and spin (and its fluid force from dem_node); an
  // older record's beads are in their first order and are given no spin.
  if (p.has("id")) {
    std::vector<uint64_t> ids;
    p.open_dataset("id").read_row(row, ids);
    out.id.assign(ids.begin(), ids.end());
    p.open_dataset("spin").read_row(row, out.spin);
  } else {
    out.id.resize(out.count);
    for (uint32_t i = 0; i < out.count; ++i) out.id[i] = i;
    out.spin.assign(3 * size_t(out.count), 0.0f);
  }
  if (p.has("fluid_force"))
    p.open_dataset("fluid_force").read_row(row, out.fluid_force);
  else
    out.fluid_force.clear();
}

msgs::Vec3 Recording::balance_row(const char* name, uint64_t step) const {
  std::vector<double> v;
  file_.root().open_group("balance").open_dataset(name).read_row(step, v);
  return to3(v);
}

msgs::AppliedImpulse Recording::impulse_fluid(uint64_t step) const {
  return {balance_row("impulse_fluid", step), balance_row("impulse_boundary", step),
          balance_row("source_applied", step)};
}

msgs::AppliedImpulse Recording::impulse_particles(uint64_t step) const {
  return {balance_row("impulse_particles", step), {}, {}, balance_row("impulse_deferred", step)};
}

}  // namespace coflux::launch
