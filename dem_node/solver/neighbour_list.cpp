#include "dem_node/solver/neighbour_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace coflux::dem {

NeighbourList::NeighbourList(double skin, double trigger, PeriodicBox box)
    : skin_(skin), trigger_(trigger), box_(box) {
  if (!(skin > 0)) throw std::invalid_argument("NeighbourList: the skin must be > 0");
  if (!(trigger > 0 && trigger <= 0.5))
    throw std::invalid_argument("NeighbourList: the trigger must be in (0, 0.5]");
}

bool NeighbourList::update(const Particles& p) {
  const size_t n = p.size();
  bool stale = rebuilds_ == 0 || x0_.size() != n;
  const double limit2 = trigger_ * trigger_ * skin_ * skin_;
  for (size_t i = 0; i < n && !stale; ++i) {
    const double dx = p.x[i] - x0_[i], dy = p.y[i] - y0_[i], dz = p.z[i] - z0_[i];
    stale = dx * dx + dy * dy + dz * dz > limit2;
  }
  if (stale) rebuild(p);
  return stale;
}

void NeighbourList::renumber(const std::vector<uint32_t>& new_index) {
  size_t o = 0;
  for (size_t k = 0; k < keys_.size(); ++k) {
    const uint32_t i = new_index[keys_[k] >> 32], j = new_index[keys_[k] & 0xffffffffu];
    if (i == kGone || j == kGone) continue;
    keys_[o] = uint64_t(i) << 32 | j;
    shear_[o] = shear_[k];
    first_[o] = i;
    second_[o] = j;
    ++o;
  }
  keys_.resize(o);
  shear_.resize(o);
  first_.resize(o);
  second_.resize(o);
  for (auto* v : {&x0_, &y0_, &z0_}) compact(*v, new_index);
}

void NeighbourList::rebuild(const Particles& p) {
  const size_t n = p.size();
  ++rebuilds_;
  x0_ = p.x;
  y0_ = p.y;
  z0_ = p.z;
  new_keys_.clear();
  if (n > 0) {
    // Cells at least as wide as the widest pair's reach (two of the largest radii plus the skin).
    double dmax = 0;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
    for (size_t i = 0; i < n; ++i) {
      dmax = std::max(dmax, p.diameter[i]);
      const Eigen::Vector3d x(p.x[i], p.y[i], p.z[i]);
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    double cell = dmax + skin_;
    // Along a periodic axis the bins tile the period exactly; three at least, or a bin's two
    // neighbours would be one and the same.
    for (int a = 0; a < 3; ++a)
      if (box_.periodic(a)) {
        lo[a] = box_.lo[a];
        hi[a] = box_.lo[a] + box_.length[a];
        if (box_.length[a] < 3 * cell)
          throw std::runtime_error(
              "NeighbourList: the periodic length along " + std::string(1, char('x' + a)) +
              " is under three pair reaches (" + std::to_string(3 * cell) + " m)");
      }
    // A sparse cloud in a big box would make more bins than particles; widen the cells instead.
    std::array<int, 3> nb{};
    std::array<double, 3> width{};
    for (;;) {
      size_t total = 1;
      for (int a = 0; a < 3; ++a) {
        nb[a] = std::max(1, int(std::floor((hi[a] - lo[a]) / cell)));
        if (box_.periodic(a)) nb[a] = std::max(3, nb[a]);
        width[a] = box_.periodic(a) ? box_.length[a] / nb[a] : cell;
        total *= size_t(nb[a]);
      }
      if (total <= 8 * n + 64) break;
      cell *= 1.5;
    }
    const size_t bins = size_t(nb[0]) * nb[1] * nb[2];
    auto bin_coord = [&](size_t i, int a) {
      const double x = a == 0 ? p.x[i] : a == 1 ? p.y[i] : p.z[i];
      return std::clamp(int((x - lo[a]) / width[a]), 0, nb[a] - 1);
    };
    // Counting sort of the particles by bin.
    bin_of_.resize(n);
    bin_start_.assign(bins + 1, 0);
    for (size_t i = 0; i < n; ++i) {
      bin_of_[i] =
          uint32_t(bin_coord(i, 0) + nb[0] * (bin_coord(i, 1) + size_t(nb[1]) * bin_coord(i, 2)));
      ++bin_start_[bin_of_[i] + 1];
    }
    for (size_t b = 0; b < bins; ++b) bin_start_[b + 1] += bin_start_[b];
    sorted_.resize(n);
    {
      std::vector<uint32_t> fill(bin_start_.begin(), bin_start_.end() - 1);
      for (size_t i = 0; i < n; ++i) sorted_[fill[bin_of_[i]]++] = uint32_t(i);
    }
    // The neighbour bins of bin b along axis a: clipped at a bounded face, wrapped at a periodic.
    auto range = [&](int b, int a, int& from, int& to) {
      if (box_.periodic(a)) {
        from = b - 1, to = b + 1;
      } else {
        from = std::max(0, b - 1), to = std::min(nb[a] - 1, b + 1);
      }
    };
    auto wrap_bin = [&](int b, int a) { return b < 0 ? b + nb[a] : b >= nb[a] ? b - nb[a] : b; };
    const bool periodic = box_.any();
    for (size_t i = 0; i < n; ++i) {
      const int bc[3] = {bin_coord(i, 0), bin_coord(i, 1), bin_coord(i, 2)};
      int from[3], to[3];
      for (int a = 0; a < 3; ++a) range(bc[a], a, from[a], to[a]);
      for (int cz = from[2]; cz <= to[2]; ++cz)
        for (int cy = from[1]; cy <= to[1]; ++cy)
          for (int cx = from[0]; cx <= to[0]; ++cx) {
            const size_t b =
                wrap_bin(cx, 0) + nb[0] * (wrap_bin(cy, 1) + size_t(nb[1]) * wrap_bin(cz, 2));
            for (uint32_t e = bin_start_[b]; e < bin_start_[b + 1]; ++e) {
              const uint32_t j = sorted_[e];
              if (j <= i) continue;
              double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
              if (periodic) box_.nearest_image(dx, dy, dz);
              const double reach = 0.5 * (p.diameter[i] + p.diameter[j]) + skin_;
              if (dx * dx + dy * dy + dz * dz < reach * reach)
                new_keys_.push_back(uint64_t(i) << 32 | j);
            }
          }
    }
    std::sort(new_keys_.begin(), new_keys_.end());
  }
  // Hand the tangential history of pairs that stay listed over to the new list.
  new_shear_.assign(new_keys_.size(), Eigen::Vector3d::Zero());
  size_t o = 0;
  for (size_t k = 0; k < new_keys_.size() && o < keys_.size(); ++k) {
    while (o < keys_.size() && keys_[o] < new_keys_[k]) ++o;
    if (o < keys_.size() && keys_[o] == new_keys_[k]) new_shear_[k] = shear_[o];
  }
  keys_.swap(new_keys_);
  shear_.swap(new_shear_);
  first_.resize(keys_.size());
  second_.resize(keys_.size());
  for (size_t k = 0; k < keys_.size(); ++k) {
    first_[k] = uint32_t(keys_[k] >> 32);
    second_[k] = uint32_t(keys_[k] & 0xffffffffu);
  }
}

}  // namespace coflux::dem
