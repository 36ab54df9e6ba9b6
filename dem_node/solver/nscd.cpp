#include "dem_node/solver/nscd.hpp"

#include <omp.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/scene.hpp"
#include "common/scene_keys.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(
    Key("contacts.nscd_tolerance", Kind::Double,
        "nscd: Gauss-Seidel sweeps stop when no impulse changes by more than this times the "
        "largest")
        .gt(0)
        .le(0.1)
        .or_default("1.0e-6"),
    Key("contacts.nscd_solver", Kind::String,
        "nscd: plain projected Gauss-Seidel sweeps, or the sweeps accelerated as a nonsmooth "
        "nonlinear conjugate gradient (dem_node/solver/nscd.hpp)")
        .one_of({"gauss_seidel", "nonsmooth_cg"})
        .or_default(R"("nonsmooth_cg")"),
    Key("contacts.nscd_bounce_speed", Kind::Double,
        "nscd: an unloaded contact closing slower than this is held shut instead of "
        "bounced (absent: 2 |g| h, twice what gravity gives a bead in one DEM step, so resting "
        "contacts do not chatter; 0: every impact bounces by the restitution)")
        .ge(0)
        .in("m/s"),
    Key("contacts.nscd_max_sweeps", Kind::Int,
        "nscd: most Gauss-Seidel sweeps per step (a step that needs more is counted)")
        .ge(1)
        .le(1000000)
        .or_default("1000"))

namespace coflux::dem {

namespace {
// A bead resting on others recloses, after a step in which the sweeps left its contact unloaded,
// at about the speed gravity gives it in one step, g h; bounced at e g h it leaves again, and the
// bed chatters whatever e. Twice g h is held shut; it vanishes with the step.
double bounce_speed_of(const scene::Scene& s) {
  if (s.has("contacts.nscd_bounce_speed")) return s.get_double("contacts.nscd_bounce_speed");
  const auto effects = s.get_strings("dem.effects");
  if (std::find(effects.begin(), effects.end(), "gravity") == effects.end()) return 0.0;
  const double h = s.get_double("coupling.interval") / double(s.get_int("dem.substeps"));
  return 2.0 * s.get_vec3("gravity.g").norm() * h;
}
}  // namespace

Nscd::Nscd(const scene::Scene& s, const Grid& g)
    : walls_(walls_from_scene(s, g)),
      // Rebuilt at a quarter of the skin, so pairs up to half the skin apart are always listed:
      // enough, with check_nscd_step, for every pair that can close within a substep.
      box_(PeriodicBox::from_scene(s, g)),
      list_(s.get_double("contacts.neighbour_skin"), 0.25, box_),
      list_skin_(s.get_double("contacts.neighbour_skin")),
      e_{s.get_double("contacts.restitution"), s.get_double("contacts.wall_restitution")},
      mu_{s.get_double("contacts.friction"), s.get_double("contacts.wall_friction")},
      mu_r_{s.get_double("contacts.rolling_friction"),
            s.get_double("contacts.wall_rolling_friction")},
      rolls_(mu_r_[0] > 0 || mu_r_[1] > 0),
      tolerance_(s.get_double("contacts.nscd_tolerance")),
      bounce_speed_(bounce_speed_of(s)),
      max_sweeps_(int(s.get_int("contacts.nscd_max_sweeps"))),
      conjugate_(s.get_string("contacts.nscd_solver") == "nonsmooth_cg") {}

void Nscd::relative_motion(const Contact& c, double& approach, Eigen::Vector3d& slip) const {
  const Body& bi = bodies_[c.i];
  Eigen::Vector3d v = bi.v + bi.r * bi.w.cross(c.n);
  if (c.j < kWall) {
    const Body& bj = bodies_[c.j];
    v -= bj.v - bj.r * bj.w.cross(c.n);
  }
  approach = v.dot(c.n);
  slip = v - approach * c.n;
}

Eigen::Vector3d Nscd::relative_rolling(const Contact& c) const {
  Eigen::Vector3d w = bodies_[c.i].w;
  if (c.j < kWall) w -= bodies_[c.j].w;
  return w - w.dot(c.n) * c.n;
}

void Nscd::apply_rolling(const Contact& c, const Eigen::Vector3d& dpr) {
  bodies_[c.i].w += bodies_[c.i].inv_inertia * dpr;
  if (c.j < kWall) bodies_[c.j].w -= bodies_[c.j].inv_inertia * dpr;
}

void Nscd::apply(const Contact& c, double dpn, const Eigen::Vector3d& dpt) {
  // Impulse on i: -dpn n + dpt; on j the opposite. Torques r n x dpt on both (as for the soft
  // contacts).
  const Eigen::Vector3d imp = -dpn * c.n + dpt, arm = c.n.cross(dpt);
  Body& bi = bodies_[c.i];
  bi.v += bi.inv_m * imp;
  bi.w += bi.r_over_inertia * arm;
  if (c.j >= kWall) return;
  Body& bj = bodies_[c.j];
  bj.v -= bj.inv_m * imp;
  bj.w += bj.r_over_inertia * arm;
}

void Nscd::renumber(const std::vector<uint32_t>& new_index) {
  list_.renumber(new_index);
  // The warm starts follow their contacts; a wall keeps its number.
  size_t o = 0;
  for (size_t k = 0; k < loaded_before_.size(); ++k) {
    const uint32_t i = new_index[loaded_before_[k] >> 32];
    uint32_t j = uint32_t(loaded_before_[k] & 0xffffffffu);
    if (j < kWall) j = new_index[j];
    if (i == kGone || j == kGone) continue;
    loaded_before_[o] = uint64_t(i) << 32 | j;
    if (loaded_pn_.size() == loaded_before_.size()) {
      loaded_pn_[o] = loaded_pn_[k];
      loaded_pt_[o] = loaded_pt_[k];
      loaded_pr_[o] = loaded_pr_[k];
    }
    ++o;
  }
  if (loaded_pn_.size() == loaded_before_.size()) {
    loaded_pn_.resize(o);
    loaded_pt_.resize(o);
    loaded_pr_.resize(o);
  }
  loaded_before_.resize(o);
}

void Nscd::gather(const Particles& p, double h) {
  contacts_.clear();
  rolling_.clear();
  list_.update(p);
  bodies_.resize(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    const double r = 0.5 * p.diameter[i];
    bodies_[i] = {Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]),
                  Eigen::Vector3d(p.wx[i], p.wy[i], p.wz[i]),
                  1 / p.mass[i],
                  r,
                  r / p.inertia[i],
                  1 / p.inertia[i]};
  }
  // Every listed pair within half the skin takes part (a far one only ever binds if its
  // neighbours push it shut). Newton's law for a new impact, non-penetration for the rest.
  const double reach = 0.5 * list_skin_;
  auto consider = [&](Contact c, double e, double gap, Rolling r) {
    if (gap > reach) return;
    double a;
    Eigen::Vector3d slip;
    relative_motion(c, a, slip);
    const uint64_t key = uint64_t(c.i) << 32 | c.j;
    const auto it = std::lower_bound(loaded_before_.begin(), loaded_before_.end(), key);
    const bool lasting = it != loaded_before_.end() && *it == key;
    c.target = !lasting && a > bounce_speed_ && gap - h * a <= 0 ? -e * a : gap / h;
    if (lasting && loaded_pn_.size() == loaded_before_.size()) {
      const size_t o = size_t(it - loaded_before_.begin());
      c.pn = loaded_pn_[o];
      c.pt = loaded_pt_[o] - loaded_pt_[o].dot(c.n) * c.n;  // into the pair's new tangent plane
      if (r.mu_r > 0) r.pr = loaded_pr_[o] - loaded_pr_[o].dot(c.n) * c.n;
    }
    contacts_.push_back(c);
    if (rolls_) rolling_.push_back(r);
  };
  for (size_t k = 0; k < list_.pairs(); ++k) {
    const uint32_t i = list_.first()[k], j = list_.second()[k];
    Eigen::Vector3d d(p.x[j] - p.x[i], p.y[j] - p.y[i], p.z[j] - p.z[i]);
    box_.nearest_image(d.x(), d.y(), d.z());
    const double dist = d.norm(), ri = 0.5 * p.diameter[i], rj = 0.5 * p.diameter[j];
    if (dist == 0) continue;
    Contact c{i,
              j,
              d / dist,
              0,
              1 / (1 / p.mass[i] + 1 / p.mass[j]),
              1 / (1 / p.mass[i] + ri * ri / p.inertia[i] + 1 / p.mass[j] + rj * rj / p.inertia[j]),
              mu_[0]};
    consider(c, e_[0], dist - ri - rj,
             {1 / (1 / p.inertia[i] + 1 / p.inertia[j]), ri * rj / (ri + rj), mu_r_[0]});
  }
  for (uint32_t i = 0; i < p.size(); ++i) {
    const double r = 0.5 * p.diameter[i];
    for (size_t w = 0; w < walls_.size(); ++w) {
      // Walls report overlap; a gap is minus that. Test a sphere grown by the reach.
      Eigen::Vector3d n;
      const double overlap = walls_[w].overlap(p.x[i], p.y[i], p.z[i], r + reach, n);
      if (overlap <= 0) continue;
      Contact c{i,     kWall + uint32_t(w), n,
                0,     p.mass[i],           1 / (1 / p.mass[i] + r * r / p.inertia[i]),
                mu_[1]};
      consider(c, e_[1], reach - overlap, {p.inertia[i], r, mu_r_[1]});
    }
  }
}

int Nscd::sweep_threads() const {
  return std::min(2, threads_ > 0 ? threads_ : omp_get_max_threads());
}

void Nscd::split_contacts(const Particles& p) {
  const size_t n = contacts_.size(), np = p.size();
  keys_.resize(n);
  for (size_t k = 0; k < n; ++k) keys_[k] = uint64_t(contacts_[k].i) << 32 | contacts_[k].j;
  split_ = n > kParallelContacts;
  part_ = {0, n, n, n};
  if (!split_) return;
  split_z_.resize(n);
  for (size_t k = 0; k < n; ++k) split_z_[k] = p.z[contacts_[k].i];
  std::nth_element(split_z_.begin(), split_z_.begin() + std::ptrdiff_t(n / 2), split_z_.end());
  const double split = split_z_[n / 2];
  // The beads below first, then those above, each in their own order.
  size_t below = 0;
  for (size_t i = 0; i < np; ++i) below += p.z[i] < split;
  slot_.resize(np);
  split_bodies_.resize(np);
  for (size_t i = 0, lo = 0, hi = below; i < np; ++i) {
    slot_[i] = uint32_t(p.z[i] < split ? lo++ : hi++);
    split_bodies_[slot_[i]] = bodies_[i];
  }
  bodies_.swap(split_bodies_);
  auto side = [&](const Contact& c) {  // 0 below, 1 above, 2 across
    const int a = p.z[c.i] < split ? 0 : 1;
    if (c.j >= kWall) return a;
    return (p.z[c.j] < split ? 0 : 1) == a ? a : 2;
  };
  size_t count[3] = {0, 0, 0};
  for (const Contact& c : contacts_) ++count[side(c)];
  size_t at[3] = {0, count[0], count[0] + count[1]};
  split_contacts_.resize(n);
  split_keys_.resize(n);
  if (rolls_) split_rolling_.resize(n);
  for (size_t k = 0; k < n; ++k) {
    Contact c = contacts_[k];
    const size_t o = at[side(c)]++;
    c.i = slot_[c.i];
    if (c.j < kWall) c.j = slot_[c.j];
    split_contacts_[o] = c;
    split_keys_[o] = keys_[k];
    if (rolls_) split_rolling_[o] = rolling_[k];
  }
  contacts_.swap(split_contacts_);
  keys_.swap(split_keys_);
  if (rolls_) rolling_.swap(split_rolling_);
  part_ = {0, count[0], count[0] + count[1], n};
}

void Nscd::apply_impulses(Particles& p, double h) {
  gather(p, h);
  split_contacts(p);
  contacts_now_ = contacts_.size();
  contacts_found_ += contacts_.size();
  sweeps_last_ = 0;
  residual_last_ = 0;
  ++counters_.calls;
  counters_.particle_evaluations += p.size();
  if (contacts_.empty()) {
    loaded_before_.clear();
    loaded_pn_.clear();
    loaded_pt_.clear();
    loaded_pr_.clear();
    return;
  }
  for (size_t k = 0; k < contacts_.size(); ++k) {  // the warm start
    const Contact& c = contacts_[k];
    if (c.pn <= 0) continue;
    apply(c, c.pn, c.pt);
    if (rolls_ && rolling_[k].mu_r > 0) apply_rolling(c, rolling_[k].pr);
  }
  if (conjugate_) directions_.assign(contacts_.size(), Direction{});
  if (conjugate_ && rolls_) rolling_directions_.assign(contacts_.size(), RollingDirection{});
  double previous2 = 0;
  for (int k = 1; k <= max_sweeps_; ++k) {
    double change = 0, largest = 0, change2 = 0;
    sweep(change, largest, change2);
    if (conjugate_) conjugate(change2, previous2);
    sweeps_last_ = k;
    residual_last_ = largest > 0 ? change / largest : 0.0;
    if (residual_last_ <= tolerance_) break;
  }
  for (size_t i = 0; i < p.size(); ++i) {
    const Body& b = bodies_[split_ ? slot_[i] : i];
    p.vx[i] = b.v.x(), p.vy[i] = b.v.y(), p.vz[i] = b.v.z();
    p.wx[i] = b.w.x(), p.wy[i] = b.w.y(), p.wz[i] = b.w.z();
  }
  sweeps_total_ += uint64_t(sweeps_last_);
  order_.clear();
  for (uint32_t k = 0; k < contacts_.size(); ++k)
    if (contacts_[k].pn > 0) order_.push_back(k);
  auto key_of = [&](uint32_t k) { return keys_[k]; };
  std::sort(order_.begin(), order_.end(),
            [&](uint32_t a, uint32_t b) { return key_of(a) < key_of(b); });
  loaded_now_.resize(order_.size());
  pn_now_.resize(order_.size());
  pt_now_.resize(order_.size());
  pr_now_.resize(order_.size());
  for (size_t o = 0; o < order_.size(); ++o) {
    loaded_now_[o] = key_of(order_[o]);
    pn_now_[o] = contacts_[order_[o]].pn;
    pt_now_[o] = contacts_[order_[o]].pt;
    pr_now_[o] = rolls_ ? rolling_[order_[o]].pr : Eigen::Vector3d::Zero();
  }
  loaded_before_.swap(loaded_now_);
  loaded_pn_.swap(pn_now_);
  loaded_pt_.swap(pt_now_);
  loaded_pr_.swap(pr_now_);
  if (residual_last_ > tolerance_) ++unconverged_;
}

namespace {

// Cuts a tangential impulse to Coulomb's disc |P_t| <= limit; returns its length before the cut.
// Compared squared, so that a sticking contact does not wait for the root (a sweep is one chain of
// dependent updates, bead after bead).
double cut_to_disc(Eigen::Vector3d& pt, double limit) {
  const double norm2 = pt.squaredNorm(), norm = std::sqrt(norm2);
  if (norm2 > limit * limit) pt *= limit / norm;
  return norm;
}

}  // namespace

void Nscd::sweep(double& change, double& largest, double& change2) {
  if (!split_) return sweep_range(0, contacts_.size(), change, largest, change2);
  // Below and above at once, each with its own figures, added in a fixed order; then across.
  double c[3] = {0, 0, 0}, l[3] = {0, 0, 0}, c2[3] = {0, 0, 0};
#pragma omp parallel for schedule(static, 1) num_threads(sweep_threads())
  for (int part = 0; part < 2; ++part)
    sweep_range(part_[size_t(part)], part_[size_t(part) + 1], c[part], l[part], c2[part]);
  sweep_range(part_[2], part_[3], c[2], l[2], c2[2]);
  change = std::max({c[0], c[1], c[2]});
  largest = std::max({l[0], l[1], l[2]});
  change2 = c2[0] + c2[1] + c2[2];
}

void Nscd::sweep_range(size_t begin, size_t end, double& change_out, double& largest_out,
                       double& change2_out) {
  // Summed in locals: two threads' figures side by side in memory would share a cache line.
  double change = change_out, largest = largest_out, change2 = change2_out;
  for (size_t k = begin; k < end; ++k) {
    Contact& c = contacts_[k];
    double a;
    Eigen::Vector3d slip;
    relative_motion(c, a, slip);
    // Normal: the impulse that brings a^+ + e a^- to zero, or none if the contact opens.
    const double pn = std::max(0.0, c.pn + (a - c.target) * c.mn);
    const double dpn = pn - c.pn;
    // Tangential: the impulse that stops the slip, cut to Coulomb's disc |P_t| <= mu P_n. The
    // slip after the normal update is unchanged (the operator is diagonal).
    Eigen::Vector3d pt = c.pt - slip * c.mt;
    const double limit = c.mu * pn, norm = cut_to_disc(pt, limit);
    const Eigen::Vector3d dpt = pt - c.pt;
    apply(c, dpn, dpt);
    c.pn = pn;
    c.pt = pt;
    double moved = std::abs(dpn) + dpt.norm();
    change2 += dpn * dpn + dpt.squaredNorm();
    if (rolls_ && rolling_[k].mu_r > 0) {
      // Rolling: the angular impulse that stops the relative rolling, cut to |M| <= mu_r r_eff P_n.
      Rolling& r = rolling_[k];
      Eigen::Vector3d pr = r.pr - relative_rolling(c) * r.mr;
      cut_to_disc(pr, r.mu_r * r.reff * pn);
      const Eigen::Vector3d dpr = pr - r.pr;
      apply_rolling(c, dpr);
      r.pr = pr;
      const double as_impulse = dpr.norm() / r.reff;
      moved += as_impulse;
      change2 += as_impulse * as_impulse;
      if (conjugate_) rolling_directions_[k].step = dpr;
    }
    change = std::max(change, moved);
    largest = std::max(largest, pn + std::min(norm, limit));
    if (conjugate_) directions_[k].step_n = dpn, directions_[k].step_t = dpt;
  }
  change_out = change, largest_out = largest, change2_out = change2;
}

void Nscd::conjugate(double change2, double& previous2) {
  // The sweep's change is minus the gradient of the nonsmooth CG; beta by Fletcher-Reeves.
  const double beta = previous2 > 0 ? change2 / previous2 : 0.0;  // 0 after the first sweep
  previous2 = change2;
  if (beta > 1) {  // the sweeps are not in a descent along the old direction: restart
    for (Direction& d : directions_) d.dir_n = 0, d.dir_t.setZero();
    for (RollingDirection& d : rolling_directions_) d.dir.setZero();
    return;
  }
  if (!split_) return conjugate_range(0, contacts_.size(), beta);
#pragma omp parallel for schedule(static, 1) num_threads(sweep_threads())
  for (int part = 0; part < 2; ++part)
    conjugate_range(part_[size_t(part)], part_[size_t(part) + 1], beta);
  conjugate_range(part_[2], part_[3], beta);
}

void Nscd::conjugate_range(size_t begin, size_t end, double beta) {
  for (size_t k = begin; k < end; ++k) {
    Contact& c = contacts_[k];
    Direction& d = directions_[k];
    if (beta > 0) {
      // Along the direction, then back into the cone: every impulse stays admissible.
      const double pn = std::max(0.0, c.pn + beta * d.dir_n);
      Eigen::Vector3d pt = c.pt + beta * d.dir_t;
      cut_to_disc(pt, c.mu * pn);
      apply(c, pn - c.pn, pt - c.pt);
      c.pn = pn;
      c.pt = pt;
      if (rolls_ && rolling_[k].mu_r > 0) {
        Rolling& r = rolling_[k];
        Eigen::Vector3d pr = r.pr + beta * rolling_directions_[k].dir;
        cut_to_disc(pr, r.mu_r * r.reff * pn);
        apply_rolling(c, pr - r.pr);
        r.pr = pr;
      }
    }
    d.dir_n = beta * d.dir_n + d.step_n;
    d.dir_t = beta * d.dir_t + d.step_t;
    if (rolls_) {
      RollingDirection& rd = rolling_directions_[k];
      rd.dir = beta * rd.dir + rd.step;
    }
  }
}

nlohmann::json Nscd::counters_json() const {
  return {{"calls", counters_.calls},
          {"particle_evaluations", counters_.particle_evaluations},
          {"model", "nscd"},
          {"walls", walls_.size()},
          {"neighbour_rebuilds", list_.rebuilds()},
          {"listed_pairs", list_.pairs()},
          {"contacts", contacts_now_},
          {"contacts_found", contacts_found_},
          {"sweeps", sweeps_last_},
          {"sweeps_total", sweeps_total_},
          {"residual", residual_last_},
          {"unconverged_steps", unconverged_}};
}

void check_nscd_step(const scene::Scene& s) {
  const double h = s.get_double("coupling.interval") / double(s.get_int("dem.substeps"));
  const double v = s.get_double("contacts.max_impact_speed"),
               skin = s.get_double("contacts.neighbour_skin");
  if (skin < 2 * h * v) {
    std::ostringstream m;
    m.precision(4);
    m << "NSCD sees only pairs within half the skin, so the skin must be at least 2 h v = "
      << 2 * h * v << " m for the DEM step h = coupling.interval / dem.substeps = " << h
      << " s and contacts.max_impact_speed = " << v << " m/s; got " << skin << " m";
    s.fail("contacts.neighbour_skin", m.str());
  }
}

}  // namespace coflux::dem
