// Rong, Dong & Yu (2013) drag (drag.law = "rong"): Di Felice's form (di_felice.cpp) with the
// voidage exponent refitted to lattice-Boltzmann flow through packed beds of spheres, which makes
// it depend on the porosity as well as on Re:
//   F_D = C_D(Re) pi rho_f d^2 (eps |u_f - v|)^2 / 8 * eps^(-beta) = F_single * eps^(2 - beta),
//   C_D = (0.63 + 4.8 / sqrt(Re))^2   (Dallavalle),
//   beta = 2.65 (eps + 1) - (5.3 - 3.5 eps) eps^2 exp(-(1.5 - log10 Re)^2 / 2),
//   Re = eps rho_f d |u_f - v| / mu_f,
// with u_f the interstitial velocity. At eps = 1 beta = 5.3 - 1.8 exp(..), and the law is the
// single sphere's.
#include <cmath>
#include <numbers>

#include "common/scene.hpp"
#include "dem_node/solver/drag_law.hpp"
#include "dem_node/solver/drag_laws/single_sphere.hpp"

namespace coflux::dem {
namespace {

class RongDrag final : public DragLaw {
 public:
  explicit RongDrag(const scene::Scene&) {}
  const char* name() const override { return "rong"; }

  double coefficient(const DragInput& in) const override {
    const double re = in.porosity * in.density * in.diameter * in.slip / in.viscosity;
    const double lg = std::log10(std::max(re, 1e-300));
    const double e = in.porosity;
    const double beta =
        2.65 * (e + 1.0) - (5.3 - 3.5 * e) * e * e * std::exp(-0.5 * (1.5 - lg) * (1.5 - lg));
    return dallavalle_cd_slip(in) * std::numbers::pi * in.density * in.diameter * in.diameter /
           8.0 * std::pow(e, 2.0 - beta);
  }
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::DragLawRegistry, "rong", coflux::dem::RongDrag)
