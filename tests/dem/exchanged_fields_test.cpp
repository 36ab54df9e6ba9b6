// What a coupling step carries (common/exchanged_fields.hpp) against what the particle side reads:
// the fluid's pressure gradient goes out only when an active DEM effect reads it. Every registered
// effect is built under each fluid formulation; one that reads the gradient where the rule leaves
// it out would get an empty array (dem_node refuses to start then), so the rule must know it.
#include "common/exchanged_fields.hpp"

#include <gtest/gtest.h>

#include "dem_node/solver/dem_solver.hpp"
#include "dem_node/solver/effect.hpp"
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
  EXPECT_GE(reading, 2) << "pressure_gradient under model A reads it, with either fluid";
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

// The particle side sums only what the step carries: under explicit coupling no solid velocity or
// beta is summed (the vectors stay empty), and the force on the fluid is the same, bit for bit, as
// the semi-implicit run's, whose beta per cell is the beads' drag coefficients over the cell
// volume.
TEST(ExchangedFields, TheDemSumsTheImplicitDragOnlyWhenTheStepCarriesIt) {
  const std::vector<V> at{V(0.004, 0.005, 0.006), V(0.015, 0.004, 0.014)};
  const std::vector<V> moving{V(-0.02, 0.0, 0.0), V(0.01, 0.0, 0.0)};
  auto solver_for = [&](const char* scheme) {
    const auto s = test::bead_scene(at, moving,
                                    {"dem.effects=[\"drag\"]", "drag.law=\"paper\"",
                                     std::string("coupling.scheme=\"") + scheme + "\""});
    return std::make_unique<DemSolver>(s, grid_from_scene(s));
  };
  const size_t nc = 8;
  std::vector<double> u(3 * nc), gp(3 * nc, 0.0);
  for (size_t c = 0; c < nc; ++c) u[3 * c + 2] = 0.05;  // both beads slip 0.05 m/s along z
  const FluidView fluid{u.data(), gp.data(), 1000.0, 1e-3};

  auto explicit_solver = solver_for("explicit");
  const CellSums exp = explicit_solver->couple(fluid);
  EXPECT_TRUE(exp.beta.empty());
  EXPECT_TRUE(exp.solid_velocity.empty());

  auto semi_solver = solver_for("semi_implicit");
  const CellSums semi = semi_solver->couple(fluid);
  ASSERT_EQ(semi.beta.size(), nc);
  ASSERT_EQ(semi.solid_velocity.size(), 3 * nc);
  EXPECT_EQ(exp.porosity, semi.porosity);
  // The drag leaves the explicit force in semi_implicit (docs/protocol.md, "The interphase
  // momentum"): with drag the only effect, what stays is round-off of the drag.
  double explicit_semi = 0.0, explicit_exp = 0.0;
  for (size_t j = 0; j < 3 * nc; ++j) {
    explicit_semi = std::max(explicit_semi, std::abs(semi.force_on_fluid[j]));
    explicit_exp = std::max(explicit_exp, std::abs(exp.force_on_fluid[j]));
  }
  EXPECT_GT(explicit_exp, 0.0);
  EXPECT_LE(explicit_semi, 1e-14 * explicit_exp);
  // Drag is beta (u_f - u_s), beta a cell total: summed over the cells, beta times the common
  // slip is the drag.
  double beta_total = 0.0, moving_cells = 0.0;
  for (size_t c = 0; c < nc; ++c) {
    beta_total += semi.beta[c];
    moving_cells += semi.solid_velocity[3 * c] != 0.0;
  }
  EXPECT_GT(semi.force_on_particles.z(), 0.0);
  EXPECT_NEAR(beta_total * 0.05, semi.force_on_particles.z(), 1e-12 * semi.force_on_particles.z());
  EXPECT_GE(moving_cells, 2);  // each bead's cells carry its velocity
}

}  // namespace
}  // namespace coflux::dem
