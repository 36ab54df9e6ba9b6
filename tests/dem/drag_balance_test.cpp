// The 1-D balance of a uniform bed (dem_node/solver/drag_balance.hpp), the figures the v_mf table
// sets beside the runs (docs/validation.md, "v_mf by measurement"), against closed forms written
// independently:
//  * Gidaspow's law is Ergun's beta below eps = 0.8, and under model A a bead's drag carries eps of
//    its buoyant weight (the pressure gradient on its volume the rest), so the law's own v_mf at a
//    packing must be the root of Ergun's equation = (1 - eps)(rho_p - rho_f) g, found here by the
//    quadratic formula; to 1e-9, the bisection's last bits.
//  * the root itself, put back into Ergun's and Kozeny-Carman's gradients, gives the weight.
//  * a model-B law's v_mf and its bed porosity at that velocity are each other's inverse.
#include "dem_node/solver/drag_balance.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/bed_correlations.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

scene::Scene scene_with(std::vector<std::string> sets) {
  sets.push_back("gravity.g=[0.0, 0.0, -9.81]");
  return test::bead_scene({Eigen::Vector3d(0.01, 0.01, 0.01)}, {Eigen::Vector3d::Zero()}, sets);
}

TEST(DragBalance, GidaspowUnderModelAFluidizesWhereErgunCarriesTheWeight) {
  const auto s = scene_with({"drag.law=\"gidaspow\"", "fluid.vans_model=\"A\""});
  const auto law = DragLawRegistry::instance().make("gidaspow", s);
  const BeadInFluid b = bead_in_fluid(s);
  ASSERT_TRUE(b.whole_pressure_gradient);
  for (double eps : {0.38, 0.42, 0.46, 0.6}) {
    const double w = (1 - eps) * (b.particle_density - b.fluid_density) * b.gravity;
    const double a = 1.75 * b.fluid_density * (1 - eps) / (eps * eps * eps * b.diameter);
    const double c =
        150 * b.viscosity * (1 - eps) * (1 - eps) / (eps * eps * eps * b.diameter * b.diameter);
    const double root = (-c + std::sqrt(c * c + 4 * a * w)) / (2 * a);
    const auto u = bed_velocity_at_porosity(*law, b, eps);
    ASSERT_TRUE(u);
    EXPECT_NEAR(*u, root, 1e-9 * root) << "eps " << eps;
    EXPECT_NEAR(ergun_min_fluidization_velocity(eps, b.diameter, b.particle_density,
                                                b.fluid_density, b.viscosity, b.gravity),
                root, 1e-12 * root);
    const auto back = homogeneous_bed_porosity(*law, b, root);
    ASSERT_TRUE(back);
    EXPECT_NEAR(*back, eps, 1e-9);
  }
}

TEST(DragBalance, TheVelocitiesCarryTheWeightInTheirOwnGradients) {
  const double d = 2e-3, rho_p = 2442, rho_f = 1000, mu = 1e-3, g = 9.81;
  for (double eps : {0.4, 0.42, 0.45}) {
    const double w = (1 - eps) * (rho_p - rho_f) * g;
    const double ue = ergun_min_fluidization_velocity(eps, d, rho_p, rho_f, mu, g);
    const double uk = kozeny_carman_min_fluidization_velocity(eps, d, rho_p, rho_f, mu, g);
    EXPECT_NEAR(ergun_pressure_gradient(eps, ue, d, rho_f, mu), w, 1e-12 * w);
    EXPECT_NEAR(kozeny_carman_pressure_gradient(eps, uk, d, mu), w, 1e-12 * w);
    EXPECT_GT(uk, ue);  // no inertial term, and 180 for 150: Kozeny-Carman lies above Ergun here
  }
}

TEST(DragBalance, AModelBLawsVmfAndItsBedPorosityAreInverses) {
  for (const char* name : {"paper", "di_felice"}) {
    const auto s = scene_with({std::string("drag.law=\"") + name + "\""});
    const auto law = DragLawRegistry::instance().make(name, s);
    const BeadInFluid b = bead_in_fluid(s);
    ASSERT_FALSE(b.whole_pressure_gradient);
    for (double eps : {0.4, 0.42, 0.5}) {
      const auto u = bed_velocity_at_porosity(*law, b, eps);
      ASSERT_TRUE(u) << name;
      const double slip = *u / eps;
      EXPECT_NEAR(drag_on_resting_bead(*law, b, eps, slip), b.buoyant_weight(),
                  1e-9 * b.buoyant_weight())
          << name << " eps " << eps;
      const auto back = homogeneous_bed_porosity(*law, b, *u);
      ASSERT_TRUE(back);
      EXPECT_NEAR(*back, eps, 1e-9) << name;
    }
  }
}

}  // namespace
}  // namespace coflux::dem
