// Collisions of 2 mm glass beads under each soft contact model, through the real DemSolver (no
// fluid, no gravity): restitution head-on, rebound and spin of oblique impacts against the
// rigid-body results, energy over many elastic collisions, and the refusal of a step the contact
// cannot resolve.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_node/solver/contacts.hpp"
#include "dem_node/solver/dem_solver.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

using test::bead_mass;
using test::bead_scene;
using test::kDiameter;
using V = Eigen::Vector3d;

constexpr double kR = 0.5 * kDiameter;
constexpr double kYoung = 1e8, kPoisson = 0.25, kStiffness = 1e4;

struct ModelCase {
  std::string name;
  // Contact time of a pair with effective mass m and radius r at impact speed v, from the model's
  // textbook formula, to size the step (each test resolves a contact with 200 substeps).
  double contact_time(double m, double r, double v) const {
    if (name == "linear_spring_dashpot") return std::numbers::pi * std::sqrt(m / kStiffness);
    const double e_star = kYoung / (2 * (1 - kPoisson * kPoisson));
    return 2.9432 * std::pow(15 * m / (16 * e_star * std::sqrt(r)), 0.4) * std::pow(v, -0.2);
  }
};

const std::vector<ModelCase> kModels{{"linear_spring_dashpot"}, {"hertz_mindlin"}};

// The overrides for a model, a step of tc/200 (20 intervals of 10 substeps per contact time).
std::vector<std::string> model_sets(const ModelCase& m, double tc, double v,
                                    std::vector<std::string> more) {
  std::vector<std::string> s{"contacts.model=" + m.name,
                             "contacts.stiffness=" + std::to_string(kStiffness),
                             "contacts.youngs_modulus=" + std::to_string(kYoung),
                             "contacts.poisson_ratio=" + std::to_string(kPoisson),
                             "contacts.max_impact_speed=" + std::to_string(v),
                             "coupling.interval=" + std::to_string(tc / 20.0),
                             "dem.substeps=10"};
  s.insert(s.end(), more.begin(), more.end());
  return s;
}

// Advances until a contact has started and ended again; returns the intervals taken.
int run_one_collision(DemSolver& solver, double dt, int max_intervals = 200000) {
  bool started = false;
  for (int k = 0; k < max_intervals; ++k) {
    solver.advance(dt);
    const bool touching =
        solver.contacts()->touching_pairs() + solver.contacts()->touching_walls() > 0;
    if (touching) started = true;
    if (started && !touching) return k + 1;
  }
  ADD_FAILURE() << "the collision did not end in " << max_intervals << " intervals";
  return max_intervals;
}

double interval_of(const scene::Scene& s) { return s.get_double("coupling.interval"); }

// Head-on: the measured restitution is e to 1% (the velocities are read in free flight before and
// after, where they are exact; the 1% covers the step, tc/200, whose error is O(h/tc)).
TEST(Restitution, HeadOnParticleParticleIsTheScenesWithinOnePercent) {
  for (const auto& model : kModels)
    for (double v : {0.1, 0.5, 2.0}) {
      const double tc = model.contact_time(0.5 * bead_mass(), 0.5 * kR, v);
      const double gap = 0.05 * v * tc;  // touch after a twentieth of a contact time
      const auto s =
          bead_scene({V(0.01 - kR - gap / 2, 0.01, 0.01), V(0.01 + kR + gap / 2, 0.01, 0.01)},
                     {V(v / 2, 0, 0), V(-v / 2, 0, 0)}, model_sets(model, tc, v, {}));
      DemSolver solver(s, grid_from_scene(s));
      run_one_collision(solver, interval_of(s));
      const auto& p = solver.particles();
      const double e = (p.vx[1] - p.vx[0]) / v;
      EXPECT_NEAR(e, 0.9, 0.009) << model.name << " at " << v << " m/s";
      // Momentum is exchanged, never made: the pair's total stays zero to round-off.
      EXPECT_NEAR(p.vx[0] + p.vx[1], 0.0, 1e-12 * v) << model.name;
    }
}

TEST(Restitution, HeadOnParticleWallIsTheScenesWithinOnePercent) {
  for (const auto& model : kModels)
    for (double v : {0.1, 0.5, 2.0}) {
      const double tc = model.contact_time(bead_mass(), kR, v);
      const double gap = 0.05 * v * tc;
      const auto s = bead_scene(
          {V(0.01, 0.01, kR + gap)}, {V(0, 0, -v)},
          model_sets(model, tc, v, {"walls.planes=[\"z_lo\"]", "contacts.wall_restitution=0.8"}));
      DemSolver solver(s, grid_from_scene(s));
      run_one_collision(solver, interval_of(s));
      const double e = solver.particles().vz[0] / v;
      EXPECT_NEAR(e, 0.8, 0.008) << model.name << " at " << v << " m/s";
    }
}

// The column's curved wall and its closed top act like any wall: a bead thrown at the cylinder
// along a diagonal (radially) comes straight back with the wall's restitution, one thrown up at the
// lid comes back down with it.
TEST(Restitution, CylinderWallAndClosedTopReflectWithTheWallsRestitution) {
  const ModelCase model{"hertz_mindlin"};
  const double v = 0.5, tc = model.contact_time(bead_mass(), kR, v);
  const double radius = 0.008, gap = 0.05 * v * tc, c = std::sqrt(0.5);
  const double start = radius - kR - gap;  // distance of the centre from the axis at start
  const auto s =
      bead_scene({V(0.01 + c * start, 0.01 + c * start, 0.01), V(0.01, 0.01, 0.02 - kR - gap)},
                 {V(c * v, c * v, 0), V(0, 0, v)},
                 model_sets(model, tc, v,
                            {"walls.planes=[\"z_hi\"]", "walls.cylinder_axis=[0.01, 0.01]",
                             "walls.cylinder_radius=0.008", "contacts.wall_restitution=0.8"}));
  DemSolver solver(s, grid_from_scene(s));
  EXPECT_EQ(solver.contacts()->walls().size(), 2u);
  run_one_collision(solver, interval_of(s));  // both beads hit at the same time
  const auto& p = solver.particles();
  EXPECT_NEAR(p.vx[0], -0.8 * c * v, 0.01 * 0.8 * v);
  EXPECT_NEAR(p.vy[0], -0.8 * c * v, 0.01 * 0.8 * v);
  EXPECT_NEAR(p.vz[1], -0.8 * v, 0.01 * 0.8 * v);
  EXPECT_NEAR(p.vx[0] - p.vy[0], 0.0, 1e-12);  // radial in, radial out: no sideways push
}

// Oblique impact on the floor, sliding throughout: for a rigid sphere with Coulomb friction the
// tangential impulse is mu (1 + e) m v_n, so
//   v_t' = v_t - mu (1 + e) v_n,  w' r = 5/2 mu (1 + e) v_n,  v_n' = e v_n,
// provided v_t > 7/2 mu (1 + e) v_n (the contact point never stops). Here v_t is three times that.
// The soft contact differs only while the tangential spring loads (a few steps) and where the
// dashpot pulls (F_n < 0, friction off), both well under 1% of the impulse.
TEST(ObliqueImpact, SlidingMatchesTheRigidBodyResult) {
  const double mu = 0.3, e = 0.9, vn = 0.5, vt = 3.0 * 3.5 * mu * (1 + e) * vn;
  for (const auto& model : kModels) {
    const double tc = model.contact_time(bead_mass(), kR, vn);
    const double gap = 0.05 * vn * tc;
    const auto s = bead_scene({V(0.01, 0.01, kR + gap)}, {V(vt, 0, -vn)},
                              model_sets(model, tc, vn,
                                         {"walls.planes=[\"z_lo\"]", "contacts.wall_friction=0.3",
                                          "contacts.wall_restitution=0.9"}));
    DemSolver solver(s, grid_from_scene(s));
    run_one_collision(solver, interval_of(s));
    const auto& p = solver.particles();
    const double jt = mu * (1 + e) * vn;  // tangential impulse per unit mass
    EXPECT_NEAR(vt - p.vx[0], jt, 0.01 * jt) << model.name;
    EXPECT_NEAR(p.wy[0] * kR, 2.5 * jt, 0.01 * 2.5 * jt) << model.name;
    const double angle = std::atan2(vt - jt, e * vn);
    EXPECT_NEAR(std::atan2(p.vx[0], p.vz[0]), angle, 0.01 * angle) << model.name;
    EXPECT_NEAR(p.wx[0], 0.0, 1e-12);
    EXPECT_NEAR(p.wz[0], 0.0, 1e-12);
  }
}

// Oblique impact in the sticking regime with the linear model, e = 1 and k_t = 2/7 k_n. The
// contact point's tangential motion then is a harmonic oscillator of mass 2/7 m (the sphere's
// reduced tangential mass, 1/m + r^2/I = 7/(2m)) and stiffness 2/7 k_n: the same frequency as the
// normal spring. So it ends its half period exactly when the normal contact does, with the
// contact-point velocity reversed, and F_t / F_n = (2/7) v_t / v_n throughout, so it never slips
// when v_t < 7/2 mu v_n. The analytic reference (Walton's "tangential restitution -1"):
//   v_t' = 3/7 v_t,  w' r = 10/7 v_t,  v_n' = v_n.
// Tolerance 1%: the leapfrog phase error over a contact is O((h omega)^2) ~ 2.5e-4 at tc/200.
TEST(ObliqueImpact, StickingWithATangentialSpringReversesTheContactPointVelocity) {
  const double mu = 0.3, vn = 0.5, vt = 0.5 * 3.5 * mu * vn;
  const ModelCase model{"linear_spring_dashpot"};
  const double tc = model.contact_time(bead_mass(), kR, vn);
  const double gap = 0.05 * vn * tc;
  const auto s = bead_scene({V(0.01, 0.01, kR + gap)}, {V(vt, 0, -vn)},
                            model_sets(model, tc, vn,
                                       {"walls.planes=[\"z_lo\"]", "contacts.wall_friction=0.3",
                                        "contacts.wall_restitution=1.0"}));
  DemSolver solver(s, grid_from_scene(s));
  run_one_collision(solver, interval_of(s));
  const auto& p = solver.particles();
  EXPECT_NEAR(p.vx[0], 3.0 / 7.0 * vt, 0.01 * 3.0 / 7.0 * vt);
  EXPECT_NEAR(p.wy[0] * kR, 10.0 / 7.0 * vt, 0.01 * 10.0 / 7.0 * vt);
  EXPECT_NEAR(p.vz[0], vn, 0.01 * vn);
}

// e = 1, no friction: nothing dissipates, and the leapfrog scheme is time-reversible, so every
// elastic collision hands its energy back up to an error that vanishes with the step (measured:
// 3e-5 after 100 collisions at tc/200, 1e-6 at tc/2000 for the linear model, whose force has a kink
// at first touch). Two beads between four walls, 100 collisions or more, with a small step
// (tc/20000): the kinetic energy after them is the initial one within 1e-6 relative.
TEST(Energy, ElasticFrictionlessCollisionsConserveKineticEnergy) {
  for (const auto& model : kModels) {
    const double v = 2.0;
    const double tc = model.contact_time(0.5 * bead_mass(), 0.5 * kR, 2 * v);
    auto sets = model_sets(
        model, tc, 2 * v,
        {"contacts.restitution=1.0", "contacts.wall_restitution=1.0", "contacts.friction=0.0",
         "contacts.wall_friction=0.0", "walls.planes=[\"x_lo\", \"x_hi\", \"y_lo\", \"y_hi\"]",
         "domain.hi=[0.008, 0.005, 0.004]", "domain.cells=[1, 1, 1]"});
    sets.push_back("dem.substeps=1000");
    const auto s = bead_scene({V(0.0025, 0.0025, 0.002), V(0.0055, 0.0026, 0.002)},
                              {V(v, 0.4, 0), V(-v, -0.5, 0)}, sets);
    DemSolver solver(s, grid_from_scene(s));
    const double k0 = solver.kinetic_energy();
    int collisions = 0;
    bool touching = false;
    const double dt = interval_of(s);
    while (collisions < 100 || touching) {
      solver.advance(dt);
      const bool now =
          solver.contacts()->touching_pairs() + solver.contacts()->touching_walls() > 0;
      if (now && !touching) ++collisions;
      touching = now;
    }
    EXPECT_NEAR(solver.kinetic_energy(), k0, 1e-6 * k0) << model.name;
    // Both beads and the walls took part: the pair list met the other bead.
    EXPECT_GT(solver.report()["effects"]["contacts"]["contacts_found"].get<uint64_t>(), 0u);
  }
}

// A step above a tenth of the shortest contact time (two beads, m/2 and r/2, at the declared
// impact speed) is refused at load, naming dem.substeps and stating the limit.
TEST(Stability, SoftStepAboveTheLimitIsRefusedWithTheLimit) {
  const ModelCase lsd{"linear_spring_dashpot"};
  const double m = 0.5 * bead_mass();
  const double beta = std::log(0.9) / std::sqrt(std::log(0.9) * std::log(0.9) +
                                                std::numbers::pi * std::numbers::pi);
  const double limit = 0.1 * lsd.contact_time(m, 0.5 * kR, 1.0) / std::sqrt(1 - beta * beta);
  try {
    const auto s =
        bead_scene({V(0.01, 0.01, 0.01)}, {V(0, 0, 0)},
                   {"contacts.model=linear_spring_dashpot", "contacts.stiffness=1e4",
                    "coupling.interval=" + std::to_string(20 * limit), "dem.substeps=10"});
    DemSolver solver(s, grid_from_scene(s));
    FAIL() << "a step of twice the limit was accepted";
  } catch (const scene::SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dem.substeps"), std::string::npos) << what;
    char expect[64];
    std::snprintf(expect, sizeof expect, "stability limit %.4g s", limit);
    EXPECT_NE(what.find(expect), std::string::npos) << what << "\nexpected: " << expect;
    EXPECT_NE(what.find("dem.substeps >= 20"), std::string::npos) << what;
  }
  // Just below the limit it is accepted.
  const auto ok =
      bead_scene({V(0.01, 0.01, 0.01)}, {V(0, 0, 0)},
                 {"contacts.model=linear_spring_dashpot", "contacts.stiffness=1e4",
                  "coupling.interval=" + std::to_string(9.9 * limit), "dem.substeps=10"});
  EXPECT_NO_THROW(DemSolver(ok, grid_from_scene(ok)));
}

TEST(Stability, UnknownContactModelListsTheKnownOnes) {
  try {
    const auto s = bead_scene({V(0.01, 0.01, 0.01)}, {V(0, 0, 0)}, {"contacts.model=hertz"});
    DemSolver solver(s, grid_from_scene(s));
    FAIL();
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("known: none, nscd, hertz_mindlin, linear_spring_dashpot"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace coflux::dem
