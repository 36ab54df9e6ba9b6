// The coupling schemes end to end on the settling sphere (real launcher, coupler, nodes over
// DDS): explicit and semi_implicit must both give the drag law's terminal velocity within 0.5%
// (the bisection of run_helpers.hpp, independent of the solver) with the exchanged momentum
// balanced to 1e-12; one_way must leave the fluid without any particle force and say so in the
// balance (no enforcement, relative imbalance 1).
#include <gtest/gtest.h>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

double expected_terminal_velocity() {
  const double d = 2e-3, vcell = 0.02 * 0.02 * 0.02;
  const double eps = 1.0 - std::numbers::pi * d * d * d / 6.0 / vcell;
  return paper_terminal_velocity(d, 2442, 1000, 1e-3, 9.81, eps, 4.7);
}

// Every wait blocks until a sample or a liveliness change it has not seen: a process wakes a few
// times a step (its command, the peer's fields, the statuses and record copies the coupler takes).
// A wait that spun on a condition nobody consumed (a sample another wait takes later, a liveliness
// change at the handshake) woke tens to hundreds of times a step before msgs::Bus::wait consumed
// them; 20 a step, plus 200 for the start and the end, is well above the first and far below the
// second.
void expect_waits_do_not_spin(const nlohmann::json& summary) {
  const double steps = summary["steps"].get<double>();
  const auto& t = summary["timing"];
  for (const auto& [who, wakeups] :
       {std::pair{"coupler", t["wakeups"]}, std::pair{"fluid", t["fluid"]["wakeups"]},
        std::pair{"dem", t["dem"]["wakeups"]}})
    EXPECT_LE(wakeups.get<double>(), 20 * steps + 200) << who << " over " << steps << " steps";
}

class Scheme : public ::testing::TestWithParam<std::string> {};

TEST_P(Scheme, SettlingSphereReachesTerminalVelocityWithBalancedMomentum) {
  const std::string out = fresh_dir("scheme-" + GetParam());
  const auto r =
      run({source("launch/scenes/settling_sphere.toml"), "--set", "coupling.scheme=" + GetParam()},
          out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary["scheme"], GetParam());
  const double expected = expected_terminal_velocity();
  EXPECT_NEAR(r.summary["metrics"]["terminal_velocity"].get<double>(), expected, 0.005 * expected);
  EXPECT_LE(r.summary["balance"]["max_rel_imbalance"].get<double>(), 1e-12);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
  EXPECT_EQ(r.summary["balance"]["enforced"], true);
  // The particles received momentum: an audit of nothing would pass trivially.
  EXPECT_GT(r.summary["balance"]["cum_impulse_particles"][2].get<double>(), 1e-5);
  expect_waits_do_not_spin(r.summary);
}

INSTANTIATE_TEST_SUITE_P(TwoWay, Scheme, ::testing::Values("explicit", "semi_implicit"));

TEST(OneWay, FluidIgnoresTheParticlesAndTheBalanceSaysSo) {
  const std::string out = fresh_dir("scheme-one-way");
  const auto r =
      run({source("launch/scenes/settling_sphere.toml"), "--set", "coupling.scheme=one_way"}, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto& b = r.summary["balance"];
  // The fluid model was advanced with no particle force: it received exactly nothing, and the
  // coupler handed nothing back to it.
  for (int a = 0; a < 3; ++a) EXPECT_EQ(b["cum_impulse_fluid"][a].get<double>(), 0.0);
  for (int a = 0; a < 3; ++a)
    EXPECT_EQ(r.summary["counters"]["fluid"]["momentum_source_total"][a].get<double>(), 0.0);
  EXPECT_EQ(b["enforced"], false);
  // The particles still feel the fluid (drag, buoyancy): all of it unbalanced, by definition.
  EXPECT_GT(b["cum_impulse_particles"][2].get<double>(), 1e-5);
  EXPECT_EQ(b["max_rel_imbalance"].get<double>(), 1.0);
  EXPECT_EQ(b["cumulative_rel_imbalance"].get<double>(), 1.0);
  // The reservoir does not respond to the particles anyway, so the bead settles as before.
  const double expected = expected_terminal_velocity();
  EXPECT_NEAR(r.summary["metrics"]["terminal_velocity"].get<double>(), expected, 0.005 * expected);
}

}  // namespace
}  // namespace coflux::test
