#include "coupler/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "common/column_cells.hpp"
#include "common/exchanged_fields.hpp"
#include "coupler/record_layout.hpp"
#include "coupler/xdmf_writer.hpp"

namespace coflux::coupler {

namespace {
std::vector<double> v3(const msgs::Vec3& a) { return {a[0], a[1], a[2]}; }
}  // namespace

namespace {
h5::Compression deflate_if(bool yes) {
  return yes ? h5::Compression::deflate : h5::Compression::none;
}

// Every step stays in run.h5 (and output.vtk_every writes any cadence); ParaView and meshio get
// an animation of at most this many frames.
constexpr uint64_t kMaxXdmfFrames = 200;

const char* const kParticleSets[] = {"/particles/position", "/particles/velocity",
                                     "/particles/diameter", "/particles/count",
                                     "/particles/step",     "/particles/time"};
}  // namespace

Recorder::Recorder(const std::string& out_dir, const scene::Scene& scene, const Grid& grid,
                   const std::string& run_id, const StateBlock* resume)
    : out_dir_(out_dir),
      path_((std::filesystem::path(out_dir) / "run.h5").string()),
      grid_(grid),
      every_(uint64_t(scene.get_int("output.record_every"))),
      inserted_beads_(scene.has("insertion.count") ? uint64_t(scene.get_int("insertion.count"))
                                                   : 0),
      bead_size_(scene.has("particles.diameter") ? scene.get_double("particles.diameter") : 0.0),
      cadence_(RecordCadence::from_scene(scene)),
      compression_(deflate_if(scene.get_string("output.compression") == "all")),
      skip_empty_(scene.get_string("output.compression") != "none"),
      file_(resume ? h5::File::open_write(path_) : h5::File::create(path_)) {
  {
    const uint64_t base =
        cadence_.snapshots > 0 ? cadence_.snapshots : std::max<uint64_t>(1, every_);
    const auto steps = uint64_t(
        std::llround(scene.get_double("scene.duration") / scene.get_double("coupling.interval")));
    const uint64_t frames = (steps + base - 1) / base;  // steps 0 to steps - 1
    frame_every_ = base * ((frames + kMaxXdmfFrames - 1) / kMaxXdmfFrames);
  }
  if (scene.get_int("output.vtk_every") > 0) {
    std::vector<double> share;
    if (const auto column = ColumnCells::from_scene(scene, grid)) {
      share.resize(grid.cells());
      for (size_t i = 0; i < share.size(); ++i) share[i] = column->open_share(i);
    }
    vtk_.emplace(out_dir, scene, grid, std::move(share));
  }
  if (resume) {
    reopen(scene, run_id, *resume);
    return;
  }
  h5::Group& root = file_.root();
  root.set_attribute("format", std::string(record::kFormat));
  root.set_attribute("run_id", run_id);
  root.set_attribute("scheme", scene.get_string("coupling.scheme"));
  root.set_attribute("record_every", std::vector<uint64_t>{every_});
  root.set_attribute("snapshot_every", std::vector<uint64_t>{cadence_.snapshots});

  h5::Group sc = root.create_group("scene");
  sc.set_attribute("canonical", scene.canonical_text());
  sc.set_attribute("original", scene.original_text());
  sc.set_attribute("source", scene.source_name());
  sc.set_attribute("hash", std::vector<uint64_t>{scene.hash()});

  h5::Group g = root.create_group("grid");
  g.set_attribute("lo", std::vector<double>{grid.lo.x(), grid.lo.y(), grid.lo.z()});
  g.set_attribute("hi", std::vector<double>{grid.hi.x(), grid.hi.y(), grid.hi.z()});
  g.set_attribute("cells", std::vector<uint64_t>{uint64_t(grid.n[0]), uint64_t(grid.n[1]),
                                                 uint64_t(grid.n[2])});
  g.set_attribute("hash", std::vector<uint64_t>{grid.hash()});
  if (grid.stretched())  // face coordinates per axis, m (domain.core_*)
    for (int a = 0; a < 3; ++a)
      g.set_attribute(std::string(1, char('x' + a)) + "_faces", grid.faces[size_t(a)]);

  // The column's mask: the share of each cell the fluid and the beads may fill (0 outside the
  // column), so that a reader tells the wall from water of porosity 1.
  if (const auto column = ColumnCells::from_scene(scene, grid)) {
    std::vector<double> share(grid.cells());
    for (size_t i = 0; i < share.size(); ++i) share[i] = column->open_share(i);
    g.write_array("open_share", share);
    open_share_ = true;
  }

  {  // the fields' mesh for run.xdmf, once (coupler/xdmf_writer.hpp)
    h5::Group x = root.create_group("xdmf");
    write_xdmf_mesh(x, grid);
    x.create_group("steps");
  }

  const uint64_t c = grid.cells();
  h5::Group steps = root.create_group("steps");
  sets_.emplace("/steps/step", steps.create_rows_u64("step", {}));
  sets_.emplace("/steps/time", steps.create_rows_double("time", {}));
  h5::Group fields = root.create_group("fields");
  h5::Group fl = fields.create_group("fluid");
  sets_.emplace("/fields/fluid/velocity", fl.create_rows_double("velocity", {c, 3}, compression_));
  // The optional arrays only when the run's exchange carries them (common/exchanged_fields.hpp).
  const ExchangedFields x = exchanged_fields(scene);
  if (x.pressure_gradient)
    sets_.emplace("/fields/fluid/pressure_gradient",
                  fl.create_rows_double("pressure_gradient", {c, 3}, compression_));
  sets_.emplace("/fields/fluid/density", fl.create_rows_double("density", {}));
  sets_.emplace("/fields/fluid/viscosity", fl.create_rows_double("viscosity", {}));
  sets_.emplace("/fields/fluid/pressure_drop", fl.create_rows_double("pressure_drop", {}));
  h5::Group pf = fields.create_group("particles");
  sets_.emplace("/fields/particles/porosity",
                pf.create_rows_double("porosity", {c}, compression_, empty(1.0)));
  if (x.implicit_drag)
    sets_.emplace("/fields/particles/solid_velocity",
                  pf.create_rows_double("solid_velocity", {c, 3}, compression_, empty(0.0)));
  sets_.emplace("/fields/particles/force_on_fluid",
                pf.create_rows_double("force_on_fluid", {c, 3}, compression_, empty(0.0)));
  if (x.implicit_drag)
    sets_.emplace("/fields/particles/beta",
                  pf.create_rows_double("beta", {c}, compression_, empty(0.0)));
  sets_.emplace("/fields/particles/force_on_particles",
                pf.create_rows_double("force_on_particles", {3}));
  sets_.emplace("/fields/particles/particle_count", pf.create_rows_u64("particle_count", {}));
  sets_.emplace("/fields/particles/solid_volume", pf.create_rows_double("solid_volume", {}));
  root.create_group("particles");
  h5::Group b = root.create_group("balance");
  sets_.emplace("/balance/step", b.create_rows_u64("step", {}));
  sets_.emplace("/balance/time", b.create_rows_double("time", {}));
  for (const char* n : {"impulse_particles", "impulse_fluid", "impulse_boundary", "source_applied",
                        "impulse_deferred", "cum_impulse_particles", "cum_impulse_fluid"})
    sets_.emplace(std::string("/balance/") + n, b.create_rows_double(n, {3}));
  sets_.emplace("/balance/rel_imbalance", b.create_rows_double("rel_imbalance", {}));
  sets_.emplace("/balance/cum_rel_imbalance", b.create_rows_double("cum_rel_imbalance", {}));
  file_.flush();
}

void Recorder::reopen(const scene::Scene& scene, const std::string& run_id,
                      const StateBlock& resume) {
  h5::Group& root = file_.root();
  if (root.string_attribute("format") != record::kFormat)
    throw h5::Error(path_ + ": not a coflux run record (" + record::kFormat + ")");
  if (root.open_group("scene").u64_attribute("hash").at(0) != scene.hash())
    throw h5::Error(path_ + ": recorded for another scene than the checkpoint's");
  // Every dataset the checkpoint counted, cut back to that length (rows written after the
  // checkpoint by the run that stopped are written again by this one).
  const std::string prefix = "record.rows.";
  for (const auto& [key, rows] : resume.counts) {
    if (key.rfind(prefix, 0) != 0) continue;
    std::string path = key.substr(prefix.size() - 1);  // ".fields:fluid:velocity"
    path[0] = '/';
    std::replace(path.begin(), path.end(), ':', '/');
    h5::Dataset d = root.open_dataset(path.substr(1));  // HDF5 follows the relative path
    if (d.rows() < rows.at(0))
      throw h5::Error(path_ + ": " + path + " has " + std::to_string(d.rows()) +
                      " rows, fewer than the checkpoint's " + std::to_string(rows.at(0)));
    d.truncate(rows.at(0));
    sets_.emplace(path, std::move(d));
  }
  if (!sets_.count("/steps/step") || !sets_.count("/balance/step"))
    throw h5::Error(path_ + ": the checkpoint does not describe this record");
  particles_recorded_ = sets_.count(kParticleSets[0]) > 0;
  if (particles_recorded_) {
    particle_count_ = sets_.at(kParticleSets[0]).row_shape().at(0);
    recorded_counts_ = sets_.at("/particles/count").read_all_u64();
    particle_times_ = sets_.at("/particles/time").read_all_double();
  }
  recorded_times_ = sets_.at("/steps/time").read_all_double();
  const auto steps = sets_.at("/steps/step").read_all_u64();
  for (size_t row = 0; row < steps.size(); ++row)
    if (steps[row] % frame_every_ == 0) frame_rows_.push_back(row);
  std::string resumed = root.has_attribute("resumed") ? root.string_attribute("resumed") : "";
  resumed +=
      "step " + std::to_string(sets_.at("/balance/step").rows()) + " by run " + run_id + "\n";
  root.set_attribute("resumed", resumed);
  file_.flush();
}

void Recorder::save_state(StateBlock& s) const {
  // A checkpoint's array names are HDF5 dataset names, so no '/':
  // "record.rows.fields:fluid:velocity".
  for (const auto& [path, d] : sets_) {
    std::string name = path.substr(1);
    std::replace(name.begin(), name.end(), '/', ':');
    s.put_count("record.rows." + name, d.rows());
  }
}

h5::Dataset& Recorder::set(const std::string& path) {
  auto it = sets_.find(path);
  if (it == sets_.end()) throw h5::Error(path_ + ": no dataset " + path + " in the record");
  return it->second;
}

void Recorder::create_particle_sets(uint64_t n, double bead_size, bool fluid_force) {
  h5::Group p = file_.root().open_group("particles");
  // Single precision, as they cross the bus (msgs/coflux.idl says why).
  sets_.emplace(kParticleSets[0], p.create_rows_float("position", {n, 3}, compression_));
  sets_.emplace(kParticleSets[1], p.create_rows_float("velocity", {n, 3}, compression_));
  sets_.emplace(kParticleSets[2],
                p.create_rows_float("diameter", {n}, compression_, empty(bead_size)));
  sets_.emplace(kParticleSets[3], p.create_rows_u64("count", {1}));
  sets_.emplace(kParticleSets[4], p.create_rows_u64("step", {}));
  sets_.emplace(kParticleSets[5], p.create_rows_double("time", {}));
  sets_.emplace("/particles/id", p.create_rows_u64("id", {n}));
  sets_.emplace("/particles/spin", p.create_rows_float("spin", {n, 3}, compression_));
  if (fluid_force)
    sets_.emplace("/particles/fluid_force",
                  p.create_rows_float("fluid_force", {n, 3}, compression_));
  particle_count_ = n;
}

void Recorder::add_fields(const msgs::FluidFields& f, const msgs::ParticleFields& p,
                          const msgs::ParticleSnapshot* snap) {
  set("/fields/fluid/velocity").append(f.velocity);
  if (!f.pressure_gradient.empty())
    set("/fields/fluid/pressure_gradient").append(f.pressure_gradient);
  add_pressure(f.pressure);
  set("/fields/fluid/density").append(f.density);
  set("/fields/fluid/viscosity").append(f.viscosity);
  set("/fields/fluid/pressure_drop").append(f.pressure_drop);
  set("/fields/particles/porosity").append(p.porosity);
  if (!p.solid_velocity.empty()) set("/fields/particles/solid_velocity").append(p.solid_velocity);
  set("/fields/particles/force_on_fluid").append(p.force_on_fluid);
  if (!p.beta.empty()) set("/fields/particles/beta").append(p.beta);
  set("/fields/particles/force_on_particles").append(v3(p.force_on_particles));
  set("/fields/particles/particle_count").append(uint64_t(p.particle_count));
  set("/fields/particles/solid_volume").append(p.solid_volume);
  // A scene whose insertion adds beads records its snapshots from the first, empty or not, so that
  // the rows are sized when the record starts.
  if (snap && (snap->count > 0 || inserted_beads_ > 0)) {
    // Rows are as wide as the first snapshot and every bead the insertion adds after it
    // (particles are removed at outlets, added only by the insertion). A row of fewer particles
    // holds them first and NaN after; /particles/count says how many.
    if (!particles_recorded_)
      create_particle_sets(snap->count + inserted_beads_,
                           snap->count > 0 ? snap->diameter.at(0) : bead_size_,
                           !snap->fluid_force.empty());
    if (snap->count > particle_count_)
      throw h5::Error(path_ + ": the particle count grew from " + std::to_string(particle_count_) +
                      " to " + std::to_string(snap->count) + "; the record's rows hold " +
                      std::to_string(particle_count_));
    auto padded = [&](const std::vector<float>& v, size_t per) -> const std::vector<float>& {
      if (snap->count == particle_count_) return v;
      pad_ = v;
      pad_.resize(per * particle_count_, std::numeric_limits<float>::quiet_NaN());
      return pad_;
    };
    set("/particles/position").append(padded(snap->position, 3));
    set("/particles/velocity").append(padded(snap->velocity, 3));
    set("/particles/diameter").append(padded(snap->diameter, 1));
    if (sets_.count("/particles/id")) {  // records written before protocol 4 have none
      ids_.assign(snap->id.begin(), snap->id.end());
      ids_.resize(particle_count_, std::numeric_limits<uint64_t>::max());
      set("/particles/id").append(ids_);
      set("/particles/spin").append(padded(snap->spin, 3));
    }
    if (sets_.count("/particles/fluid_force")) {
      if (snap->fluid_force.size() != 3 * size_t(snap->count))
        throw h5::Error(path_ + ": a snapshot without the fluid forces the record's first had");
      set("/particles/fluid_force").append(padded(snap->fluid_force, 3));
    }
    set("/particles/count").append(uint64_t(snap->count));
    set("/particles/time").append(snap->header.time);
    set("/particles/step").append(uint64_t(snap->header.step));
    recorded_counts_.push_back(snap->count);
    particle_times_.push_back(snap->header.time);
    particles_recorded_ = true;
  }
  if (vtk_ && vtk_->writes(f.header.step)) vtk_->write(f, p, snap);
  if (f.header.step % frame_every_ == 0) {
    frame_rows_.push_back(set("/steps/step").rows());
    add_views(frame_rows_.back());
  }
  set("/steps/time").append(f.header.time);
  set("/steps/step").append(uint64_t(f.header.step));  // last: a row counts once this is written
  recorded_times_.push_back(f.header.time);
}

void Recorder::add_pressure(const std::vector<double>& pressure) {
  const char* const path = "/fields/fluid/pressure";
  const bool recorded = sets_.count(path) > 0;
  if (pressure.empty() && !recorded) return;
  if (!recorded) {
    // A fluid that gives its pressure from some step on: the rows before it are NaN, so that row
    // k is still step k's.
    h5::Group fl = file_.root().open_group("fields").open_group("fluid");
    sets_.emplace(path, fl.create_rows_double("pressure", {grid_.cells()}, compression_));
    nan_row_.assign(grid_.cells(), std::numeric_limits<double>::quiet_NaN());
    h5::Group views = file_.root().open_group("xdmf").open_group("steps");
    for (uint64_t k = 0; k < set("/steps/step").rows(); ++k) {
      set(path).append(nan_row_);
      const std::string row = std::to_string(k);
      if (views.has(row)) views.open_group(row).create_row_view("pressure", set(path), k);
    }
  }
  if (pressure.empty()) {
    nan_row_.assign(grid_.cells(), std::numeric_limits<double>::quiet_NaN());
    set(path).append(nan_row_);
  } else {
    set(path).append(pressure);
  }
}

void Recorder::add_balance(const msgs::Balance& b) {
  set("/balance/time").append(b.header.time);
  set("/balance/impulse_particles").append(v3(b.impulse_particles));
  set("/balance/impulse_fluid").append(v3(b.impulse_fluid));
  set("/balance/impulse_boundary").append(v3(b.impulse_boundary));
  set("/balance/source_applied").append(v3(b.source_applied));
  set("/balance/impulse_deferred").append(v3(b.impulse_deferred));
  set("/balance/cum_impulse_particles").append(v3(b.cum_impulse_particles));
  set("/balance/cum_impulse_fluid").append(v3(b.cum_impulse_fluid));
  set("/balance/rel_imbalance").append(b.rel_imbalance);
  set("/balance/cum_rel_imbalance").append(b.cum_rel_imbalance);
  set("/balance/step").append(uint64_t(b.header.step));
  file_.flush();
  // Everything above is in the file now. A reader of a killed run trusts these counts, not the
  // datasets' extents: HDF5 may write an extent (metadata) before the chunk it grew into.
  file_.root().set_attribute("complete_rows",
                             std::vector<uint64_t>{uint64_t(set("/steps/step").rows()),
                                                   uint64_t(set("/balance/step").rows())});
  file_.flush();
}

void Recorder::add_views(uint64_t row) {
  h5::Group& root = file_.root();
  if (!root.has("xdmf")) {  // a record begun before run.xdmf took its mesh from run.h5
    h5::Group x = root.create_group("xdmf");
    write_xdmf_mesh(x, grid_);
    x.create_group("steps");
  }
  h5::Group views = root.open_group("xdmf").open_group("steps");
  const std::string name = std::to_string(row);
  if (views.has(name)) return;  // a resumed run keeps those of the steps before its checkpoint
  h5::Group step = views.create_group(name);
  for (const auto& f : xdmf_fields(xdmf_flags())) step.create_row_view(f.name, set(f.path), row);
}

XdmfRecord Recorder::xdmf_flags() const {
  XdmfRecord r;
  r.h5_name = "run.h5";
  r.pressure_gradient = sets_.count("/fields/fluid/pressure_gradient") > 0;
  r.pressure = sets_.count("/fields/fluid/pressure") > 0;
  r.implicit_drag = sets_.count("/fields/particles/beta") > 0;
  r.open_share = open_share_;
  r.particle_ids = sets_.count("/particles/id") > 0;
  r.particle_fluid_force = sets_.count("/particles/fluid_force") > 0;
  return r;
}

void Recorder::write_xdmf() {
  XdmfRecord r = xdmf_flags();
  r.grid = grid_;
  r.times = recorded_times_;
  r.particles = particles_recorded_ ? particle_count_ : 0;
  r.particle_counts = recorded_counts_;
  r.particle_times = particle_times_;
  if (particles_recorded_) r.particle_precision = int(sets_.at(kParticleSets[0]).value_bytes());
  r.field_rows = frame_rows_;
  file_.flush();
  write_xdmf_file((std::filesystem::path(out_dir_) / "run.xdmf").string(), r);
}

}  // namespace coflux::coupler
