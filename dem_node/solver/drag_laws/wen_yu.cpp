// Wen & Yu (1966) drag (drag.law = "wen_yu"). Per unit volume of the mixture
//   beta = 3/4 C_D eps (1 - eps) rho_f |u_f - v| / d * eps^(-2.65),
//   C_D = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above;  Re = eps rho_f d |u_f - v| / mu_f,
// and per particle F_D = beta V_p / (1 - eps) (u_f - v) = C_D pi rho_f d^2 |u_f - v| (u_f - v) / 8
// * eps^(-1.65), with u_f the interstitial velocity (eps |u_f - v| the superficial slip).
#include "dem_node/solver/drag_laws/wen_yu.hpp"

#include <cmath>
#include <numbers>

#include "common/scene.hpp"
#include "dem_node/solver/drag_law.hpp"
#include "dem_node/solver/drag_laws/single_sphere.hpp"

namespace coflux::dem {

double wen_yu_coefficient(const DragInput& in) {
  return schiller_naumann_cd_slip(in) * std::numbers::pi * in.density * in.diameter * in.diameter /
         8.0 * std::pow(in.porosity, -1.65);
}

namespace {

class WenYuDrag final : public DragLaw {
 public:
  explicit WenYuDrag(const scene::Scene&) {}
  const char* name() const override { return "wen_yu"; }
  double coefficient(const DragInput& in) const override { return wen_yu_coefficient(in); }
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::DragLawRegistry, "wen_yu", coflux::dem::WenYuDrag)
