// Beetstra, van der Hoef & Kuipers (2007) drag (drag.law = "beetstra"), fitted to lattice-
// Boltzmann simulations of random arrays of spheres. With phi = 1 - eps and the superficial
// Reynolds number Re = eps rho_f d |u_f - v| / mu_f (u_f interstitial):
//   F(phi, Re) = 10 phi / (1 - phi)^2 + (1 - phi)^2 (1 + 1.5 sqrt(phi))
//              + 0.413 Re / (24 (1 - phi)^2) * (1/(1 - phi) + 3 phi (1 - phi) + 8.4 Re^-0.343)
//                / (1 + 10^(3 phi) Re^(-(1 + 4 phi)/2)),
// the drag normalised by Stokes' at the superficial slip, so per particle
//   F_D = 3 pi mu_f d eps F(phi, Re) (u_f - v).
#include <cmath>
#include <numbers>

#include "common/scene.hpp"
#include "dem_node/solver/drag_law.hpp"

namespace coflux::dem {
namespace {

class BeetstraDrag final : public DragLaw {
 public:
  explicit BeetstraDrag(const scene::Scene&) {}
  const char* name() const override { return "beetstra"; }

  double coefficient(const DragInput& in) const override {
    const double eps = in.porosity, phi = 1.0 - eps;
    const double re = eps * in.density * in.diameter * in.slip / in.viscosity;
    const double f0 = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi));
    // The inertial term vanishes as Re -> 0 (Re^0.657 over 1 + 10^(3 phi) Re^-(1+4 phi)/2).
    const double f1 =
        re > 0 ? 0.413 * re / (24.0 * eps * eps) *
                     (1.0 / eps + 3.0 * phi * eps + 8.4 * std::pow(re, -0.343)) /
                     (1.0 + std::pow(10.0, 3.0 * phi) * std::pow(re, -0.5 * (1.0 + 4.0 * phi)))
               : 0.0;
    return 3.0 * std::numbers::pi * in.viscosity * in.diameter * eps * (f0 + f1);
  }
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::DragLawRegistry, "beetstra", coflux::dem::BeetstraDrag)
