#pragma once
// A soft-sphere contact model (contacts.model) gives the force between two touching bodies from
// their overlap and the relative velocity of their contact points. Particle-particle and
// particle-wall contacts use the same model; only the pair's effective radius and mass and its
// material (restitution, friction) differ. A wall counts as a body of infinite mass and radius,
// so for it r_eff = r and m_eff = m.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/registry.hpp"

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
};

using ContactModelRegistry = Registry<ContactModel, const scene::Scene&>;

// ln(e) / sqrt(ln(e)^2 + pi^2), the damping ratio (with a minus sign) of a linear oscillator
// whose velocity after half a damped period is e times the one before; 0 for e = 1, -1 for e = 0.
double restitution_beta(double restitution);

}  // namespace coflux::dem
