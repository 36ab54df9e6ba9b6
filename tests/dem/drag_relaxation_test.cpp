// The particle side's limit on the coupling interval (dem_node/solver/scene_check.cpp,
// check_drag_relaxation): the DEM holds each bead's drag at its velocity of the interval's start,
// so over an interval dt its slip relaxes by the factor 1 - dt / tau each interval, tau =
// (m + m_a) / c. A 50 um glass bead settling in still water (tau about 0.14 ms, Re 0.07, the drag
// all but linear): at dt = 1.8 tau the DEM's slip must alternate about the terminal velocity,
// shrinking by 0.8 an interval, which puts the bound of stability at 2 tau; the scene check must
// refuse 2.1 tau naming the limit and accept 1.9 tau. With dem.drag_update = "substep" the drag
// follows the bead through the substeps: at the same interval it must approach the terminal
// velocity without overshoot, as the exact exponential does to the substeps' first order, and a
// run stopped between two intervals must go on bit for bit (the reaction it owes the fluid is in
// the checkpoint).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"
#include "common/state_block.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "dem_node/solver/drag_law.hpp"

namespace coflux::dem {
namespace {

constexpr double kD = 5e-5, kRhoP = 2442.0, kRhoF = 1000.0, kMu = 1e-3;

std::string real(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

scene::Scene bead(double interval, std::vector<std::string> sets = {}) {
  sets.insert(sets.end(), {"particles.diameter=5e-5", "coupling.interval=" + real(interval),
                           "scene.duration=1.0"});
  return scene::Scene::load_file(COFLUX_SOURCE_DIR "/launch/scenes/settling_sphere.toml", sets);
}

// Still water with its hydrostatic gradient on the scene's grid.
struct StillWater {
  explicit StillWater(const Grid& g) : u(3 * g.cells(), 0.0), gp(3 * g.cells(), 0.0) {
    for (size_t c = 0; c < g.cells(); ++c) gp[3 * c + 2] = kRhoF * -9.81;
  }
  std::vector<double> u, gp;
  FluidView view() const { return {u.data(), gp.data(), kRhoF, kMu}; }
};

std::vector<double> settle(DemSolver& solver, const FluidView& water, double dt, int intervals) {
  std::vector<double> vz;
  for (int k = 0; k < intervals; ++k) {
    solver.couple(water);
    solver.advance(dt);
    vz.push_back(solver.particles().vz[0]);
  }
  return vz;
}

double bead_mass() { return kRhoP * std::numbers::pi * kD * kD * kD / 6.0; }

// tau = m / c, c the scene's drag law at zero slip alone in water.
double relaxation_time() {
  const auto s = bead(1e-5);
  const auto law = DragLawRegistry::instance().make(s.get_string("drag.law"), s);
  const double c = law->coefficient({kD, 0.0, 1.0, kRhoF, kMu});
  // At zero slip alone the paper's law is Stokes's drag, 3 pi mu d.
  EXPECT_NEAR(c / (3 * std::numbers::pi * kMu * kD), 1.0, 1e-9);
  return bead_mass() / c;
}

TEST(DragRelaxation, AtNineTenthsOfTheLimitTheSlipAlternatesAndShrinksByOneMinusDtOverTau) {
  const double tau = relaxation_time(), dt = 1.8 * tau;
  const auto s = bead(dt);
  const Grid g = grid_from_scene(s);
  DemSolver solver(s, g);
  const auto vz = settle(solver, StillWater(g).view(), dt, 300);
  const double terminal = vz.back();
  ASSERT_LT(terminal, -1e-3);  // it settles, at about 1.3 mm/s
  // Linearized about the terminal slip w_t, the drag's slope dF/dw exceeds c(0) as the law grows
  // with Re (0.07 here), so each interval multiplies the deviation by 1 - dt F'(w_t) / m, a little
  // below 1 - 1.8 = -0.8; far from the start, where the deviation is small enough for the
  // linearization, the DEM's ratio must be that to 0.02.
  const auto law = DragLawRegistry::instance().make(s.get_string("drag.law"), s);
  auto drag = [&](double w) { return law->coefficient({kD, w, 1.0, kRhoF, kMu}) * w; };
  const double w = -terminal, dw = 1e-3 * w;
  const double slope = (drag(w + dw) - drag(w - dw)) / (2 * dw);
  const double predicted = 1.0 - dt * slope / bead_mass();
  EXPECT_LT(predicted, -0.8);
  EXPECT_GT(predicted, -0.95);
  for (int k = 20; k < 28; ++k) {
    const double ratio = (vz[size_t(k + 1)] - terminal) / (vz[size_t(k)] - terminal);
    EXPECT_NEAR(ratio, predicted, 0.02) << "interval " << k;
  }
}

// The check takes tau where the bead settles alone (the law's slope there is a few per cent above
// its zero-slip coefficient at Re 0.07): found here by bisection of the force balance and a
// centred difference of its own.
TEST(DragRelaxation, TheSceneCheckRefusesAnIntervalAboveTwiceTheRelaxationTime) {
  const auto s = bead(1e-5);
  const auto law = DragLawRegistry::instance().make(s.get_string("drag.law"), s);
  auto force = [&](double w) { return law->coefficient({kD, w, 1.0, kRhoF, kMu}) * w; };
  const double weight = (kRhoP - kRhoF) * 9.81 * std::numbers::pi * kD * kD * kD / 6.0;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) (force(0.5 * (lo + hi)) < weight ? lo : hi) = 0.5 * (lo + hi);
  const double vt = 0.5 * (lo + hi);
  const double slope = (force(vt * (1 + 1e-4)) - force(vt * (1 - 1e-4))) / (2e-4 * vt);
  const double tau = bead_mass() / slope;
  EXPECT_LT(tau, relaxation_time());
  EXPECT_GT(tau, 0.9 * relaxation_time());
  try {
    DemSolver solver(bead(2.1 * tau), grid_from_scene(bead(2.1 * tau)));
    FAIL() << "an interval of 2.1 tau was accepted";
  } catch (const scene::SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("coupling.interval: "), std::string::npos) << what;
    EXPECT_NE(what.find("is 1.05 times the particles' drag relaxation limit"), std::string::npos)
        << what;
    EXPECT_NE(what.find("settling alone"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(DemSolver(bead(1.9 * tau), grid_from_scene(bead(1.9 * tau))));
}

TEST(DragRelaxation, DragUpdatedEverySubstepFollowsTheExactApproachWithoutOvershoot) {
  const double tau = relaxation_time(), dt = 1.8 * tau;
  const auto s = bead(dt, {"dem.drag_update=\"substep\"", "dem.substeps=20"});
  const Grid g = grid_from_scene(s);
  DemSolver held(bead(dt), g), followed(s, g);
  const StillWater water(g);
  const auto a = settle(held, water.view(), dt, 300), b = settle(followed, water.view(), dt, 300);
  const double terminal = a.back();
  // The same terminal velocity: at rest relative to it, the drag does not change in a substep.
  EXPECT_NEAR(b.back(), terminal, 1e-12 * std::abs(terminal));
  // After one interval from rest: held, the drag of zero slip overshoots by 0.8 (v = 1.8 v_t for
  // a linear drag); followed, v_t (1 - (1 - h / tau)^20) = 0.842 v_t against the exact
  // 1 - exp(-1.8) = 0.835 (the law's growth with slip, 4%, moves both a little).
  EXPECT_GT(a[0] / terminal, 1.6);
  EXPECT_NEAR(b[0] / terminal, 1.0 - std::exp(-1.8), 0.03);
  for (size_t k = 0; k < 20; ++k) EXPECT_LE(b[k] / terminal, 1.0 + 1e-9) << k;  // no overshoot
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(DragRelaxation, ARunWithDragUpdatedEverySubstepResumesBitForBit) {
  const double dt = 1e-4;
  const auto s = bead(dt, {"dem.drag_update=\"substep\""});
  const Grid g = grid_from_scene(s);
  const StillWater water(g);
  DemSolver whole(s, g), second(s, g);
  settle(whole, water.view(), dt, 4);
  // Settling from rest, the bead still accelerates: the next exchange owes the fluid a reaction.
  EXPECT_GT(whole.deferred_impulse().norm(), 0.0);
  StateBlock st;
  whole.save_state(st);
  second.load_state(st);
  // The next exchange's sums carry that reaction, in the resumed run as in the whole one.
  const auto& a = whole.couple(water.view()).force_on_fluid;
  const auto& b = second.couple(water.view()).force_on_fluid;
  ASSERT_EQ(a.size(), b.size());
  for (size_t j = 0; j < a.size(); ++j) ASSERT_TRUE(same_bits(a[j], b[j])) << j;
  whole.advance(dt);
  second.advance(dt);
  const auto rest_a = settle(whole, water.view(), dt, 5),
             rest_b = settle(second, water.view(), dt, 5);
  EXPECT_TRUE(same_bits(rest_a.back(), rest_b.back()));
  EXPECT_TRUE(same_bits(second.fluid_forces().fz[0], whole.fluid_forces().fz[0]));
}

}  // namespace
}  // namespace coflux::dem
