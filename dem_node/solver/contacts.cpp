// Contact forces every substep. For a pair (i, j) with unit normal n from i to j and overlap
// delta = r_i + r_j - |x_j - x_i| > 0, the contact points move with
//   v_rel = (v_i + w_i x r_i n) - (v_j - w_j x r_j n),
// the model gives the force F on i (-F on j), and the torques are r_i n x F_t on i and r_j n x F_t
// on j (F_t the tangential part of F). A wall is a body at rest of infinite mass and radius.
//
// Rolling friction, when the scene asks for it, is the constant directional torque of Ai et al.
// (2011, model A): M_i = -mu_r r_eff F_n w_r / |w_r| on i and -M_i on j, with w_r = w_i - w_j less
// its twist about n, and F_n the compressive normal force. A sphere rolling on a plane then slows
// at 5/7 mu_r g. A constant torque would overshoot a rolling speed near zero and chatter about it,
// so one substep's torque is capped: at most it stops the share 1/(z_i + z_j) of the relative
// rolling, |M| h (1/I_i + 1/I_j) <= |w_r| / (z_i + z_j), z the touching contacts (pairs and walls)
// of each particle; on a wall, |M| h / I_i <= |w_r| / z_i. Near rest the cap is a damper, and the
// share keeps the sum of a particle's dampers stable: were each contact to stop the whole relative
// rolling, a bead with z contacts would turn w into (1 - z) w each substep, a chatter at the
// step's Nyquist frequency that grows until mu_r r F_n bounds it (a settled bed then never comes
// to rest). Rolling at speed the cap is far above mu_r r F_n and changes nothing.
#include "dem_node/solver/contacts.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "common/bead_sizes.hpp"
#include "common/scene.hpp"

namespace coflux::dem {

// Below this many pairs (or particles, for the walls) a pass runs on one thread: a pass costs
// about 30 ns per pair, so this keeps each parallel region near half a millisecond of work, far
// above the fork-join cost (a few microseconds on idle cores, much more on a loaded machine).
constexpr size_t kParallelFrom = 16384;

double restitution_beta(double e) {
  if (e <= 0) return -1.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

Contacts::Contacts(const scene::Scene& s, const Grid& g)
    : model_(ContactModelRegistry::instance().make(s.get_string("contacts.model"), s)),
      walls_(walls_from_scene(s, g)),
      box_(PeriodicBox::from_scene(s, g)),
      list_(s.get_double("contacts.neighbour_skin"), 0.5, box_),
      rolling_mu_(s.get_double("contacts.rolling_friction")),
      wall_rolling_mu_(s.get_double("contacts.wall_rolling_friction")) {}

namespace {
// The rolling-friction torque on a body with relative angular velocity w (already without its
// twist) pressed with normal force fn, capped so that it at most stops the share 1/share_of of the
// relative rolling within h (inv_inertia: 1/I_i + 1/I_j, or 1/I_i on a wall).
Eigen::Vector3d rolling_torque(const Eigen::Vector3d& w, double mu_r, double r_eff, double fn,
                               double h, double inv_inertia, uint32_t share_of) {
  const double speed = w.norm();
  if (speed == 0.0 || fn <= 0.0) return Eigen::Vector3d::Zero();
  const double m = std::min(mu_r * r_eff * fn, speed / (h * inv_inertia * double(share_of)));
  return (-m / speed) * w;
}
}  // namespace

void Contacts::rolling_torques(const Particles& p, size_t begin, size_t end, double h) {
  const uint32_t* first = list_.first().data();
  const uint32_t* second = list_.second().data();
  for (size_t k = begin; k < end; ++k) {
    prx_[k] = pry_[k] = prz_[k] = 0.0;
    const PairResult& q = pair_[k];
    if (q.fx == 0.0 && q.fy == 0.0 && q.fz == 0.0) continue;  // apart
    const uint32_t i = first[k], j = second[k];
    double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
    if (box_.any()) box_.nearest_image(dx, dy, dz);
    const Eigen::Vector3d n = Eigen::Vector3d(dx, dy, dz).normalized();
    const double fn = -(q.fx * n.x() + q.fy * n.y() + q.fz * n.z());  // pushes i away
    Eigen::Vector3d w(p.wx[i] - p.wx[j], p.wy[i] - p.wy[j], p.wz[i] - p.wz[j]);
    w -= w.dot(n) * n;
    const double ri = 0.5 * p.diameter[i], rj = 0.5 * p.diameter[j];
    const Eigen::Vector3d m = rolling_torque(w, rolling_mu_, ri * rj / (ri + rj), fn, h,
                                             1.0 / p.inertia[i] + 1.0 / p.inertia[j],
                                             coordination_[i] + coordination_[j]);
    prx_[k] = m.x(), pry_[k] = m.y(), prz_[k] = m.z();
  }
}

void Contacts::count_coordination(const Particles& p) {
  const size_t n = p.size(), nw = walls_.size();
  coordination_.resize(n);
  auto count = [&](size_t i) {
    uint32_t z = 0;
    for (uint32_t e = incident_start_[i]; e < incident_start_[i + 1]; ++e) {
      const uint32_t k = incident_[e] >> 1;
      z += pair_[k].fx != 0.0 || pair_[k].fy != 0.0 || pair_[k].fz != 0.0;
    }
    const double r = 0.5 * p.diameter[i];
    Eigen::Vector3d nrm;
    for (size_t w = 0; w < nw; ++w) z += walls_[w].overlap(p.x[i], p.y[i], p.z[i], r, nrm) > 0;
    coordination_[i] = z;
  };
  if (n > kParallelFrom / 4) {
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; ++i) count(i);
  } else {
    for (size_t i = 0; i < n; ++i) count(i);
  }
}

void Contacts::index_pairs(size_t n) {
  const size_t np = list_.pairs();
  const auto& first = list_.first();
  const auto& second = list_.second();
  incident_start_.assign(n + 1, 0);
  for (size_t k = 0; k < np; ++k) ++incident_start_[first[k] + 1], ++incident_start_[second[k] + 1];
  for (size_t i = 0; i < n; ++i) incident_start_[i + 1] += incident_start_[i];
  incident_.resize(2 * np);
  // Filled in ascending k, so each particle's pairs come in the list's order.
  std::vector<uint32_t> fill(incident_start_.begin(), incident_start_.end() - 1);
  for (size_t k = 0; k < np; ++k) {
    incident_[fill[first[k]]++] = uint32_t(k << 1);
    incident_[fill[second[k]]++] = uint32_t(k << 1 | 1);
  }
  indexed_rebuild_ = list_.rebuilds();
}

void Contacts::renumber(const std::vector<uint32_t>& new_index) {
  list_.renumber(new_index);
  if (!walls_.empty()) compact(wall_shear_, new_index, walls_.size());
  indexed_rebuild_ = planned_rebuild_ = UINT64_MAX;  // both are by particle: build them anew
}

void Contacts::plan_scatter(size_t n, size_t threads) {
  const size_t np = list_.pairs();
  const auto& first = list_.first();
  const auto& second = list_.second();
  // Ranges of particles with about the same number of pairs each (the list is sorted by first).
  range_start_.assign(threads + 1, uint32_t(n));
  block_start_.assign(threads + 1, uint32_t(np));
  range_start_[0] = block_start_[0] = 0;
  for (size_t t = 1; t < threads; ++t) {
    const uint32_t s = np > 0 ? std::max(first[np * t / threads], range_start_[t - 1]) : 0;
    range_start_[t] = s;
    block_start_[t] = uint32_t(std::lower_bound(first.begin(), first.end(), s) - first.begin());
  }
  deferred_.assign(np, 0);
  crossing_.clear();
  from_below_start_.assign(threads + 1, 0);
  for (size_t t = 0; t < threads; ++t)
    for (uint32_t k = block_start_[t]; k < block_start_[t + 1]; ++k)
      if (second[k] >= range_start_[t + 1]) {
        deferred_[k] = 1;
        crossing_.push_back(k);
      }
  // The crossing pairs again, grouped by the range of their second, each group ascending in k.
  auto range_of = [&](uint32_t i) {
    return size_t(std::upper_bound(range_start_.begin(), range_start_.end() - 1, i) -
                  range_start_.begin()) -
           1;
  };
  for (uint32_t k : crossing_) ++from_below_start_[range_of(second[k]) + 1];
  for (size_t t = 0; t < threads; ++t) from_below_start_[t + 1] += from_below_start_[t];
  from_below_.resize(crossing_.size());
  std::vector<uint32_t> fill(from_below_start_.begin(), from_below_start_.end() - 1);
  for (uint32_t k : crossing_) from_below_[fill[range_of(second[k])]++] = k;
  planned_rebuild_ = list_.rebuilds();
  planned_threads_ = threads;
}

// Without rolling friction, the pass adds each pair's force to its two particles as it goes. Each
// particle must receive its pairs in ascending k whatever the thread count, for the same bits.
// Particle i's pairs in k order are: those with a first below i's range (crossing from below),
// those inside its range, then those with a second above it (crossing to above), because the
// list is sorted by (first, second). So with the particles cut into one range per thread,
//   1. the crossing pairs are computed first, into pair_, shared out among the threads;
//   2. each thread then adds to its range the crossing pairs from below, and passes over its own
//      block of pairs (first in its range) in k order, scattering the pairs inside its range and
//      adding the stored crossing ones to their first.
// Each thread writes only its own range's particles: no races, and on one thread nothing crosses.
uint64_t Contacts::scatter_pairs(const Particles& p, Forces& f, double h, size_t threads) {
  const size_t n = p.size();
  if (planned_rebuild_ != list_.rebuilds() || planned_threads_ != threads ||
      deferred_.size() != list_.pairs() || range_start_.back() != n)
    plan_scatter(n, threads);
  const ContactModel& model = *model_;
  PairPass pass{list_.first().data(), list_.second().data(), list_.shear().data(), pair_.data(),
                box_.any() ? &box_ : nullptr};
  if (threads == 1) {
    pass.scatter = &f;
    return model.pair_forces(p, pass, 0, list_.pairs(), h);
  }
  uint64_t touching = 0;
  const size_t nc = crossing_.size();
#pragma omp parallel reduction(+ : touching)
  {
    const size_t id = size_t(omp_get_thread_num()), nt = size_t(omp_get_num_threads());
    PairPass crossing = pass;
    crossing.index = crossing_.data();
    for (size_t t = id; t < threads; t += nt)
      touching += model.pair_forces(p, crossing, nc * t / threads, nc * (t + 1) / threads, h);
#pragma omp barrier
    PairPass own = pass;
    own.scatter = &f;
    own.deferred = deferred_.data();
    const uint32_t* second = list_.second().data();
    for (size_t t = id; t < threads; t += nt) {
      for (uint32_t e = from_below_start_[t]; e < from_below_start_[t + 1]; ++e) {
        const uint32_t k = from_below_[e], j = second[k];
        const PairResult& r = pair_[k];
        const double rj = 0.5 * p.diameter[j];
        f.fx[j] -= r.fx, f.fy[j] -= r.fy, f.fz[j] -= r.fz;
        f.tx[j] += rj * r.mx, f.ty[j] += rj * r.my, f.tz[j] += rj * r.mz;
      }
      touching += model.pair_forces(p, own, block_start_[t], block_start_[t + 1], h);
    }
  }
  return touching;
}

void Contacts::add_contact_force(const Particles& p, Forces& f, double h) {
  const size_t n = p.size();
  list_.update(p);
  const size_t np = list_.pairs();
  if (pair_.size() != np) pair_.resize(np);
  const ContactModel& model = *model_;
  const bool rolling = rolling_mu_ > 0;
  // Rolling friction needs every pair's force before any torque (the cap counts each particle's
  // contacts): it keeps the per-pair results and a gather per particle.
  const bool scatter = !rolling && wall_rolling_mu_ == 0;
  // A parallel region costs more than a small system's whole pass: only large ones fork.
  const size_t threads = np > kParallelFrom ? size_t(omp_get_max_threads()) : 1;

  uint64_t touching = 0;
  if (scatter) {
    touching = scatter_pairs(p, f, h, threads);
  } else {
    if (indexed_rebuild_ != list_.rebuilds() || incident_start_.size() != n + 1 ||
        incident_.size() != 2 * np) {
      index_pairs(n);
      if (rolling_mu_ > 0)
        for (auto* v : {&prx_, &pry_, &prz_}) v->resize(np);
    }
    const PairPass pass{list_.first().data(), list_.second().data(), list_.shear().data(),
                        pair_.data(), box_.any() ? &box_ : nullptr};
    if (threads > 1) {
#pragma omp parallel reduction(+ : touching)
      {
        const size_t t = size_t(omp_get_thread_num()), nt = size_t(omp_get_num_threads());
        touching += model.pair_forces(p, pass, np * t / nt, np * (t + 1) / nt, h);
      }
    } else {
      touching = model.pair_forces(p, pass, 0, np, h);
    }
    count_coordination(p);
    if (rolling) {
      if (threads > 1) {
#pragma omp parallel
        {
          const size_t t = size_t(omp_get_thread_num()), nt = size_t(omp_get_num_threads());
          rolling_torques(p, np * t / nt, np * (t + 1) / nt, h);
        }
      } else {
        rolling_torques(p, 0, np, h);
      }
    }
  }

  // Each particle sums its own pairs (unless the pass scattered them), then its walls: one pass
  // over the particles, no races.
  const size_t nw = walls_.size();
  if (nw > 0) wall_shear_.resize(n * nw, Eigen::Vector3d::Zero());
  const uint32_t* inc = incident_.data();
  const uint32_t* inc_start = incident_start_.data();
  auto gather = [&](size_t i) {
    const double r = 0.5 * p.diameter[i];
    double fx = f.fx[i], fy = f.fy[i], fz = f.fz[i], tx = f.tx[i], ty = f.ty[i], tz = f.tz[i];
    const uint32_t e_begin = scatter ? 0 : inc_start[i], e_end = scatter ? 0 : inc_start[i + 1];
    for (uint32_t e = e_begin; e < e_end; ++e) {
      const uint32_t k = inc[e] >> 1;
      const PairResult& q = pair_[k];
      if (inc[e] & 1) {  // the pair's second: the opposite force
        fx -= q.fx, fy -= q.fy, fz -= q.fz;
        if (rolling) tx -= prx_[k], ty -= pry_[k], tz -= prz_[k];
      } else {
        fx += q.fx, fy += q.fy, fz += q.fz;
        if (rolling) tx += prx_[k], ty += pry_[k], tz += prz_[k];
      }
      tx += r * q.mx, ty += r * q.my, tz += r * q.mz;
    }
    uint64_t touching_here = 0;
    for (size_t w = 0; w < nw; ++w) {
      Eigen::Vector3d nrm;
      const double overlap = walls_[w].overlap(p.x[i], p.y[i], p.z[i], r, nrm);
      Eigen::Vector3d& sh = wall_shear_[i * nw + w];
      if (overlap <= 0) {
        sh.setZero();
        continue;
      }
      ++touching_here;
      const Eigen::Vector3d wi(p.wx[i], p.wy[i], p.wz[i]);
      const Eigen::Vector3d v_rel = Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]) + r * wi.cross(nrm);
      const Eigen::Vector3d F =
          model.force({overlap, nrm, v_rel, r, p.mass[i]}, Pair::kWall, sh, h);
      Eigen::Vector3d M = r * nrm.cross(F - F.dot(nrm) * nrm);
      if (wall_rolling_mu_ > 0) {
        const Eigen::Vector3d w = wi - wi.dot(nrm) * nrm;
        M += rolling_torque(w, wall_rolling_mu_, r, -F.dot(nrm), h, 1.0 / p.inertia[i],
                            coordination_[i]);
      }
      fx += F.x(), fy += F.y(), fz += F.z();
      tx += M.x(), ty += M.y(), tz += M.z();
    }
    f.fx[i] = fx, f.fy[i] = fy, f.fz[i] = fz;
    f.tx[i] = tx, f.ty[i] = ty, f.tz[i] = tz;
    return touching_here;
  };
  uint64_t wall_touching = 0;
  if (n > kParallelFrom / 4) {  // a particle's gather visits its half-dozen pairs
#pragma omp parallel for schedule(static) reduction(+ : wall_touching)
    for (size_t i = 0; i < n; ++i) wall_touching += gather(i);
  } else {
    for (size_t i = 0; i < n; ++i) wall_touching += gather(i);
  }
  ++counters_.calls;
  counters_.particle_evaluations += n;
  pairs_checked_ += np;
  contacts_now_ = touching;
  wall_contacts_now_ = wall_touching;
  contacts_found_ += touching;
  wall_contacts_found_ += wall_touching;
}

nlohmann::json Contacts::counters_json() const {
  return {{"calls", counters_.calls},
          {"particle_evaluations", counters_.particle_evaluations},
          {"model", model_->name()},
          {"walls", walls_.size()},
          {"neighbour_rebuilds", list_.rebuilds()},
          {"listed_pairs", list_.pairs()},
          {"pairs_checked", pairs_checked_},
          {"contacts", contacts_now_},
          {"wall_contacts", wall_contacts_now_},
          {"contacts_found", contacts_found_},
          {"wall_contacts_found", wall_contacts_found_}};
}

void check_contact_step(const scene::Scene& s) {
  const std::string name = s.get_string("contacts.model");
  if (name == "none") return;
  const auto model = ContactModelRegistry::instance().make(name, s);
  // The shortest collisions: the pair of two particles (m/2, r/2) and a particle on a wall (m, r),
  // at the highest impact speed the scene declares, of the smallest beads: a pair's contact time
  // grows with its effective radius and mass, which the smallest pair has least of.
  const double r = 0.5 * BeadSizes::from_scene(s).smallest();
  const double m = s.get_double("particles.density") * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double v = s.get_double("contacts.max_impact_speed");
  const double tc = std::min(model->contact_time(0.5 * r, 0.5 * m, v, Pair::kParticle),
                             model->contact_time(r, m, v, Pair::kWall));
  const double h = s.get_double("coupling.interval") / double(s.get_int("dem.substeps"));
  const double limit = kMaxStepFraction * tc;
  if (h > limit) {
    std::ostringstream msg;
    msg.precision(4);
    msg << "the DEM step coupling.interval / dem.substeps = " << h << " s is above the " << name
        << " stability limit " << limit << " s (" << kMaxStepFraction << " of the contact time "
        << tc << " s at contacts.max_impact_speed = " << v << " m/s); use dem.substeps >= "
        << int64_t(std::ceil(s.get_double("coupling.interval") / limit));
    s.fail("dem.substeps", msg.str());
  }
}

}  // namespace coflux::dem
