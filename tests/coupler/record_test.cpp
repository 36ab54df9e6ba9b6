// The run record (coupler/recorder.hpp): a real run of the settling sphere writes run.h5, read
// back here through the HDF5 wrapper, and run.xdmf. The recorded samples must be those the nodes
// exchanged (checked against facts the physics fixes: the hydrostatic pressure gradient, the
// bead's porosity, Scheme 3, a lone bead's solid velocity equal to its snapshot velocity), the
// balance must be the one the summary reports, and a coupler killed mid-run must leave a file
// that reads up to its last complete step.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <map>
#include <numbers>
#include <regex>
#include <thread>

#include "common/h5/checkpoint_file.hpp"
#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

using h5::Dataset;
using h5::File;
using h5::Group;

Dataset dataset(const File& f, const std::string& path) {
  // "/a/b/name" -> group a, group b, dataset name
  Group g = f.root().open_group(path.substr(1, path.find('/', 1) - 1));
  std::string rest = path.substr(path.find('/', 1) + 1);
  while (rest.find('/') != std::string::npos) {
    g = g.open_group(rest.substr(0, rest.find('/')));
    rest = rest.substr(rest.find('/') + 1);
  }
  return g.open_dataset(rest);
}

std::vector<double> row(const File& f, const std::string& path, uint64_t r) {
  std::vector<double> v;
  dataset(f, path).read_row(r, v);
  return v;
}

// A scene of any size: 3,000 listed beads make a canonical text of over 64 KiB, more than an HDF5
// attribute in compact storage holds. The run records it, checkpoints it and ends ok, and both
// files give the text back whole.
TEST(Record, ASceneOverSixtyFourKiBIsRecordedAndCheckpointedWhole) {
  std::string text = read_file(source("launch/scenes/settling_sphere.toml"));
  std::string beads = "positions = [";
  for (int i = 0; i < 3000; ++i) {
    char b[96];
    std::snprintf(b, sizeof b, "%s[%.4f, %.4f, %.4f]", i ? ", " : "", 0.0045 + 0.003 * (i % 30),
                  0.0045 + 0.003 * ((i / 30) % 30), 0.5 + 0.003 * (i / 900));
    beads += b;
  }
  beads += "]";
  const std::string one = "positions = [[0.05, 0.05, 0.95]]";
  ASSERT_NE(text.find(one), std::string::npos);
  text.replace(text.find(one), one.size(), beads);
  const std::string dir = fresh_dir("record-big-scene");
  const std::string scene_file = dir + "/big.toml";
  std::ofstream(scene_file) << text;
  const auto r = run({scene_file, "--set", "scene.duration=0.02", "--set", "output.record_every=1",
                      "--set", "output.checkpoint_every=10", "--set", "output.metrics=[]"},
                     dir);
  ASSERT_EQ(r.exit_code, 0) << r.output << read_file(dir + "/coupler.log");
  const File f = File::open_read(dir + "/run.h5");
  const std::string canonical = f.root().open_group("scene").string_attribute("canonical");
  EXPECT_GT(canonical.size(), 65536u);
  EXPECT_GE(std::count(canonical.begin(), canonical.end(), '['), 3001);  // every bead
  EXPECT_EQ(f.root().open_group("scene").string_attribute("original"), text);
  const auto c =
      checkpoint::read(dir + "/checkpoints/" + checkpoint::step_dir_name(10) + "/coupler.h5");
  EXPECT_EQ(c.header.scene_text, canonical);
}

TEST(Record, EveryExchangedFieldOfTheSettlingSphereIsRecorded) {
  const std::string out = fresh_dir("record");
  constexpr uint64_t kSteps = 200;  // 0.2 s at 1 ms: the bead is still accelerating
  constexpr double kDt = 1e-3;
  // Formulation A: the bead reads the whole pressure gradient, so the fluid sends it too.
  const auto r = run({source("launch/scenes/settling_sphere.toml"), "--set", "scene.duration=0.2",
                      "--set", "fluid.vans_model=\"A\""},
                     out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(out + "/run.h5"));
  const File f = File::open_read(out + "/run.h5");

  EXPECT_EQ(f.root().string_attribute("format"), "coflux-run 1");
  EXPECT_EQ(f.root().string_attribute("scheme"), "explicit");
  EXPECT_EQ(f.root().string_attribute("run_id"), r.summary["run_id"].get<std::string>());
  const Group sc = f.root().open_group("scene");
  EXPECT_NE(sc.string_attribute("canonical").find("name = \"settling_sphere\""), std::string::npos);
  EXPECT_EQ(sc.string_attribute("original"),
            read_file(source("launch/scenes/settling_sphere.toml")));
  const Group grid = f.root().open_group("grid");
  EXPECT_EQ(grid.u64_attribute("cells"), (std::vector<uint64_t>{5, 5, 50}));
  EXPECT_EQ(grid.double_attribute("hi"), (std::vector<double>{0.1, 0.1, 1.0}));

  // complete_rows: the steps and balance rows flushed whole before the kill.
  ASSERT_TRUE(f.root().has_attribute("complete_rows"));
  auto steps = dataset(f, "/steps/step").read_all_u64();
  const auto complete = f.root().u64_attribute("complete_rows");
  ASSERT_LE(complete.at(0), steps.size());
  steps.resize(complete.at(0));
  const auto times = dataset(f, "/steps/time").read_all_double();
  ASSERT_EQ(steps.size(), kSteps);
  ASSERT_EQ(dataset(f, "/balance/step").rows(), kSteps);
  for (uint64_t k = 0; k < kSteps; ++k) {
    EXPECT_EQ(steps[k], k);
    EXPECT_EQ(times[k], double(k) * kDt);  // the coupler's t_k, computed the same way
  }
  for (const char* p :
       {"/fields/fluid/velocity", "/fields/fluid/pressure_gradient", "/fields/particles/porosity",
        "/fields/particles/force_on_fluid", "/particles/position", "/particles/velocity"})
    EXPECT_EQ(dataset(f, p).rows(), kSteps) << p;
  // Explicit coupling: the fluid reads no implicit drag, so the exchange carries no solid velocity
  // or beta and the record has none (the reservoir's particles take its whole pressure gradient,
  // which is therefore exchanged and recorded).
  EXPECT_FALSE(f.root().open_group("fields").open_group("particles").has("solid_velocity"));
  EXPECT_FALSE(f.root().open_group("fields").open_group("particles").has("beta"));

  const double d = 2e-3, vcell = 0.02 * 0.02 * 0.02;
  const double eps_bead = 1.0 - std::numbers::pi * d * d * d / 6.0 / vcell;
  for (uint64_t k : {uint64_t(0), uint64_t(99), kSteps - 1}) {
    // Still water: u_f = 0 and grad p = rho_f g in every cell (the reservoir's hydrostatics).
    const auto gp = row(f, "/fields/fluid/pressure_gradient", k);
    for (size_t c = 0; c < gp.size() / 3; ++c)
      EXPECT_DOUBLE_EQ(gp[3 * c + 2], -9810.0) << "cell " << c;
    for (double u : row(f, "/fields/fluid/velocity", k)) EXPECT_EQ(u, 0.0);
    // The pressure, for the record alone: hydrostatic, rho_f g.(x - lo) at each cell's centre.
    const auto pressure = row(f, "/fields/fluid/pressure", k);
    ASSERT_EQ(pressure.size(), 1250u);
    for (size_t c = 0; c < pressure.size(); ++c)
      EXPECT_DOUBLE_EQ(pressure[c], -9810.0 * 0.02 * (double(c / 25) + 0.5)) << "cell " << c;

    // The bead's cell, from its recorded position (20 mm cells, 5 x 5 x 50).
    const auto x = row(f, "/particles/position", k);
    const size_t cell = size_t(x[0] / 0.02) + 5 * (size_t(x[1] / 0.02) + 5 * size_t(x[2] / 0.02));
    const auto eps = row(f, "/fields/particles/porosity", k);
    for (size_t c = 0; c < eps.size(); ++c) {
      if (c == cell)
        EXPECT_NEAR(eps[c], eps_bead, 1e-15) << "step " << k;
      else
        EXPECT_EQ(eps[c], 1.0) << "step " << k << " cell " << c;
    }
    // Snapshots are single precision (msgs/coflux.idl), and read back as what was stored.
    EXPECT_EQ(row(f, "/particles/diameter", k), std::vector<double>{double(float(d))});

    // Scheme 3: the cell sums are minus the particle forces (one term: exact).
    const auto fof = row(f, "/fields/particles/force_on_fluid", k),
               fp = row(f, "/fields/particles/force_on_particles", k);
    double sum_z = 0;
    for (size_t c = 0; c < fof.size() / 3; ++c) sum_z += fof[3 * c + 2];
    EXPECT_EQ(sum_z, -fp[2]);
    // The DEM's impulse of the interval is summed by its integrator, substep by substep, apart
    // from the exchanged sums: the recorded force times dt, to round-off.
    EXPECT_NEAR(row(f, "/balance/impulse_particles", k)[2], fp[2] * kDt,
                1e-13 * std::abs(fp[2] * kDt));
  }
  const auto cum = row(f, "/balance/cum_impulse_particles", kSteps - 1);
  EXPECT_EQ(cum[2], r.summary["balance"]["cum_impulse_particles"][2].get<double>());
  EXPECT_LE(row(f, "/balance/cum_rel_imbalance", kSteps - 1)[0], 1e-12);

  // run.xdmf: one fields grid and one particle grid per recorded step, and every dataset it
  // points at exists in run.h5: the particles' recorded rows, the fields' mesh, and each step's
  // view of a field, which must read that step's row of the recorded field, value for value.
  const std::string xdmf = read_file(out + "/run.xdmf");
  size_t times_listed = 0;
  for (size_t at = 0; (at = xdmf.find("<Time Value=", at)) != std::string::npos; ++at)
    ++times_listed;
  EXPECT_EQ(times_listed, 2 * kSteps);
  EXPECT_NE(xdmf.find("<Xdmf Version=\"3.0\">"), std::string::npos);
  EXPECT_NE(xdmf.find("TopologyType=\"Hexahedron\" NumberOfElements=\"1250\""), std::string::npos);
  EXPECT_NE(xdmf.find("TopologyType=\"Polyvertex\" NumberOfElements=\"1\""), std::string::npos);
  EXPECT_EQ(dataset(f, "/xdmf/mesh/points").rows(), 6u * 6u * 51u);
  EXPECT_EQ(dataset(f, "/xdmf/mesh/hexahedra").rows(), 1250u);
  const std::regex ref("run\\.h5:(/[a-z_/0-9]+)");
  const std::regex view("/xdmf/steps/([0-9]+)/([a-z_]+)");
  const std::map<std::string, std::string> viewed{
      {"fluid_velocity", "/fields/fluid/velocity"},
      {"pressure_gradient", "/fields/fluid/pressure_gradient"},
      {"pressure", "/fields/fluid/pressure"},
      {"porosity", "/fields/particles/porosity"},
      {"force_on_fluid", "/fields/particles/force_on_fluid"}};
  size_t refs = 0, views = 0;
  for (auto it = std::sregex_iterator(xdmf.begin(), xdmf.end(), ref); it != std::sregex_iterator();
       ++it, ++refs) {
    const std::string path = (*it)[1];
    std::smatch v;
    if (std::regex_match(path, v, view)) {
      ASSERT_TRUE(viewed.count(v[2])) << path;
      std::vector<double> source;
      dataset(f, viewed.at(v[2])).read_row(std::stoul(v[1]), source);
      EXPECT_EQ(dataset(f, path).read_all_double(), source) << path;
      ++views;
    } else if (path.rfind("/xdmf/mesh/", 0) != 0) {
      EXPECT_EQ(dataset(f, path).rows(), kSteps) << path;
    }
  }
  // Per step the mesh's points and hexahedra, the four exchanged cell fields (no solid velocity or
  // beta in explicit coupling) and the pressure, and the particles' position, velocity, diameter,
  // id, spin and fluid force.
  EXPECT_EQ(refs, kSteps * (2 + 5 + 6));
  EXPECT_EQ(views, kSteps * 5);

  // Each snapshot's fluid force is the one the bead was moved by over the interval that ended at
  // its time: the force the particle side summed into that interval's exchange
  // (force_on_particles of the step before), to single precision.
  std::vector<float> snap_force, id_row;
  std::vector<double> summed;
  std::vector<uint64_t> ids;
  for (uint64_t k = 1; k < kSteps; ++k) {
    dataset(f, "/particles/fluid_force").read_row(k, snap_force);
    dataset(f, "/fields/particles/force_on_particles").read_row(k - 1, summed);
    ASSERT_EQ(snap_force.size(), 3u);
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(snap_force[a], summed[a], 1e-6 * std::abs(summed[2]) + 1e-12)
          << "step " << k << " axis " << a;
    dataset(f, "/particles/id").read_row(k, ids);
    EXPECT_EQ(ids, std::vector<uint64_t>{0});
  }
  EXPECT_GT(std::abs(summed[2]), 1e-6);  // the bead is falling: its drag is not zero
}

// A stretched grid (domain.core_*) records its face coordinates, and run.xdmf describes it as a
// rectilinear mesh on them, so that ParaView puts the fields where the cells are.
TEST(Record, AStretchedGridRecordsItsFacesAndTheXdmfPlacesTheCellsOnThem) {
  const std::string out = fresh_dir("record_stretched");
  const auto r =
      run({source("launch/scenes/sphere_drag.toml"), "--set", "scene.duration=0.003", "--set",
           "output.record_every=1", "--set", "domain.cells=[16,16,36]", "--set",
           "domain.core_lo=[0.0,0.0,3.25e-3]", "--set", "domain.core_hi=[0.75e-3,0.75e-3,4.75e-3]",
           "--set", "domain.core_cells=[6,6,12]"},
          out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const File f = File::open_read(out + "/run.h5");
  const Group grid = f.root().open_group("grid");
  const auto z = grid.double_attribute("z_faces");
  ASSERT_EQ(z.size(), 37u);
  EXPECT_EQ(z.front(), 0.0);
  EXPECT_EQ(z.back(), 12e-3);
  // The core's cells, 1/8 mm, somewhere in the middle; the end cells are the coarsest.
  double smallest = 1.0;
  for (size_t i = 1; i < z.size(); ++i) smallest = std::min(smallest, z[i] - z[i - 1]);
  EXPECT_NEAR(smallest, 0.125e-3, 1e-12);
  EXPECT_GT(z.back() - z[z.size() - 2], 2 * smallest);
  // The mesh's points stand on the recorded faces: point (i, j, k) at (x_i, y_j, z_k).
  const auto x = grid.double_attribute("x_faces");
  const auto points = dataset(f, "/xdmf/mesh/points").read_all_double();
  ASSERT_EQ(points.size(), 3u * 17u * 17u * 37u);
  for (size_t k = 0; k < 37; ++k)
    for (size_t i = 0; i < 17; ++i) {
      const size_t p = i + 17 * 17 * k;
      EXPECT_EQ(points[3 * p], x[i]) << i << " " << k;
      EXPECT_EQ(points[3 * p + 2], z[k]) << i << " " << k;
    }
  const std::string xdmf = read_file(out + "/run.xdmf");
  EXPECT_NE(xdmf.find("TopologyType=\"Hexahedron\" NumberOfElements=\"9216\""), std::string::npos);
}

TEST(Record, RecordEveryThinsTheFieldsButKeepsEveryBalance) {
  const std::string out = fresh_dir("record-every");
  const auto r = run({source("launch/scenes/settling_sphere.toml"), "--set", "scene.duration=0.1",
                      "--set", "output.record_every=10"},
                     out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const File f = File::open_read(out + "/run.h5");
  const auto steps = dataset(f, "/steps/step").read_all_u64();
  ASSERT_EQ(steps.size(), 10u);
  for (uint64_t i = 0; i < steps.size(); ++i) EXPECT_EQ(steps[i], 10 * i);
  EXPECT_EQ(dataset(f, "/particles/position").rows(), 10u);
  EXPECT_EQ(dataset(f, "/balance/step").rows(), 100u);

  const std::string off = fresh_dir("record-off");
  const auto r0 = run({source("launch/scenes/settling_sphere.toml"), "--set", "scene.duration=0.1",
                       "--set", "output.record_every=0"},
                      off);
  ASSERT_EQ(r0.exit_code, 0) << r0.output;
  EXPECT_FALSE(std::filesystem::exists(off + "/run.h5"));
  EXPECT_FALSE(std::filesystem::exists(off + "/run.xdmf"));
  // Recording is observation only: the physics is the same bit for bit.
  EXPECT_EQ(r0.summary["metrics"]["terminal_velocity"], r.summary["metrics"]["terminal_velocity"]);
}

// The fields of every step, the particles every fifth: what a replay needs, and what ParaView and
// the plots look at, each at its own cadence. The snapshots carry their own steps and times, the
// XDMF places each at its time, and the recording replays as the DEM side bit for bit.
TEST(Record, SnapshotsHaveTheirOwnCadenceAndTheRecordStillReplays) {
  const std::string out = fresh_dir("record-snapshot-every");
  const auto r = run({source("launch/scenes/settling_sphere.toml"), "--set", "scene.duration=0.05",
                      "--set", "output.snapshot_every=5"},
                     out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  {
    const File f = File::open_read(out + "/run.h5");
    EXPECT_EQ(dataset(f, "/steps/step").rows(), 50u);
    const auto psteps = dataset(f, "/particles/step").read_all_u64();
    const auto ptimes = dataset(f, "/particles/time").read_all_double();
    ASSERT_EQ(psteps.size(), 10u);
    ASSERT_EQ(dataset(f, "/particles/position").rows(), 10u);
    for (uint64_t i = 0; i < psteps.size(); ++i) {
      EXPECT_EQ(psteps[i], 5 * i);
      EXPECT_EQ(ptimes[i], dataset(f, "/steps/time").read_all_double()[5 * i]);
    }
    // The bead falls: each snapshot lower than the one before.
    for (uint64_t i = 1; i < psteps.size(); ++i)
      EXPECT_LT(row(f, "/particles/position", i)[2], row(f, "/particles/position", i - 1)[2]);
  }
  const std::string xdmf = read_file(out + "/run.xdmf");
  EXPECT_NE(xdmf.find("particles_9"), std::string::npos);
  EXPECT_EQ(xdmf.find("particles_10"), std::string::npos);

  runtime::SpawnOptions o;
  o.stdout_file = out + "/replay.out";
  o.stderr_file = "=stdout";
  o.env = loopback_env();
  runtime::ChildProcess p({bin("coflux"), "replay", out + "/run.h5", "--as", "dem", "--out",
                           out + "/replay", "--quiet", "--verify"},
                          o);
  const auto code = p.wait_for(std::chrono::seconds(60));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << read_file(out + "/replay.out");
  const File g = File::open_read(out + "/replay/run.h5");
  EXPECT_EQ(dataset(g, "/particles/step").read_all_u64(), File::open_read(out + "/run.h5")
                                                              .root()
                                                              .open_group("particles")
                                                              .open_dataset("step")
                                                              .read_all_u64());

  // Snapshots go with recorded steps only: fields every 2nd step, snapshots every 3rd asked, so
  // every 6th.
  const std::string odd = fresh_dir("record-snapshot-odd");
  const auto r2 = run({source("launch/scenes/settling_sphere.toml"), "--set", "scene.duration=0.05",
                       "--set", "output.record_every=2", "--set", "output.snapshot_every=3"},
                      odd);
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const File h = File::open_read(odd + "/run.h5");
  EXPECT_EQ(dataset(h, "/steps/step").rows(), 25u);
  EXPECT_EQ(dataset(h, "/particles/step").read_all_u64(),
            (std::vector<uint64_t>{0, 6, 12, 18, 24, 30, 36, 42, 48}));
}

TEST(Record, KilledCouplerLeavesAFileReadableUpToItsLastCompleteStep) {
  const std::string out = fresh_dir("record-killed");
  // Long enough (30,000 steps) that the kill lands mid-run; water rising at 0.25 m/s, just below
  // v_t, keeps the bead in the tank all that time.
  auto p = start_run({source("launch/scenes/settling_sphere.toml"), "--set", "scene.duration=30",
                      "--set", "fluid.velocity=[0.0, 0.0, 0.25]", "--set",
                      "fluid.vans_model=\"A\""},  // the gradient is exchanged and recorded too
                     out);
  const auto t0 = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(out + "/processes.json") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const auto procs = read_json(out + "/processes.json");
  ASSERT_TRUE(procs.contains("coupler"));
  ASSERT_EQ(::kill(procs["coupler"].get<int>(), SIGKILL), 0);
  const auto r = finish_run(*p, out, std::chrono::seconds(30));
  EXPECT_NE(r.exit_code, 0);

  const File f = File::open_read(out + "/run.h5");
  // A reader of a killed run trusts complete_rows, not the extents (record_layout.hpp): HDF5 may
  // have written /steps/step's grown extent before another dataset's chunk.
  ASSERT_TRUE(f.root().has_attribute("complete_rows"));
  const auto complete = f.root().u64_attribute("complete_rows");
  auto steps = dataset(f, "/steps/step").read_all_u64();
  ASSERT_LE(complete.at(0), steps.size());
  ASSERT_LE(complete.at(1), dataset(f, "/balance/step").rows());
  steps.resize(complete.at(0));
  ASSERT_GT(steps.size(), 10u) << "the kill came before the run got going";
  ASSERT_LT(steps.size(), 30000u) << "the run finished before the kill";
  for (uint64_t i = 0; i < steps.size(); ++i) ASSERT_EQ(steps[i], i);
  const uint64_t last = steps.size() - 1;
  for (const char* p : {"/fields/fluid/pressure_gradient", "/fields/particles/force_on_fluid",
                        "/particles/velocity"})
    EXPECT_GE(dataset(f, p).rows(), steps.size()) << p;
  EXPECT_GE(dataset(f, "/balance/impulse_particles").rows(), complete.at(1));
  const auto gp = row(f, "/fields/fluid/pressure_gradient", last);
  EXPECT_DOUBLE_EQ(gp[2], -9810.0);
  // The bead sinks through the rising water: its velocity is downward, and slower than v_t.
  const double vz = row(f, "/particles/velocity", last)[2];
  EXPECT_LT(vz, 0.0);
  EXPECT_GT(vz, -0.27);
}

}  // namespace
}  // namespace coflux::test
