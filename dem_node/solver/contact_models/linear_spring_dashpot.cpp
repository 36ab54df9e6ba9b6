// Linear spring-dashpot contact with a Cundall-Strack tangential spring (contacts.model =
// "linear_spring_dashpot"). With overlap delta, normal approach speed v_n and tangential slip
// velocity v_t of the contact points:
//   F_n = k_n delta + c_n v_n,        c_n = -2 beta sqrt(m_eff k_n),
//   beta = ln e / sqrt(ln^2 e + pi^2),
//   xi  += v_t h (kept in the tangent plane),   F_t = -k_t xi + c_t v_t,   |F_t| <= mu max(F_n, 0),
//   c_t = -2 beta sqrt(2/7 m_eff k_t),
// with k_t = contacts.tangential_stiffness_ratio * k_n. The normal force is not clipped at zero:
// then the contact ends when the overlap does, and the velocity after it is exactly e times the
// one before (a damped half period, pi / omega_d), at every impact speed. When the Coulomb limit
// is reached the spring is reset to the sliding force (xi = -(F_t - c_t v_t) / k_t).
// The tangential dashpot damps the sticking contact's own oscillation, whose mass is 2/7 m_eff
// (the contact point of two spheres, 1/m + r^2/I = 7/(2m)), as the normal one is damped: without
// it a bead held by its tangential springs rocks in its pocket for ever, and a settled bed never
// comes to rest.
#include <cmath>
#include <numbers>

#include "common/scene.hpp"
#include "common/scene_keys.hpp"
#include "dem_node/solver/contact_model.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(Key("contacts.stiffness", Kind::Double,
                      "normal spring stiffness k_n (linear_spring_dashpot)")
                      .gt(0)
                      .or_default("1.0e4")
                      .in("N/m"),
                  Key("contacts.tangential_stiffness_ratio", Kind::Double,
                      "k_t / k_n of the tangential spring (linear_spring_dashpot)")
                      .ge(0)
                      .le(10)
                      .or_default("0.2857142857142857"))

namespace coflux::dem {
namespace {

class LinearSpringDashpot final : public ContactModelBase<LinearSpringDashpot> {
 public:
  explicit LinearSpringDashpot(const scene::Scene& s)
      : kn_(s.get_double("contacts.stiffness")),
        kt_(s.get_double("contacts.tangential_stiffness_ratio") * kn_),
        beta_{restitution_beta(s.get_double("contacts.restitution")),
              restitution_beta(s.get_double("contacts.wall_restitution"))},
        mu_{s.get_double("contacts.friction"), s.get_double("contacts.wall_friction")} {}
  const char* name() const override { return "linear_spring_dashpot"; }

  Eigen::Vector3d force_of(const ContactGeometry& c, Pair pair, Eigen::Vector3d& shear,
                           double h) const {
    const int p = int(pair);
    const double vn = c.v_rel.dot(c.normal);
    const double fn = kn_ * c.overlap - 2.0 * beta_[p] * std::sqrt(c.m_eff * kn_) * vn;
    const Eigen::Vector3d vt = c.v_rel - vn * c.normal;
    shear -= shear.dot(c.normal) * c.normal;  // the tangent plane turns with the pair
    shear += vt * h;
    const double ct = -2.0 * beta_[p] * std::sqrt(2.0 / 7.0 * c.m_eff * kt_);
    Eigen::Vector3d ft = -kt_ * shear - ct * vt;
    const double limit = mu_[p] * std::max(fn, 0.0), ft2 = ft.squaredNorm();
    if (ft2 > limit * limit) {
      ft *= limit / std::sqrt(ft2);
      shear = -(ft + ct * vt) / kt_;
    }
    return -fn * c.normal + ft;
  }

  double contact_time(double, double m_eff, double, Pair pair) const override {
    const double b = beta_[int(pair)];
    return std::numbers::pi * std::sqrt(m_eff / kn_) / std::sqrt(1.0 - b * b);
  }

 private:
  double kn_, kt_;
  double beta_[2], mu_[2];
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::ContactModelRegistry, "linear_spring_dashpot",
                coflux::dem::LinearSpringDashpot)
