// Gidaspow (1994) drag (drag.law = "gidaspow"): Ergun's packed-bed law below eps = 0.8, Wen-Yu
// (wen_yu.cpp) above. Ergun, per unit volume of the mixture, with the interstitial slip:
//   beta = 150 (1 - eps)^2 mu_f / (eps d^2) + 1.75 (1 - eps) rho_f |u_f - v| / d,
// and per particle F_D = beta V_p / (1 - eps) (u_f - v). The law jumps at eps = 0.8, as published.
#include <cmath>
#include <numbers>

#include "common/scene.hpp"
#include "dem_node/solver/drag_law.hpp"
#include "dem_node/solver/drag_laws/wen_yu.hpp"

namespace coflux::dem {
namespace {

class GidaspowDrag final : public DragLaw {
 public:
  explicit GidaspowDrag(const scene::Scene&) {}
  const char* name() const override { return "gidaspow"; }

  double coefficient(const DragInput& in) const override {
    if (in.porosity >= 0.8) return wen_yu_coefficient(in);
    const double solid = 1.0 - in.porosity, d = in.diameter;
    const double vp = std::numbers::pi * d * d * d / 6.0;
    return vp *
           (150.0 * solid * in.viscosity / (in.porosity * d * d) + 1.75 * in.density * in.slip / d);
  }
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::DragLawRegistry, "gidaspow", coflux::dem::GidaspowDrag)
