#pragma once
// A soft-sphere contact model (contacts.model) gives the force between two touching bodies from
// their overlap and the relative velocity of their contact points. Particle-particle and
// particle-wall contacts use the same model; only the pair's effective radius and mass and its
// material (restitution, friction) differ. A wall counts as a body of infinite mass and radius,
// so for it r_eff = r and m_eff = m.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

#include "common/registry.hpp"
#include "dem_node/solver/particles.hpp"
#include "dem_node/solver/periodic_box.hpp"

namespace coflux::scene {
class Scene;
}

namespace coflux::dem {

// One contact at one substep, seen from body i, with n the unit normal from i towards j.
struct ContactGeometry {
  double overlap;          // r_i + r_j - |x_j - x_i| (> 0), m
  Eigen::Vector3d normal;  // unit, from i towards j (towards the wall)
  Eigen::Vector3d v_rel;   // velocity of i's contact point minus j's, m/s
  double r_eff;            // r_i r_j / (r_i + r_j), m
  double m_eff;            // m_i m_j / (m_i + m_j), kg
};

// Which material the pair is made of: the scene gives restitution and friction separately for
// particle-particle and particle-wall pairs.
enum class Pair { kParticle = 0, kWall = 1 };

// One pair's result: the force F on i (-F on j) and the moment arm product n x F_t, which times
// r_i (r_j) is the torque on i (on j). The six sit together because the per-particle gather reads
// them through the incidence index, in an order the pair pass does not share: one cache line per
// pair there, rather than six.
struct PairResult {
  double fx, fy, fz;
  double mx, my, mz;
};

// The listed pairs (i = first[k] < j = second[k]) of one pass and where their results go. A pair
// that does not touch gets zeros and forgets its tangential spring.
struct PairPass {
  const uint32_t* first;
  const uint32_t* second;
  Eigen::Vector3d* shear;  // per pair, the tangential spring history, m
  PairResult* out;
  const PeriodicBox* periodic = nullptr;  // set when some axis is periodic: nearest images
  // Set: each pair's force and torques are added to both particles as it goes, and `out` is not
  // written, except for the pairs `deferred` marks: those were computed before, into `out`, and
  // only their first particle gets its share now (contacts.cpp explains the order, which makes the
  // result the same to the bit on any thread count).
  Forces* scatter = nullptr;
  const uint8_t* deferred = nullptr;
  // Set: the pass visits pairs index[begin..end) rather than begin..end.
  const uint32_t* index = nullptr;
};

class ContactModel {
 public:
  static constexpr const char* kind = "contact model";
  virtual ~ContactModel() = default;
  virtual const char* name() const = 0;

  // The force on i (the force on j is its opposite). `shear` is the pair's tangential spring
  // history (displacement, m), carried from one substep to the next and updated here; it is
  // zero at first touch.
  virtual Eigen::Vector3d force(const ContactGeometry& c, Pair pair, Eigen::Vector3d& shear,
                                double h) const = 0;

  // Duration of a head-on collision at normal impact speed `speed`, s: the explicit step must be
  // a small fraction of the shortest one (see contacts.cpp).
  virtual double contact_time(double r_eff, double m_eff, double speed, Pair pair) const = 0;

  // Particle-particle forces of pairs [begin, end) of the pass for a substep h, stored per pair or
  // (pass.scatter) added to the particles; returns how many touch. One call per pass and thread,
  // so the per-pair force is inlined, not a virtual call.
  virtual uint64_t pair_forces(const Particles& p, const PairPass& pass, size_t begin, size_t end,
                               double h) const = 0;
};

// The models derive from this with their force as a non-virtual force_of(), which the pair pass
// inlines (the hot loop of a packed bed).
template <class Model>
class ContactModelBase : public ContactModel {
 public:
  Eigen::Vector3d force(const ContactGeometry& c, Pair pair, Eigen::Vector3d& shear,
                        double h) const final {
    return static_cast<const Model&>(*this).force_of(c, pair, shear, h);
  }

  uint64_t pair_forces(const Particles& p, const PairPass& q, size_t begin, size_t end,
                       double h) const final {
    return q.scatter ? pass<true>(p, q, begin, end, h) : pass<false>(p, q, begin, end, h);
  }

 private:
  template <bool kScatter>
  uint64_t pass(const Particles& p, const PairPass& q, size_t begin, size_t end, double h) const {
    const Model& model = static_cast<const Model&>(*this);
    uint64_t touching = 0;
    for (size_t e = begin; e < end; ++e) {
      const size_t k = q.index ? q.index[e] : e;
      const uint32_t i = q.first[k], j = q.second[k];
      const double ri = 0.5 * p.diameter[i];
      if constexpr (kScatter) {
        if (q.deferred && q.deferred[k]) {
          const PairResult& r = q.out[k];
          Forces& o = *q.scatter;
          o.fx[i] += r.fx, o.fy[i] += r.fy, o.fz[i] += r.fz;
          o.tx[i] += ri * r.mx, o.ty[i] += ri * r.my, o.tz[i] += ri * r.mz;
          continue;
        }
      }
      double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
      if (q.periodic) q.periodic->nearest_image(dx, dy, dz);
      const double rj = 0.5 * p.diameter[j], reach = ri + rj;
      const double d2 = dx * dx + dy * dy + dz * dz;
      // Most listed pairs of a bed are near but apart: those cost no square root.
      if (d2 >= reach * reach || d2 == 0) {
        if constexpr (!kScatter) q.out[k] = PairResult{};
        q.shear[k].setZero();  // a pair that parts forgets its tangential spring
        continue;
      }
      const double dist = std::sqrt(d2), inv = 1.0 / dist;
      const Eigen::Vector3d nrm(dx * inv, dy * inv, dz * inv);
      const Eigen::Vector3d wi(p.wx[i], p.wy[i], p.wz[i]), wj(p.wx[j], p.wy[j], p.wz[j]);
      const Eigen::Vector3d v_rel =
          Eigen::Vector3d(p.vx[i] - p.vx[j], p.vy[i] - p.vy[j], p.vz[i] - p.vz[j]) +
          (ri * wi + rj * wj).cross(nrm);
      const ContactGeometry c{reach - dist, nrm, v_rel, ri * rj / reach,
                              p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j])};
      const Eigen::Vector3d f = model.force_of(c, Pair::kParticle, q.shear[k], h);
      const Eigen::Vector3d m = nrm.cross(f - f.dot(nrm) * nrm);
      if constexpr (kScatter) {
        Forces& o = *q.scatter;
        o.fx[i] += f.x(), o.fy[i] += f.y(), o.fz[i] += f.z();
        o.tx[i] += ri * m.x(), o.ty[i] += ri * m.y(), o.tz[i] += ri * m.z();
        o.fx[j] -= f.x(), o.fy[j] -= f.y(), o.fz[j] -= f.z();
        o.tx[j] += rj * m.x(), o.ty[j] += rj * m.y(), o.tz[j] += rj * m.z();
      } else {
        q.out[k] = PairResult{f.x(), f.y(), f.z(), m.x(), m.y(), m.z()};
      }
      ++touching;
    }
    return touching;
  }
};

using ContactModelRegistry = Registry<ContactModel, const scene::Scene&>;

// ln(e) / sqrt(ln(e)^2 + pi^2), the damping ratio (with a minus sign) of a linear oscillator
// whose velocity after half a damped period is e times the one before; 0 for e = 1, -1 for e = 0.
double restitution_beta(double restitution);

}  // namespace coflux::dem
