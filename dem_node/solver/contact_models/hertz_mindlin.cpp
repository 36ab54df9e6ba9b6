// Hertz-Mindlin contact with restitution damping (contacts.model = "hertz_mindlin"), in the form of
// Tsuji et al. (1992) as LIGGGHTS writes it. For two spheres of the same material (Young's modulus
// E, Poisson ratio nu; a wall is taken to be of that material too), with a = sqrt(r_eff delta):
//   E* = E / (2 (1 - nu^2)),   G* = E / (4 (2 - nu)(1 + nu)),
//   F_n = 4/3 E* a delta + gamma_n v_n,   gamma_n = -2 sqrt(5/6) beta sqrt(2 E* a m_eff),
//   F_t = -8 G* a xi + gamma_t v_t,     gamma_t = -2 sqrt(5/6) beta sqrt(8 G* a m_eff),
//   xi += v_t h (kept in the tangent plane), |F_t| <= mu max(F_n, 0),
//   beta = ln e / sqrt(ln^2 e + pi^2).
// The damping grows as delta^(1/4), so the restitution does not depend on the impact speed, and
// this beta gives the scene's e (checked in tests/dem to 1%). When the Coulomb limit is reached the
// spring is reset so that the spring and dashpot together give the sliding force.
#include <cmath>

#include "common/scene.hpp"
#include "common/scene_keys.hpp"
#include "dem_node/solver/contact_model.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(Key("contacts.youngs_modulus", Kind::Double,
                      "Young's modulus of particles and walls (hertz_mindlin)")
                      .gt(0)
                      .or_default("1.0e8")
                      .in("Pa"),
                  Key("contacts.poisson_ratio", Kind::Double,
                      "Poisson ratio of particles and walls (hertz_mindlin)")
                      .ge(0)
                      .le(0.49)
                      .or_default("0.25"))

namespace coflux::dem {
namespace {

class HertzMindlin final : public ContactModelBase<HertzMindlin> {
 public:
  explicit HertzMindlin(const scene::Scene& s)
      : beta_{restitution_beta(s.get_double("contacts.restitution")),
              restitution_beta(s.get_double("contacts.wall_restitution"))},
        mu_{s.get_double("contacts.friction"), s.get_double("contacts.wall_friction")} {
    const double e = s.get_double("contacts.youngs_modulus"),
                 nu = s.get_double("contacts.poisson_ratio");
    e_star_ = e / (2.0 * (1.0 - nu * nu));
    g_star_ = e / (4.0 * (2.0 - nu) * (1.0 + nu));
    // gamma = -2 sqrt(5/6) beta sqrt(s m_eff) with s = 2 E* a (8 G* a): sqrt(a m_eff) is the only
    // per-contact root.
    for (int p = 0; p < 2; ++p) {
      damp_n_[p] = -2.0 * std::sqrt(5.0 / 6.0) * beta_[p] * std::sqrt(2.0 * e_star_);
      damp_t_[p] = -2.0 * std::sqrt(5.0 / 6.0) * beta_[p] * std::sqrt(8.0 * g_star_);
    }
  }
  const char* name() const override { return "hertz_mindlin"; }

  Eigen::Vector3d force_of(const ContactGeometry& c, Pair pair, Eigen::Vector3d& shear,
                           double h) const {
    const int p = int(pair);
    const double a = std::sqrt(c.r_eff * c.overlap);
    const double sn = 2.0 * e_star_ * a, st = 8.0 * g_star_ * a;
    const double root = std::sqrt(a * c.m_eff);
    const double gn = damp_n_[p] * root, gt = damp_t_[p] * root;
    const double vn = c.v_rel.dot(c.normal);
    const double fn = 2.0 / 3.0 * sn * c.overlap + gn * vn;
    const Eigen::Vector3d vt = c.v_rel - vn * c.normal;
    shear -= shear.dot(c.normal) * c.normal;
    shear += vt * h;
    Eigen::Vector3d ft = -st * shear - gt * vt;
    const double limit = mu_[p] * std::max(fn, 0.0), ft2 = ft.squaredNorm();
    if (ft2 > limit * limit) {  // sliding (rare in a bed at rest): only then a root
      ft *= limit / std::sqrt(ft2);
      shear = -(ft + gt * vt) / st;
    }
    return -fn * c.normal + ft;
  }

  // The elastic Hertz contact time, 2.94 (15 m_eff / (16 E* sqrt(r_eff)))^(2/5) v^(-1/5); the
  // damping lengthens it slightly, so this is the conservative (shorter) figure.
  double contact_time(double r_eff, double m_eff, double speed, Pair) const override {
    return 2.9432 * std::pow(15.0 * m_eff / (16.0 * e_star_ * std::sqrt(r_eff)), 0.4) *
           std::pow(speed, -0.2);
  }

 private:
  double beta_[2], mu_[2];
  double e_star_ = 0, g_star_ = 0;
  double damp_n_[2], damp_t_[2];
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::ContactModelRegistry, "hertz_mindlin", coflux::dem::HertzMindlin)
