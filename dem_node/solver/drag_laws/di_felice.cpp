// Di Felice (1994) drag (drag.law = "di_felice"): the single-sphere drag at the superficial slip,
// raised by the voidage function eps^(-chi):
//   F_D = C_D(Re) pi rho_f d^2 (eps |u_f - v|)^2 / 8 * eps^(-chi) = F_single * eps^(2 - chi),
//   C_D = (0.63 + 4.8 / sqrt(Re))^2   (Dallavalle, as Di Felice used),
//   chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2),   Re = eps rho_f d |u_f - v| / mu_f.
// u_f is the interstitial fluid velocity, so eps |u_f - v| is the superficial slip: it sets Re and
// the drag; F_single is the same drag written with the interstitial slip.
#include <cmath>
#include <numbers>

#include "common/scene.hpp"
#include "dem_node/solver/drag_law.hpp"
#include "dem_node/solver/drag_laws/single_sphere.hpp"

namespace coflux::dem {
namespace {

class DiFeliceDrag final : public DragLaw {
 public:
  explicit DiFeliceDrag(const scene::Scene&) {}
  const char* name() const override { return "di_felice"; }

  double coefficient(const DragInput& in) const override {
    const double re = in.porosity * in.density * in.diameter * in.slip / in.viscosity;
    const double cd_slip = dallavalle_cd_slip(in);
    const double lg = std::log10(std::max(re, 1e-300));
    const double chi = 3.7 - 0.65 * std::exp(-0.5 * (1.5 - lg) * (1.5 - lg));
    return cd_slip * std::numbers::pi * in.density * in.diameter * in.diameter / 8.0 *
           std::pow(in.porosity, 2.0 - chi);
  }
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::DragLawRegistry, "di_felice", coflux::dem::DiFeliceDrag)
