#include "dem_node/solver/checkpoint.hpp"

#include <spdlog/spdlog.h>

#include <array>

#include "common/h5/checkpoint_file.hpp"
#include "common/state_block.hpp"
#include "dem_node/solver/contacts.hpp"
#include "dem_node/solver/neighbour_list.hpp"
#include "dem_node/solver/nscd.hpp"

namespace coflux::dem {

void NeighbourList::save_state(StateBlock& s, const std::string& p) const {
  s.put_count(p + "rebuilds", rebuilds_);
  s.put(p + "x0", x0_);
  s.put(p + "y0", y0_);
  s.put(p + "z0", z0_);
  s.put(p + "keys", keys_);
  s.put_vec3s(p + "shear", shear_);
}

void NeighbourList::load_state(const StateBlock& s, const std::string& p) {
  rebuilds_ = s.count(p + "rebuilds");
  x0_ = s.reals_of(p + "x0");
  y0_ = s.reals_of(p + "y0", x0_.size());
  z0_ = s.reals_of(p + "z0", x0_.size());
  keys_ = s.counts_of(p + "keys");
  shear_ = s.vec3s(p + "shear");
  if (shear_.size() != keys_.size())
    throw StateError("checkpoint: " + p + "shear and " + p + "keys differ in length");
  first_.resize(keys_.size());
  second_.resize(keys_.size());
  for (size_t k = 0; k < keys_.size(); ++k) {
    first_[k] = uint32_t(keys_[k] >> 32);
    second_[k] = uint32_t(keys_[k] & 0xffffffffu);
  }
}

void Effect::save_state(StateBlock& s, const std::string& p) const {
  s.put_count(p + "calls", counters_.calls);
  s.put_count(p + "particle_evaluations", counters_.particle_evaluations);
}

void Effect::load_state(const StateBlock& s, const std::string& p) {
  counters_.calls = s.count(p + "calls");
  counters_.particle_evaluations = s.count(p + "particle_evaluations");
}

void Contacts::save_state(StateBlock& s, const std::string& p) const {
  Effect::save_state(s, p);
  list_.save_state(s, p + "list.");
  s.put_vec3s(p + "wall_shear", wall_shear_);
  s.put(p + "found", std::vector<uint64_t>{contacts_found_, wall_contacts_found_, pairs_checked_,
                                           contacts_now_, wall_contacts_now_});
}

void Contacts::load_state(const StateBlock& s, const std::string& p) {
  Effect::load_state(s, p);
  list_.load_state(s, p + "list.");
  wall_shear_ = s.vec3s(p + "wall_shear");
  const auto& f = s.counts_of(p + "found");
  if (f.size() != 5) throw StateError("checkpoint: " + p + "found has the wrong length");
  contacts_found_ = f[0], wall_contacts_found_ = f[1], pairs_checked_ = f[2], contacts_now_ = f[3],
  wall_contacts_now_ = f[4];
  indexed_rebuild_ = ~uint64_t{0};  // the loaded list is new: index its pairs before the next use
}

void Nscd::save_state(StateBlock& s, const std::string& p) const {
  Effect::save_state(s, p);
  list_.save_state(s, p + "list.");
  // Which contacts carried an impulse decides Newton's law or non-penetration in the next substep.
  s.put(p + "loaded_before", loaded_before_);
  s.put(p + "loaded_pn", loaded_pn_);  // the warm start of the next step's sweeps
  s.put_vec3s(p + "loaded_pt", loaded_pt_);
  s.put_vec3s(p + "loaded_pr", loaded_pr_);
  s.put(p + "found", std::vector<uint64_t>{contacts_now_, contacts_found_, sweeps_total_,
                                           unconverged_, uint64_t(sweeps_last_)});
  s.put_real(p + "residual_last", residual_last_);
}

void Nscd::load_state(const StateBlock& s, const std::string& p) {
  Effect::load_state(s, p);
  list_.load_state(s, p + "list.");
  loaded_before_ = s.counts_of(p + "loaded_before");
  loaded_pn_ = s.reals_of(p + "loaded_pn", loaded_before_.size());
  loaded_pt_ = s.vec3s(p + "loaded_pt");
  loaded_pr_ = s.vec3s(p + "loaded_pr");
  if (loaded_pt_.size() != loaded_before_.size() || loaded_pr_.size() != loaded_before_.size())
    throw StateError("checkpoint: " + p + "loaded_pt and loaded_pr must have one row per contact");
  const auto& f = s.counts_of(p + "found");
  if (f.size() != 5) throw StateError("checkpoint: " + p + "found has the wrong length");
  contacts_now_ = f[0], contacts_found_ = f[1], sweeps_total_ = f[2], unconverged_ = f[3],
  sweeps_last_ = int(f[4]);
  residual_last_ = s.real(p + "residual_last");
}

namespace {
// The particle arrays by name, the same list for saving and restoring.
template <class P>
auto particle_arrays(P& p) {
  return std::array{std::pair{"x", &p.x},
                    std::pair{"y", &p.y},
                    std::pair{"z", &p.z},
                    std::pair{"vx", &p.vx},
                    std::pair{"vy", &p.vy},
                    std::pair{"vz", &p.vz},
                    std::pair{"wx", &p.wx},
                    std::pair{"wy", &p.wy},
                    std::pair{"wz", &p.wz},
                    std::pair{"diameter", &p.diameter},
                    std::pair{"mass", &p.mass},
                    std::pair{"volume", &p.volume},
                    std::pair{"inertia", &p.inertia}};
}
}  // namespace

void DemSolver::save_state(StateBlock& s) const {
  // The whole bed when this solver holds a part of it (set_whole_bed): a resumed run's parts are
  // the other integrator's to hand over again.
  const Particles& bed = whole_ ? *whole_ : p_;
  for (const auto& [name, v] : particle_arrays(bed)) s.put(std::string("particles.") + name, *v);
  s.put("particles.id", std::vector<uint64_t>(bed.id.begin(), bed.id.end()));
  s.put_real("solver.time", t_);
  s.put_count("solver.removed", removed_);
  s.put_real("solver.removed_volume", removed_volume_);
  if (insertion_) insertion_->save_state(s);
  if (!vm_rx_.empty()) {
    s.put("solver.vm_reaction_x", vm_rx_);
    s.put("solver.vm_reaction_y", vm_ry_);
    s.put("solver.vm_reaction_z", vm_rz_);
  }
  if (!drag_rx_.empty()) {
    s.put("solver.drag_reaction_x", drag_rx_);
    s.put("solver.drag_reaction_y", drag_ry_);
    s.put("solver.drag_reaction_z", drag_rz_);
  }
  s.put("solver.counters",
        std::vector<uint64_t>{intervals_, substeps_done_, porosity_clamps_, porosity_clamps_last_});
  // Effects by position and name: the scene (same hash) builds the same list in the same order.
  for (size_t i = 0; i < effects_.size(); ++i)
    effects_[i]->save_state(s, "effects." + std::to_string(i) + "." + effects_[i]->name() + ".");
  bed_.save_state(s);
}

void DemSolver::load_state(const StateBlock& s) {
  // The scene's particles and those the insertion added, less those removed at the outlets
  // before the checkpoint; get_into refuses a checkpoint of another count.
  removed_ = s.counts_of("solver.removed").at(0);
  removed_volume_ = s.real("solver.removed_volume");
  if (insertion_) insertion_->load_state(s);
  const uint64_t added = insertion_ ? insertion_->inserted() : 0;
  if (removed_ > initial_count_ + added)
    throw StateError("checkpoint: more particles removed than the scene has");
  p_.resize(initial_count_ + added - removed_);
  for (const auto& [name, v] : particle_arrays(p_))
    s.get_into(std::string("particles.") + name, *v);
  const auto& ids = s.counts_of("particles.id");
  if (ids.size() != p_.size()) throw StateError("checkpoint: particles.id has the wrong length");
  for (size_t i = 0; i < ids.size(); ++i) p_.id[i] = uint32_t(ids[i]);
  if (!vm_rx_.empty()) {
    for (auto* v : {&vm_rx_, &vm_ry_, &vm_rz_}) v->assign(p_.size(), 0.0);
    s.get_into("solver.vm_reaction_x", vm_rx_);
    s.get_into("solver.vm_reaction_y", vm_ry_);
    s.get_into("solver.vm_reaction_z", vm_rz_);
  }
  if (!drag_rx_.empty()) {
    for (auto* v : {&drag_rx_, &drag_ry_, &drag_rz_}) v->assign(p_.size(), 0.0);
    s.get_into("solver.drag_reaction_x", drag_rx_);
    s.get_into("solver.drag_reaction_y", drag_ry_);
    s.get_into("solver.drag_reaction_z", drag_rz_);
  }
  size_particle_arrays();
  t_ = s.real("solver.time");
  const auto& c = s.counts_of("solver.counters");
  if (c.size() != 4) throw StateError("checkpoint: solver.counters has the wrong length");
  intervals_ = c[0], substeps_done_ = c[1], porosity_clamps_ = c[2], porosity_clamps_last_ = c[3];
  for (size_t i = 0; i < effects_.size(); ++i)
    effects_[i]->load_state(s, "effects." + std::to_string(i) + "." + effects_[i]->name() + ".");
  if (!bed_.load_state(s))
    spdlog::warn(
        "the checkpoint holds no samples of the bed's figures (written before checkpoints "
        "kept them): metrics.bed_height and bed_porosity average only the steps after "
        "the resume");
  coupled_ = false;
  prepared_ = false;
}

std::string write_checkpoint(const std::string& step_dir, const scene::Scene& scene,
                             const Grid& grid, const std::string& run_id, uint64_t step,
                             double time, const DemSolver& solver) {
  StateBlock s;
  solver.save_state(s);
  return checkpoint::write(
      step_dir, {"dem", step, time, scene.hash(), grid.hash(), scene.canonical_text(), run_id}, s);
}

uint64_t restore_checkpoint(const std::string& step_dir, const scene::Scene& scene,
                            const Grid& grid, DemSolver& solver) {
  const std::string file = checkpoint::file_in(step_dir, "dem");
  const auto c = checkpoint::read(file);
  checkpoint::check_matches(file, c.header, "dem", scene.hash(), grid.hash());
  try {
    solver.load_state(c.state);
  } catch (const StateError& e) {
    throw StateError(file + ": " + e.what());
  }
  return c.header.step;
}

}  // namespace coflux::dem
