// What a coupling step carries (common/exchanged_fields.hpp) against what the particle side reads:
// the fluid's pressure gradient goes out only when an active DEM effect reads it. Every registered
// effect is built under each fluid formulation; one that reads the gradient where the rule leaves
// it out would get an empty array (dem_node refuses to start then), so the rule must know it.
#include "common/exchanged_fields.hpp"

#include <gtest/gtest.h>

#include "dem_node/dem_solver.hpp"
#include "dem_node/effect.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

using V = Eigen::Vector3d;

scene::Scene with_effect(const std::string& effect, const std::string& model,
                         const std::string& formulation, const std::string& scheme) {
  return test::bead_scene(
      {V(0.01, 0.01, 0.01)}, {V(0, 0, 0)},
      {"dem.effects=[\"" + effect + "\"]", "fluid.model=\"" + model + "\"",
       "fluid.vans_model=\"" + formulation + "\"", "coupling.scheme=\"" + scheme + "\""});
}

TEST(ExchangedFields, EveryEffectThatReadsThePressureGradientGetsIt) {
  int built = 0, reading = 0;
  for (const auto& effect : EffectRegistry::instance().names())
    for (const char* model : {"vans", "reservoir"})
      for (const char* formulation : {"A", "B"}) {
        std::unique_ptr<DemSolver> solver;
        const auto s = with_effect(effect, model, formulation, "explicit");
        try {
          solver = std::make_unique<DemSolver>(s, grid_from_scene(s));
        } catch (const std::exception&) {
          continue;  // an effect this bare scene cannot hold (it names the key it lacks)
        }
        ++built;
        if (!solver->reads_pressure_gradient()) continue;
        ++reading;
        EXPECT_TRUE(exchanged_fields(s).pressure_gradient)
            << effect << " reads the pressure gradient under " << model << " " << formulation
            << ", but the exchange leaves it out";
      }
  EXPECT_GE(built, 8) << "too few effects built to mean anything";
  EXPECT_GE(reading, 3) << "pressure_gradient under model A and the reservoir read it";
}

TEST(ExchangedFields, ModelBLeavesTheGradientOutAndOnlySemiImplicitCarriesTheImplicitDrag) {
  auto x = exchanged_fields(with_effect("pressure_gradient", "vans", "B", "explicit"));
  EXPECT_FALSE(x.pressure_gradient);  // buoyancy only: rho_f g, from the header's density
  EXPECT_FALSE(x.implicit_drag);
  x = exchanged_fields(with_effect("pressure_gradient", "vans", "A", "semi_implicit"));
  EXPECT_TRUE(x.pressure_gradient);
  EXPECT_TRUE(x.implicit_drag);
  x = exchanged_fields(with_effect("drag", "vans", "A", "one_way"));
  EXPECT_FALSE(x.pressure_gradient);  // no effect takes it
  EXPECT_FALSE(x.implicit_drag);
}

}  // namespace
}  // namespace coflux::dem
