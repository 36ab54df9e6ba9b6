// The paper's drag law (eqs 4-9): Schiller-Naumann for a single sphere, corrected for the
// neighbours by the porosity function eps^(-m*n), with m*n a scene key (drag.mn).
//   F_D = C_D * pi * rho_f * d^2 * |u_f - v| (u_f - v) / 8 * eps^(-m*n)
//   C_D = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above;  Re = eps rho_f d |u_f - v| / mu_f
#include <cmath>
#include <numbers>

#include "common/scene.hpp"
#include "common/scene_keys.hpp"
#include "dem_node/solver/drag_law.hpp"
#include "dem_node/solver/drag_laws/single_sphere.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(Key("drag.mn", Kind::Double, "exponent m*n of the porosity function eps^(-m*n)")
                      .gt(0)
                      .le(10)
                      .or_default("3.0"))

namespace coflux::dem {
namespace {

class PaperDrag final : public DragLaw {
 public:
  explicit PaperDrag(const scene::Scene& s) : mn_(s.get_double("drag.mn")) {}
  const char* name() const override { return "paper"; }

  double coefficient(const DragInput& in) const override {
    return schiller_naumann_cd_slip(in) * std::numbers::pi * in.density * in.diameter *
           in.diameter / 8.0 * std::pow(in.porosity, -mn_);
  }

 private:
  double mn_;
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::DragLawRegistry, "paper", coflux::dem::PaperDrag)
