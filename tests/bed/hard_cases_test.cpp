// Hard cases that must stay numerically stable, on the default scene's two-way bed (real
// launcher, coupler, vans fluid_node and dem_node over DDS): each run must finish with status ok
// (no NaN or Inf reached a sample: validation would have refused it), keep every bead inside the
// closed box, conserve the exchanged momentum to round-off, and keep the kinetic energy bounded
// by what gravity and the flow can supply.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

const std::string kBed = COFLUX_SOURCE_DIR "/launch/scenes/fluidized_bed_small.toml";

// The fluid is incompressible: what it holds now, less what it held before the first exchange,
// plus what left through the boundaries, is what the continuity residual let slip. Relative to the
// water that came in through the inlet.
double fluid_volume_slip(const nlohmann::json& summary) {
  const auto& f = summary["counters"]["fluid"];
  return std::abs(f["fluid_volume_change"].get<double>() + f["net_outflow_volume"].get<double>()) /
         f["inlet_volume"].get<double>();
}

// Buoyant weight of n beads of diameter d over the area a: what a fluidized bed's pressure drop
// must carry.
double buoyant_weight_per_area(int n, double d, double rho_p, double a) {
  return n * std::numbers::pi * d * d * d / 6 * (rho_p - 1000.0) * 9.81 / a;
}

// A scene beyond what the method can do must be refused at start, saying which limit.
void expect_refused(const std::vector<std::string>& scene, const std::string& dir,
                    const std::string& message) {
  const auto r = run(scene, fresh_dir(dir));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
}

// What every bed of the default scene's 2,000 beads must show at the end: all beads there, the
// pressure drop carrying their buoyant weight within 2%, beads slow (an rms speed under 0.1 m/s,
// twice the inlet's at most here), the fluid volume kept and the exchange balanced.
void expect_a_steady_bed(const RunResult& r, double rho_p) {
  const auto& m = r.summary["metrics"];
  EXPECT_EQ(m["particle_count"].get<int>(), 2000);
  const double weight = buoyant_weight_per_area(2000, 2e-3, rho_p, 0.02 * 0.02);
  EXPECT_NEAR(m["pressure_drop"].get<double>(), weight, 0.02 * weight);
  const double mass = 2000 * rho_p * std::numbers::pi * 8e-9 / 6;
  EXPECT_LT(m["kinetic_energy"].get<double>(), 0.5 * mass * 0.1 * 0.1);
  EXPECT_LT(fluid_volume_slip(r.summary), 1e-6);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
}

// Particles larger than a fluid cell (1.67 mm cells, 2 mm beads): the kernel porosity model
// spreads each bead over the cells its kernel covers, so eps stays within (min_porosity, 1]
// without a single clamp, and the fluid's continuity still holds to the solver tolerance.
TEST(HardCases, ParticlesLargerThanCellsKeepPorosityInBounds) {
  const auto r = run({kBed, "--set", "domain.cells=[12, 12, 72]", "--set", "scene.duration=0.01",
                      "--set", "output.record_every=0"},
                     fresh_dir("hard-large-particles"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto& c = r.summary["counters"];
  EXPECT_EQ(c["dem"]["porosity_clamps"].get<uint64_t>(), 0u);
  EXPECT_LT(c["fluid"]["max_relative_divergence"].get<double>(), 1e-7);
  EXPECT_EQ(c["fluid"]["unconverged_pressure_solves"].get<uint64_t>(), 0u);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
}

// Eight beads thrown at 1 m/s (the scene's contacts.max_impact_speed) against the four side walls,
// the floor and the closed top of the water-filled box: every bead stays inside (a bead leaving
// the grid stops the run), and the kinetic energy at the end is below what they started with
// (restitution 0.9 and the drag of the water only take energy away; gravity over the box height
// adds at most m g H).
TEST(HardCases, BeadsThrownAtWallsStayInsideAndLoseEnergy) {
  const auto r = run(
      {kBed, "--set", "particles.init=\"list\"", "--set",
       "particles.positions=[[0.003, 0.01, 0.06], [0.017, 0.01, 0.06], [0.01, 0.003, 0.06], "
       "[0.01, 0.017, 0.06], [0.01, 0.01, 0.004], [0.01, 0.01, 0.116], [0.005, 0.005, 0.03], "
       "[0.015, 0.015, 0.09]]",
       "--set",
       "particles.velocities=[[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 1.0, "
       "0.0], [0.0, 0.0, -1.0], [0.0, 0.0, 1.0], [-0.577, -0.577, -0.577], [0.577, 0.577, 0.577]]",
       "--set", "scene.duration=0.05", "--set", "output.record_every=0", "--set",
       "output.metrics=[\"particle_count\", \"kinetic_energy\"]"},
      fresh_dir("hard-thrown"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto& m = r.summary["metrics"];
  EXPECT_EQ(m["particle_count"].get<int>(), 8);
  const double d = 2e-3, mass = 2442 * std::numbers::pi * d * d * d / 6;
  const double start = 8 * 0.5 * mass * 1.0, gravity_bound = 8 * mass * 9.81 * 0.12;
  EXPECT_LT(m["kinetic_energy"].get<double>(), start + gravity_bound);
  EXPECT_LT(m["kinetic_energy"].get<double>(), start);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
}

// Fine particles in a dense bed: 38,000 glass beads of 100 um, held on a cubic lattice (eps 0.548)
// in a periodic square column 2.1 mm across, water rising at 0.2 mm/s (v_mf is 0.34 mm/s). Ergun's
// viscous beta is 5.6e6 kg/(m^3 s), so explicit drag is stable only for intervals below
// 2 rho_f eps / beta = 0.196 ms. At 1 ms explicit is refused at start, naming the limit and the
// factor; semi_implicit (beta on the fluid's diagonal) runs, and the pressure drop is Ergun's at
// the bed's porosity within 3% (on cells of 1.25 pitches with the kernel porosity: the top edge
// costs what it costs in PackedBed's kernel case).
TEST(HardCases, FineParticlesRunSemiImplicitWhereExplicitIsRefused) {
  const std::vector<std::string> bed{source("launch/scenes/packed_bed.toml"),
                                     "--set",
                                     "particles.diameter=1e-4",
                                     "--set",
                                     "particles.lattice_spacing=1.05e-4",
                                     "--set",
                                     "domain.hi=[0.0021, 0.0021, 0.0147]",
                                     "--set",
                                     "particles.lattice_hi=[0.0021, 0.0021, 0.01]",
                                     "--set",
                                     "domain.cells=[8, 8, 56]",
                                     "--set",
                                     "dem.porosity_model=\"kernel\"",
                                     "--set",
                                     "fluid.inlet_velocity=2e-4",
                                     "--set",
                                     "coupling.interval=1e-3",
                                     "--set",
                                     "scene.duration=0.05",
                                     "--set",
                                     "output.average_from=0.025",
                                     "--set",
                                     "output.record_every=0"};
  expect_refused(bed, "hard-fine-explicit",
                 "coupling.interval: 0.001 s is 5.11 times the explicit-drag stability limit dt "
                 "< 2 rho_f eps / beta = 0.000196 s");

  auto semi = bed;
  semi.insert(semi.end(), {"--set", "coupling.scheme=\"semi_implicit\""});
  const auto r = run(semi, fresh_dir("hard-fine-semi"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  const auto& m = r.summary["metrics"];
  EXPECT_EQ(m["particle_count"].get<int>(), 38000);
  const double eps = m["bed_porosity"].get<double>(), h = m["bed_height"].get<double>();
  const double u = 2e-4, d = 1e-4, mu = 1e-3, rho = 1000;
  const double ergun = h * (150 * mu * (1 - eps) * (1 - eps) * u / (eps * eps * eps * d * d) +
                            1.75 * rho * (1 - eps) * u * u / (eps * eps * eps * d));
  EXPECT_NEAR(m["pressure_drop"].get<double>(), ergun, 0.03 * ergun);
  EXPECT_LT(fluid_volume_slip(r.summary), 1e-6);
  // The semi-implicit fluid takes the drag with its own cell velocity, the beads with the velocity
  // interpolated to them; the difference of interval k goes back to the fluid in k+1, so all that
  // stays unbalanced at the end is the last interval's: below the worst interval's share of N.
  const auto& b = r.summary["balance"];
  EXPECT_LE(b["cumulative_rel_imbalance"].get<double>(),
            2.0 * b["max_rel_imbalance"].get<double>() / 50);
}

// The densest packing: 2,000 beads on a face-centred cubic lattice at 1.05 d (porosity 0.360, that
// of the densest random packings), hit at t = 0 by water at 0.051 m/s, three times the bed's v_mf
// from Ergun at eps 0.36 (0.017 m/s). The bed lifts as a plug, breaks up and fluidizes; by the
// second half second its pressure drop must carry its buoyant weight within 2%, and no bead may
// move faster on average than a few times the inlet velocity.
TEST(HardCases, DensestPackingStartedImpulsivelyAtThreeTimesVmfFluidizes) {
  const auto r =
      run({kBed, "--set", "particles.lattice_kind=\"fcc\"", "--set", "fluid.inlet_velocity=0.051",
           "--set", "output.average_from=0.5", "--set", "output.record_every=0", "--set",
           "output.metrics=[\"pressure_drop\", \"bed_height\", \"particle_count\", "
           "\"kinetic_energy\"]"},
          fresh_dir("hard-densest"), std::chrono::seconds(300));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  expect_a_steady_bed(r, 2442);
}

// NSCD at its largest allowed step: the skin (0.2 mm) must cover 2 h v at the highest impact speed
// the scene declares. The fluidized bed's beads move at a few cm/s (rms 2.3 cm/s), so 0.5 m/s is
// declared, and h = skin / 2 v = 0.2 ms: one step per coupling interval. Declaring 1 m/s with that
// step is refused with the bound. Restitution 0.9, the default scene's 2,000 beads fluidized at
// 0.05 m/s, for 1 s: the bed must carry its buoyant weight within 2%, every step's sweeps must
// converge and the beads stay slow. (The sweeps stop at 1e-3 instead of the default 1e-6, a
// tenth of the sweeps: the pressure drop was 296.81 Pa at 1e-3, 296.88 at 1e-4 and at 1e-6.)
TEST(HardCases, NscdAtItsLargestStepStaysStableForOneSecond) {
  std::vector<std::string> bed{kBed,
                               "--set",
                               "contacts.model=\"nscd\"",
                               "--set",
                               "contacts.restitution=0.9",
                               "--set",
                               "contacts.nscd_tolerance=1e-3",
                               "--set",
                               "dem.substeps=1",
                               "--set",
                               "output.average_from=0.5",
                               "--set",
                               "output.record_every=0",
                               "--set",
                               "output.metrics=[\"pressure_drop\", \"bed_height\", "
                               "\"particle_count\", \"kinetic_energy\"]"};
  auto too_fast = bed;
  too_fast.insert(too_fast.end(), {"--set", "contacts.max_impact_speed=1.0"});
  expect_refused(too_fast, "hard-nscd-refused",
                 "contacts.neighbour_skin: NSCD sees only pairs within half the skin, so the skin "
                 "must be at least 2 h v = 0.0004 m");

  bed.insert(bed.end(), {"--set", "contacts.max_impact_speed=0.5"});
  const auto r = run(bed, fresh_dir("hard-nscd"), std::chrono::seconds(500));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  expect_a_steady_bed(r, 2442);
  EXPECT_EQ(r.summary["effects"]["dem"]["nscd"]["unconverged_steps"].get<uint64_t>(), 0u);
}

// The paper's own DEM: hard discs (NSCD) in the 2-D bed (launch/scenes/fluidized_bed_2d.toml,
// 1,000 discs in a slab one bead thick fluidized at 0.06 m/s), one step per interval at the
// bound of the skin as above, restitution 0.9. The scene's check holds its pressure drop to the
// discs' buoyant weight over the slab's cross-section within 2%, as for its soft contacts; every
// step's sweeps must converge.
TEST(HardCases, NscdDiscBedCarriesItsBuoyantWeight) {
  const auto r =
      run({source("launch/scenes/fluidized_bed_2d.toml"), "--set", "contacts.model=\"nscd\"",
           "--set", "contacts.nscd_tolerance=1e-3", "--set", "dem.substeps=1", "--set",
           "contacts.max_impact_speed=0.5", "--set", "output.record_every=0"},
          fresh_dir("hard-nscd-discs"), std::chrono::seconds(500));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  ASSERT_EQ(r.summary["checks"].size(), 1u);
  const auto& c = r.summary["checks"][0];
  EXPECT_EQ(c["figure"], "pressure_drop");
  EXPECT_TRUE(c["pass"].get<bool>()) << c.dump(2);
  std::printf("NSCD discs: dP %.2f Pa against %.2f Pa (%+.2f%%)\n", c["computed"].get<double>(),
              c["expected"].get<double>(), 100 * c["error"].get<double>());
  EXPECT_EQ(r.summary["effects"]["dem"]["nscd"]["unconverged_steps"].get<uint64_t>(), 0u);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
}

// Particles leaving through an outlet: the small bed with its top open (no DEM wall at z_hi, the
// fluid's outlet there). Four beads shot up at 1 m/s from 8 mm below the top leave through it
// (water slows a 2 mm bead from 1 m/s over about 20 mm); four moving sideways stay. Those that
// leave are removed between intervals and counted with their volume; the run goes on with the
// rest, the record's later rows hold four beads and ParaView's file says so.
TEST(HardCases, ParticlesLeavingThroughTheOutletAreRemovedAndCounted) {
  const std::string out = fresh_dir("hard-outlet");
  const auto r = run(
      {kBed, "--set", "walls.planes=[\"x_lo\", \"x_hi\", \"y_lo\", \"y_hi\", \"z_lo\"]", "--set",
       "particles.init=\"list\"", "--set",
       "particles.positions=[[0.005, 0.005, 0.112], [0.015, 0.005, 0.112], [0.005, 0.015, 0.112], "
       "[0.015, 0.015, 0.112], [0.005, 0.01, 0.03], [0.015, 0.01, 0.03], [0.01, 0.005, 0.06], "
       "[0.01, 0.015, 0.06]]",
       "--set",
       "particles.velocities=[[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0], "
       "[0.5, 0.0, 0.0], [-0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, -0.5, 0.0]]",
       "--set", "scene.duration=0.05", "--set", "output.record_every=25", "--set",
       "output.metrics=[\"particle_count\", \"kinetic_energy\"]"},
      out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  EXPECT_EQ(r.summary["metrics"]["particle_count"].get<int>(), 4);
  const auto& dem = r.summary["counters"]["dem"];
  EXPECT_EQ(dem["removed_at_outlets"].get<uint64_t>(), 4u);
  const double vp = std::numbers::pi * 8e-9 / 6;
  EXPECT_NEAR(dem["removed_volume"].get<double>(), 4 * vp, 1e-12 * vp);
  EXPECT_LT(fluid_volume_slip(r.summary), 1e-6);
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
  // The first frame shows all eight, the last the four that stayed.
  const std::string xdmf = read_file(out + "/run.xdmf");
  const std::string points = "TopologyType=\"Polyvertex\" NumberOfElements=";
  EXPECT_NE(xdmf.find(points + "\"8\""), std::string::npos);
  const size_t last = xdmf.rfind(points);
  ASSERT_NE(last, std::string::npos);
  EXPECT_EQ(xdmf.substr(last + points.size(), 3), "\"4\"");
}

// Beads nearly as light as the water (rho_p = 1050 kg/m^3) with virtual mass on: half their volume
// of water rides along, and the added inertia is taken implicitly, so the bed fluidized at
// 0.01 m/s (a third of the beads' terminal velocity) stays stable for 1 s. Virtual mass changes
// how a bed moves, not what holds it up: the mean pressure drop must be that of the same bed
// without it within 0.1%, and the buoyant weight (10.3 Pa) plus what the box's walls take from the
// rising water, within 3% (the walls' share is 2.3% of so light a bed: 10.51 Pa both ways when
// tried). The fluid takes each interval's reaction of the added inertia with the next exchange,
// and the DEM says so (NodeStatus.impulse_deferred): the audit balances every interval to
// round-off, and only the last interval's reaction is still owed at the end. (Eleven substeps: the
// lighter bead's Hertz contact is shorter, 0.19 ms at 1 m/s.)
TEST(HardCases, LightBeadsWithVirtualMassFluidizeStably) {
  auto light = [](bool virtual_mass) {
    return run({kBed, "--set", "particles.density=1050", "--set",
                std::string("dem.effects=[\"gravity\", \"pressure_gradient\", \"drag\"") +
                    (virtual_mass ? ", \"virtual_mass\"]" : "]"),
                "--set", "fluid.inlet_velocity=0.01", "--set", "dem.substeps=11", "--set",
                "output.average_from=0.5", "--set", "output.record_every=0", "--set",
                "output.metrics=[\"pressure_drop\", \"bed_height\", \"particle_count\", "
                "\"kinetic_energy\"]"},
               fresh_dir(virtual_mass ? "hard-light-vm" : "hard-light"), std::chrono::seconds(300));
  };
  const auto r = light(true), plain = light(false);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "ok") << r.summary.dump(2);
  const auto& m = r.summary["metrics"];
  EXPECT_EQ(m["particle_count"].get<int>(), 2000);
  const double weight = buoyant_weight_per_area(2000, 2e-3, 1050, 0.02 * 0.02);
  const double dp = m["pressure_drop"].get<double>(),
               dp_plain = plain.summary["metrics"]["pressure_drop"].get<double>();
  EXPECT_NEAR(dp, dp_plain, 1e-3 * dp_plain);
  EXPECT_NEAR(dp, weight, 0.03 * weight);
  const double mass = 2000 * 1050 * std::numbers::pi * 8e-9 / 6;
  EXPECT_LT(m["kinetic_energy"].get<double>(), 0.5 * mass * 0.1 * 0.1);
  EXPECT_GT(r.summary["effects"]["dem"]["virtual_mass"]["calls"].get<uint64_t>(), 0u);
  EXPECT_LT(fluid_volume_slip(r.summary), 1e-6);
  const auto& b = r.summary["balance"];
  EXPECT_LE(b["max_rel_imbalance"].get<double>(), 1e-10);
  EXPECT_LE(b["cumulative_rel_imbalance"].get<double>(), 1e-10);
  EXPECT_GT(std::abs(b["deferred_at_end"][2].get<double>()), 0.0);
}

}  // namespace
}  // namespace coflux::test
