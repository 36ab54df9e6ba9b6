#include "dem_node/solver/insertion.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <unordered_map>

#include "common/bead_sizes.hpp"
#include "common/scene.hpp"
#include "common/state_block.hpp"

namespace coflux::dem {

namespace {

std::string region_name(size_t r, size_t regions) {
  return regions == 1 ? std::string("the region") : "region " + std::to_string(r);
}

// The bin of a centre, bins `width` wide from `origin`, packed in one key.
uint64_t bin_key(const Eigen::Vector3d& x, const Eigen::Vector3d& origin, double width, int di = 0,
                 int dj = 0, int dk = 0) {
  const auto cell = [&](int a, int d) {
    return uint64_t(uint32_t(int64_t(std::floor((x[a] - origin[a]) / width)) + d + (1 << 20))) &
           0x1fffffu;
  };
  return cell(0, di) << 42 | cell(1, dj) << 21 | cell(2, dk);
}

}  // namespace

void Insertion::check_scene(const scene::Scene& s, const Grid& g) {
  std::vector<double> shares;
  if (s.has("insertion.count") && s.get_int("insertion.count") > 0) geometry(s, g, shares);
}

std::optional<Insertion> Insertion::from_scene(const scene::Scene& s, const Grid& g) {
  if (!s.has("insertion.count") || s.get_int("insertion.count") == 0) return std::nullopt;
  std::vector<double> shares;
  Insertion in = geometry(s, g, shares);
  const BeadSizes sizes = BeadSizes::of_insertion(s);
  const size_t n = size_t(s.get_int("insertion.count"));
  in.seed_ = uint64_t(s.get_int("insertion.seed"));
  uint64_t mix = in.seed_;
  in.size_ = sizes.several() ? sizes.assign(n, splitmix64(mix))
                             : std::vector<double>(n, sizes.diameters()[0]);
  in.region_ = deal_shares(n, shares, splitmix64(mix));
  in.velocity_ = s.get_vec3("insertion.velocity");
  in.start_ = s.get_double("insertion.start");
  if (s.has("insertion.rate")) in.rate_ = s.get_double("insertion.rate");
  in.density_ = s.get_double("particles.density");
  return in;
}

Insertion Insertion::geometry(const scene::Scene& s, const Grid& g, std::vector<double>& measure) {
  Insertion in;
  const auto lo = s.get_vec3_list("insertion.region_lo"),
             hi = s.get_vec3_list("insertion.region_hi");
  if (lo.empty()) s.fail("insertion.region_lo", "names no region; give [[x, y, z], ...] (m)");
  if (hi.size() != lo.size())
    s.fail("insertion.region_hi", "gives " + std::to_string(hi.size()) + " corners for the " +
                                      std::to_string(lo.size()) + " of insertion.region_lo");
  const BeadSizes sizes = BeadSizes::of_insertion(s);
  in.largest_ = BeadSizes::from_scene(s).largest();
  in.domain_lo_ = g.lo;
  in.domain_hi_ = g.hi;
  in.column_ = ColumnBound::from_scene(s, 0.0);
  in.plane_ = PlaneOfMotion::from_scene(s, g);
  measure.clear();
  for (size_t r = 0; r < lo.size(); ++r) {
    for (int a = 0; a < 3; ++a)
      if (!(hi[r][a] >= lo[r][a]))
        s.fail("insertion.region_hi", region_name(r, lo.size()) + "'s upper corner is below its " +
                                          "lower one along " + std::string(1, char('x' + a)));
    // Drawn in the box cut to the domain and to the column's square: no draw is wasted outside.
    Eigen::Vector3d cut_lo = lo[r].cwiseMax(g.lo), cut_hi = hi[r].cwiseMin(g.hi);
    if (in.column_.active) {
      cut_lo.x() = std::max(cut_lo.x(), in.column_.cx - in.column_.r_max);
      cut_lo.y() = std::max(cut_lo.y(), in.column_.cy - in.column_.r_max);
      cut_hi.x() = std::min(cut_hi.x(), in.column_.cx + in.column_.r_max);
      cut_hi.y() = std::min(cut_hi.y(), in.column_.cy + in.column_.r_max);
    }
    in.regions_.push_back({cut_lo, cut_hi.cwiseMax(cut_lo)});
    // Room for the smallest bead: its centre box inside the domain, and within reach of the axis.
    const double rad = 0.5 * sizes.smallest();
    Eigen::Vector3d a = lo[r].cwiseMax(g.lo + Eigen::Vector3d::Constant(rad));
    Eigen::Vector3d b = hi[r].cwiseMin(g.hi - Eigen::Vector3d::Constant(rad));
    if (in.plane_.active()) a[in.plane_.normal] = b[in.plane_.normal] = in.plane_.coordinate;
    bool room = (a.array() <= b.array()).all();
    if (room && in.column_.active) {
      const double nx = std::clamp(in.column_.cx, a.x(), b.x()),
                   ny = std::clamp(in.column_.cy, a.y(), b.y());
      room = std::hypot(nx - in.column_.cx, ny - in.column_.cy) <= in.column_.r_max - rad;
    }
    if (!room)
      s.fail("insertion.region_lo", region_name(r, lo.size()) +
                                        " holds no bead whole inside the domain" +
                                        (in.column_.active ? " and the column" : ""));
    double m = 1.0;
    for (int ax = 0; ax < 3; ++ax)
      if (ax != in.plane_.normal) m *= b[ax] - a[ax];
    measure.push_back(m);
  }
  // By volume (by area for discs); regions too thin to have one share equally.
  double all = 0.0;
  for (double m : measure) all += m;
  for (double& m : measure) m = all > 0.0 ? m / all : 1.0 / double(measure.size());
  return in;
}

uint64_t Insertion::due(double t) const {
  // Times are sums of coupling intervals; a tolerance far below any interval takes their rounding.
  if (t < start_ - 1e-9) return 0;
  if (rate_ == 0.0) return total();
  const double n = std::floor((t - start_) * rate_ + 1e-6);
  return n <= 0 ? 0 : std::min(total(), uint64_t(n));
}

bool Insertion::fits_inside(const Eigen::Vector3d& x, double d) const {
  const double r = 0.5 * d;
  for (int a = 0; a < 3; ++a)
    if (a != plane_.normal && (x[a] - r < domain_lo_[a] || x[a] + r > domain_hi_[a])) return false;
  return !column_.active || std::hypot(x.x() - column_.cx, x.y() - column_.cy) <= column_.r_max - r;
}

size_t Insertion::insert(Particles& p, double t, uint64_t interval, uint32_t first_id) {
  const uint64_t want = due(t);
  if (want <= inserted_) {
    waiting_last_ = 0;
    return 0;
  }
  // The beads already near a region, in bins one largest diameter wide: a new centre can only
  // overlap beads of its own bin and the 26 around it.
  const double w = largest_;
  std::unordered_map<uint64_t, std::vector<uint32_t>> bins;
  auto near_a_region = [&](const Eigen::Vector3d& x) {
    for (const Region& r : regions_)
      if (((x.array() >= r.lo.array() - w) && (x.array() <= r.hi.array() + w)).all()) return true;
    return false;
  };
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3d x(p.x[i], p.y[i], p.z[i]);
    if (near_a_region(x)) bins[bin_key(x, domain_lo_, w)].push_back(uint32_t(i));
  }
  uint64_t state = seed_ ^ (0x9e3779b97f4a7c15ULL * (interval + 1));
  splitmix64(state);
  size_t added = 0;
  while (inserted_ < want) {
    const double d = size_[inserted_];
    const Region& r = regions_[region_[inserted_]];
    Eigen::Vector3d x;
    bool placed = false;
    for (int draw = 0; draw < kDrawsPerBead && !placed; ++draw) {
      for (int a = 0; a < 3; ++a) x[a] = r.lo[a] + unit_draw(state) * (r.hi[a] - r.lo[a]);
      if (plane_.active()) x[plane_.normal] = plane_.coordinate;
      if (!fits_inside(x, d)) continue;
      placed = true;
      for (int dk = -1; dk <= 1 && placed; ++dk)
        for (int dj = -1; dj <= 1 && placed; ++dj)
          for (int di = -1; di <= 1 && placed; ++di) {
            const auto it = bins.find(bin_key(x, domain_lo_, w, di, dj, dk));
            if (it == bins.end()) continue;
            for (uint32_t o : it->second) {
              const double dx = p.x[o] - x.x(), dy = p.y[o] - x.y(), dz = p.z[o] - x.z();
              const double reach = 0.5 * (d + p.diameter[o]);
              if (dx * dx + dy * dy + dz * dz < reach * reach) {
                placed = false;
                break;
              }
            }
          }
    }
    if (!placed) break;  // the region is full for now: this bead and those after it wait
    const double vol = std::numbers::pi * d * d * d / 6.0, m = density_ * vol;
    bins[bin_key(x, domain_lo_, w)].push_back(uint32_t(p.size()));
    p.x.push_back(x.x()), p.y.push_back(x.y()), p.z.push_back(x.z());
    p.vx.push_back(velocity_.x()), p.vy.push_back(velocity_.y()), p.vz.push_back(velocity_.z());
    for (auto* v : {&p.wx, &p.wy, &p.wz}) v->push_back(0.0);
    p.diameter.push_back(d);
    p.mass.push_back(m);
    p.volume.push_back(vol);
    p.inertia.push_back(0.1 * m * d * d);  // 2/5 m r^2, solid sphere
    p.id.push_back(first_id + uint32_t(added));
    ++inserted_;
    ++added;
  }
  waiting_last_ = want - inserted_;
  if (waiting_last_ > 0 && waited_ == 0)
    spdlog::warn(
        "insertion at t = {:.6g} s: {} of the beads due found no room in their region and wait "
        "for the next interval (the report's insertion.waited counts them)",
        t, waiting_last_);
  waited_ += waiting_last_;
  if (added > 0) ++events_;
  return added;
}

void Insertion::save_state(StateBlock& s) const {
  s.put("insertion.state", std::vector<uint64_t>{inserted_, waited_, waiting_last_, events_});
}

void Insertion::load_state(const StateBlock& s) {
  const auto& c = s.counts_of("insertion.state");
  if (c.size() != 4) throw StateError("checkpoint: insertion.state has the wrong length");
  if (c[0] > total()) throw StateError("checkpoint: more beads inserted than the scene adds");
  inserted_ = c[0], waited_ = c[1], waiting_last_ = c[2], events_ = c[3];
}

nlohmann::json Insertion::report() const {
  return {{"count", total()},
          {"inserted", inserted_},
          {"waited", waited_},
          {"waiting_last", waiting_last_},
          {"intervals_adding", events_}};
}

}  // namespace coflux::dem
