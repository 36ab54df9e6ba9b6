#pragma once
// The sizes of a scene's beads: one (particles.diameter), or several (particles.diameters with
// particles.fractions, by number or by volume: particles.fractions_by). Both sides read it: the
// DEM to size its beads and pick the smallest for its time steps, the fluid's scene check for the
// mean that sets its drag stability limit, the checks for their references (docs/polydisperse.md).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace coflux::scene {
class Scene;
}

namespace coflux {

class BeadSizes {
 public:
  // Throws scene::SceneError naming the key when the sizes or fractions do not hold together.
  static BeadSizes from_scene(const scene::Scene& s);
  // The sizes the scene's insertion adds (insertion.diameters and insertion.fractions, shares of
  // the scene's own sizes), or the scene's when it names none.
  static BeadSizes of_insertion(const scene::Scene& s);
  // Several sizes with their number fractions (each > 0, summing to 1); tests build them so.
  BeadSizes(std::vector<double> diameters, std::vector<double> number_fractions);

  bool several() const { return diameters_.size() > 1; }
  const std::vector<double>& diameters() const { return diameters_; }
  const std::vector<double>& number_fractions() const { return fractions_; }
  double smallest() const;
  double largest() const;
  // sum f d^3 / sum f d^2: the diameter of the sphere with the mixture's volume-to-surface ratio,
  // the one Ergun's pressure drop takes for a mixture (docs/polydisperse.md).
  double sauter_mean() const;
  double mean_volume() const;  // m^3 per bead, by number

  // The diameters of n beads: each size round(n f) times (the largest remainders take the beads
  // the rounding leaves), in an order shuffled from `seed`. The same n and seed give the same
  // list on any platform (no std:: distribution, whose algorithm the standard leaves open).
  std::vector<double> assign(size_t n, uint64_t seed) const;
  // One size drawn at random by its number fraction from the generator's state (splitmix64), for
  // beads that arrive one at a time.
  double draw(uint64_t& state) const;

 private:
  std::vector<double> diameters_, fractions_;
};

// splitmix64: a small generator whose sequence is fixed by its definition, so draws made from a
// seed are the same on every platform and survive a checkpoint as one integer.
uint64_t splitmix64(uint64_t& state);
// A double in [0, 1) from the next 53 bits.
double unit_draw(uint64_t& state);
// n items dealt to k = shares.size() kinds (shares summing to 1): kind i round(n shares[i]) times,
// the largest remainders taking the items the rounding leaves, in an order shuffled from `seed`.
std::vector<uint32_t> deal_shares(size_t n, const std::vector<double>& shares, uint64_t seed);

}  // namespace coflux
