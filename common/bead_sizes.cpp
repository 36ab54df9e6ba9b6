#include "common/bead_sizes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <sstream>
#include <string>

#include "common/scene.hpp"

namespace coflux {

uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double unit_draw(uint64_t& state) { return double(splitmix64(state) >> 11) * 0x1.0p-53; }

BeadSizes::BeadSizes(std::vector<double> diameters, std::vector<double> number_fractions)
    : diameters_(std::move(diameters)), fractions_(std::move(number_fractions)) {}

namespace {

// `section`.diameters with `section`.fractions (by number or by volume: `section`.fractions_by),
// each size checked; the number fractions come out summing to 1.
BeadSizes listed_sizes(const scene::Scene& s, const std::string& section) {
  const std::string dk = section + ".diameters", fk = section + ".fractions";
  std::vector<double> ds = s.get_doubles(dk);
  if (ds.empty()) s.fail(dk, "is empty; give at least one size (m)");
  for (double v : ds)
    if (!(v > 0.0 && v <= 1.0))
      s.fail(dk, "each size must be in (0, 1] m, got " + std::to_string(v));
  for (size_t i = 0; i < ds.size(); ++i)
    for (size_t j = i + 1; j < ds.size(); ++j)
      if (ds[i] == ds[j]) s.fail(dk, "lists " + std::to_string(ds[i]) + " m twice");
  std::vector<double> f;
  if (s.has(fk)) {
    f = s.get_doubles(fk);
    if (f.size() != ds.size())
      s.fail(fk, "gives " + std::to_string(f.size()) + " shares for the " +
                     std::to_string(ds.size()) + " sizes of " + dk);
    double sum = 0.0;
    for (double v : f) {
      if (!(v > 0.0 && v <= 1.0))
        s.fail(fk, "each share must be in (0, 1], got " + std::to_string(v));
      sum += v;
    }
    if (std::abs(sum - 1.0) > 1e-6)
      s.fail(fk, "the shares sum to " + std::to_string(sum) + ", not 1");
    if (s.get_string(section + ".fractions_by") == "volume") {
      // A volume share f_v of beads of volume ~d^3 holds f_v / d^3 of them.
      for (size_t i = 0; i < f.size(); ++i) f[i] /= ds[i] * ds[i] * ds[i];
      sum = std::accumulate(f.begin(), f.end(), 0.0);
    }
    for (double& v : f) v /= sum;
  } else {
    f.assign(ds.size(), 1.0 / double(ds.size()));
  }
  return BeadSizes(std::move(ds), std::move(f));
}

std::string exact(double v) {
  std::ostringstream m;
  m.precision(17);
  m << v;
  return m.str();
}

}  // namespace

BeadSizes BeadSizes::from_scene(const scene::Scene& s) {
  const double d = s.get_double("particles.diameter");
  if (!s.has("particles.diameters")) {
    if (s.has("particles.fractions"))
      s.fail("particles.fractions", "needs particles.diameters, the sizes it gives the shares of");
    return BeadSizes({d}, {1.0});
  }
  BeadSizes sizes = listed_sizes(s, "particles");
  // particles.diameter stays the size the walls, the lattice pitch, the kernel's width and the
  // neighbour cells are made for: with several sizes, the largest of them.
  if (d != sizes.largest())
    s.fail("particles.diameter", "with particles.diameters it is the bed's largest size, " +
                                     exact(sizes.largest()) + " m; got " + exact(d) + " m");
  return sizes;
}

BeadSizes BeadSizes::of_insertion(const scene::Scene& s) {
  const BeadSizes scene_sizes = from_scene(s);
  if (!s.has("insertion.diameters")) {
    if (s.has("insertion.fractions"))
      s.fail("insertion.fractions", "needs insertion.diameters, the sizes it gives the shares of");
    return scene_sizes;
  }
  BeadSizes sizes = listed_sizes(s, "insertion");
  // The scene's sizes are what its time step, walls and neighbour cells are checked for.
  for (double d : sizes.diameters())
    if (std::find(scene_sizes.diameters().begin(), scene_sizes.diameters().end(), d) ==
        scene_sizes.diameters().end())
      s.fail("insertion.diameters",
             exact(d) +
                 " m is not one of the scene's sizes (particles.diameter, or "
                 "particles.diameters for several): an insertion takes its shares of those");
  return sizes;
}

double BeadSizes::smallest() const {
  return *std::min_element(diameters_.begin(), diameters_.end());
}
double BeadSizes::largest() const {
  return *std::max_element(diameters_.begin(), diameters_.end());
}

double BeadSizes::sauter_mean() const {
  double d3 = 0.0, d2 = 0.0;
  for (size_t i = 0; i < diameters_.size(); ++i) {
    const double d = diameters_[i];
    d3 += fractions_[i] * d * d * d;
    d2 += fractions_[i] * d * d;
  }
  return d3 / d2;
}

double BeadSizes::mean_volume() const {
  double v = 0.0;
  for (size_t i = 0; i < diameters_.size(); ++i)
    v += fractions_[i] * std::numbers::pi / 6.0 * std::pow(diameters_[i], 3);
  return v;
}

std::vector<uint32_t> deal_shares(size_t n, const std::vector<double>& shares, uint64_t seed) {
  const size_t k = shares.size();
  std::vector<size_t> count(k);
  std::vector<std::pair<double, size_t>> remainder(k);
  size_t placed = 0;
  for (size_t i = 0; i < k; ++i) {
    const double exact = double(n) * shares[i];
    count[i] = size_t(std::floor(exact));
    placed += count[i];
    remainder[i] = {exact - double(count[i]), i};
  }
  // Largest remainders first, the earlier share on a tie.
  std::stable_sort(remainder.begin(), remainder.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (size_t r = 0; placed < n; ++r, ++placed) ++count[remainder[r % k].second];
  std::vector<uint32_t> out;
  out.reserve(n);
  for (size_t i = 0; i < k; ++i) out.insert(out.end(), count[i], uint32_t(i));
  if (k == 1) return out;
  uint64_t state = seed;
  for (size_t i = n; i > 1; --i)  // Fisher-Yates
    std::swap(out[i - 1], out[std::min(i - 1, size_t(unit_draw(state) * double(i)))]);
  return out;
}

std::vector<double> BeadSizes::assign(size_t n, uint64_t seed) const {
  std::vector<double> out;
  out.reserve(n);
  for (uint32_t i : deal_shares(n, fractions_, seed)) out.push_back(diameters_[i]);
  return out;
}

double BeadSizes::draw(uint64_t& state) const {
  if (diameters_.size() == 1) return diameters_[0];
  const double u = unit_draw(state);
  double cumulative = 0.0;
  for (size_t i = 0; i + 1 < diameters_.size(); ++i) {
    cumulative += fractions_[i];
    if (u < cumulative) return diameters_[i];
  }
  return diameters_.back();
}

}  // namespace coflux
