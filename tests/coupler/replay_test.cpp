// coflux replay: a recorded run of the settling sphere, replayed with replay_node standing in for
// one side against the live other node, must reproduce the live side's recorded fields bit for
// bit (the solvers are deterministic and fed the same inputs), and --verify must name the first
// step and field where a recording was altered.
#include <gtest/gtest.h>

#include <cstring>

#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

using h5::File;

struct Replay {
  int exit_code = -1;
  std::string output;
  nlohmann::json summary;
};

Replay replay(const std::string& recording, const std::string& as, const std::string& out,
              bool verify = true, const std::vector<std::string>& sets = {}) {
  std::vector<std::string> argv{bin("coflux"), "replay", recording, "--as", as,
                                "--out",       out,      "--quiet"};
  if (verify) argv.push_back("--verify");
  for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});
  runtime::SpawnOptions o;
  std::filesystem::create_directories(out);
  o.stdout_file = out + "/launcher.out";
  o.stderr_file = "=stdout";
  o.env = loopback_env();
  runtime::ChildProcess p(argv, o);
  Replay r;
  const auto code = p.wait_for(std::chrono::seconds(60));
  r.exit_code = code ? *code : -1;
  r.output = read_file(out + "/launcher.out");
  r.summary = read_json(out + "/summary.json");
  return r;
}

std::vector<double> all(const File& f, const std::string& group, const std::string& name) {
  return f.root().open_group("fields").open_group(group).open_dataset(name).read_all_double();
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// One recording for the whole suite: 300 steps of the settling sphere, in formulation A so that
// the bead reads the pressure gradient and the fluid sends and records it.
class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(fresh_dir("replay-source"));
    const auto r = run({source("launch/scenes/settling_sphere.toml"), "--set", "scene.duration=0.3",
                        "--set", "fluid.vans_model=\"A\""},
                       *dir_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    terminal_ = r.summary["metrics"]["terminal_velocity"].get<double>();
  }
  static std::string recording() { return *dir_ + "/run.h5"; }
  static std::string* dir_;
  static double terminal_;
};
std::string* ReplayTest::dir_ = nullptr;
double ReplayTest::terminal_ = 0;

TEST_F(ReplayTest, LiveDemReproducesItsRecordedParticleFieldsBitForBit) {
  const std::string out = fresh_dir("replay-as-fluid");
  const auto r = replay(recording(), "fluid", out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary["status"], "ok");
  EXPECT_EQ(r.summary["replay"]["identical"], true) << r.summary["replay"].dump();
  EXPECT_EQ(r.summary["replay"]["steps_compared"], 300);
  EXPECT_EQ(r.summary["metrics"]["terminal_velocity"].get<double>(), terminal_);
  // The replay's own record holds the live DEM's fields: the same bytes as the original's.
  const File a = File::open_read(recording()), b = File::open_read(out + "/run.h5");
  for (const char* n : {"porosity", "force_on_fluid", "force_on_particles"})
    EXPECT_TRUE(same_bits(all(a, "particles", n), all(b, "particles", n))) << n;
  // The explicit scheme's exchange carries no implicit-drag arrays, so neither record has them.
  for (const File* f : {&a, &b})
    for (const char* n : {"solid_velocity", "beta"})
      EXPECT_FALSE(f->root().open_group("fields").open_group("particles").has(n)) << n;
  EXPECT_TRUE(
      same_bits(a.root().open_group("particles").open_dataset("position").read_all_double(),
                b.root().open_group("particles").open_dataset("position").read_all_double()));
  EXPECT_LE(r.summary["balance"]["cumulative_rel_imbalance"].get<double>(), 1e-12);
}

TEST_F(ReplayTest, LiveFluidReproducesItsRecordedFluidFieldsBitForBit) {
  const std::string out = fresh_dir("replay-as-dem");
  const auto r = replay(recording(), "dem", out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary["replay"]["identical"], true) << r.summary["replay"].dump();
  EXPECT_EQ(r.summary["replay"]["steps_compared"], 300);
  const File a = File::open_read(recording()), b = File::open_read(out + "/run.h5");
  for (const char* n : {"velocity", "pressure_gradient", "density", "viscosity"})
    EXPECT_TRUE(same_bits(all(a, "fluid", n), all(b, "fluid", n))) << n;
  // The replayed DEM's samples went through the bus and the coupler's record unchanged.
  EXPECT_TRUE(
      same_bits(all(a, "particles", "force_on_fluid"), all(b, "particles", "force_on_fluid")));
  EXPECT_TRUE(same_bits(
      a.root().open_group("balance").open_dataset("cum_impulse_particles").read_all_double(),
      b.root().open_group("balance").open_dataset("cum_impulse_particles").read_all_double()));
}

TEST_F(ReplayTest, VerifyNamesTheFirstStepAndFieldThatDiffer) {
  const std::string out = fresh_dir("replay-tampered");
  const std::string tampered = out + "/tampered.h5";
  std::filesystem::copy_file(recording(), tampered);
  {
    // One value of the DEM's step-7 porosity moved by one ulp: a change no tolerance would see.
    File f = File::open_write(tampered);
    auto ds = f.root().open_group("fields").open_group("particles").open_dataset("porosity");
    std::vector<double> row;
    ds.read_row(7, row);
    row[0] = std::nextafter(row[0], 0.0);
    ds.write_row(7, row);
  }
  const auto r = replay(tampered, "fluid", out + "/replay");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("first at step 7, field porosity[0]"), std::string::npos) << r.output;
  EXPECT_EQ(r.summary["replay"]["identical"], false);
  EXPECT_EQ(r.summary["replay"]["first_difference"]["step"], 7);
  EXPECT_EQ(r.summary["replay"]["first_difference"]["field"], "porosity");
  // Without --verify the difference is reported but the exit code is the run's.
  const auto plain = replay(tampered, "fluid", out + "/replay-plain", false);
  EXPECT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_EQ(plain.summary["replay"]["identical"], false);
}

TEST_F(ReplayTest, ThinnedRecordingIsRefusedWithAReason) {
  const std::string src = fresh_dir("replay-thin-source");
  const auto r = run({source("launch/scenes/settling_sphere.toml"), "--set", "scene.duration=0.05",
                      "--set", "output.record_every=5"},
                     src);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string out = fresh_dir("replay-thin");
  const auto p = replay(src + "/run.h5", "fluid", out);
  EXPECT_NE(p.exit_code, 0);
  EXPECT_NE(p.summary.value("error", "").find("output.record_every = 1"), std::string::npos)
      << p.summary.dump(2);
}

TEST_F(ReplayTest, SemiImplicitRecordingIsRefusedBeforeAnyProcessStarts) {
  const std::string src = fresh_dir("replay-semi-source");
  const auto r = run({source("launch/scenes/settling_sphere.toml"), "--set", "scene.duration=0.02",
                      "--set", "coupling.scheme=semi_implicit"},
                     src);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* as : {"fluid", "dem"}) {
    const std::string out = fresh_dir(std::string("replay-semi-") + as);
    const auto p = replay(src + "/run.h5", as, out);
    EXPECT_EQ(p.exit_code, 2) << p.output;
    EXPECT_NE(p.output.find("a semi_implicit recording cannot be replayed"), std::string::npos)
        << p.output;
    // Refused by the launcher itself: no node was started, no record written.
    EXPECT_FALSE(std::filesystem::exists(out + "/coupler.log"));
    EXPECT_FALSE(std::filesystem::exists(out + "/run.h5"));
  }
}

// A real bed: the default scene (2,000 beads fluidized two-way by the vans fluid), whose record
// keeps the fields of every step, for 500 steps. Each live side must reproduce its recorded fields
// bit for bit against the other side replayed, with the audit holding at its default tolerance; and
// a replay may change the live side (another contact model), which then departs from the recording
// after the first exchange, while the audit only reports.
class ReplayBed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(fresh_dir("replay-bed-source"));
    const auto r =
        // The shipped scene as it is (it records the fields of every step), shortened.
        run({source("launch/scenes/fluidized_bed_small.toml"), "--set", "scene.duration=0.1",
             "--set", "output.average_from=0.05"},
            *dir_, std::chrono::seconds(300));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    pressure_drop_ = r.summary["metrics"]["pressure_drop"].get<double>();
  }
  static std::string recording() { return *dir_ + "/run.h5"; }
  static std::string* dir_;
  static double pressure_drop_;
};
std::string* ReplayBed::dir_ = nullptr;
double ReplayBed::pressure_drop_ = 0;

TEST_F(ReplayBed, LiveDemAgainstTheRecordedFluidReproducesItsFieldsBitForBit) {
  const std::string out = fresh_dir("replay-bed-as-fluid");
  const auto r = replay(recording(), "fluid", out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary["replay"]["identical"], true) << r.summary["replay"].dump();
  EXPECT_EQ(r.summary["replay"]["steps_compared"], 500);
  EXPECT_LE(r.summary["balance"]["max_rel_imbalance"].get<double>(), 1e-10);
  const File a = File::open_read(recording()), b = File::open_read(out + "/run.h5");
  for (const char* n : {"porosity", "force_on_fluid", "force_on_particles"})
    EXPECT_TRUE(same_bits(all(a, "particles", n), all(b, "particles", n))) << n;
  EXPECT_TRUE(
      same_bits(a.root().open_group("particles").open_dataset("position").read_all_double(),
                b.root().open_group("particles").open_dataset("position").read_all_double()));
}

TEST_F(ReplayBed, LiveFluidAgainstTheRecordedDemReproducesItsFieldsBitForBit) {
  const std::string out = fresh_dir("replay-bed-as-dem");
  const auto r = replay(recording(), "dem", out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary["replay"]["identical"], true) << r.summary["replay"].dump();
  EXPECT_EQ(r.summary["replay"]["steps_compared"], 500);
  EXPECT_LE(r.summary["balance"]["max_rel_imbalance"].get<double>(), 1e-10);
  EXPECT_EQ(r.summary["metrics"]["pressure_drop"].get<double>(), pressure_drop_);
  const File a = File::open_read(recording()), b = File::open_read(out + "/run.h5");
  for (const char* n : {"velocity", "pressure_drop"})
    EXPECT_TRUE(same_bits(all(a, "fluid", n), all(b, "fluid", n))) << n;
}

TEST_F(ReplayBed, SetChangesTheLiveSideWhichThenDepartsFromTheRecording) {
  const std::string out = fresh_dir("replay-bed-set");
  const auto r = replay(recording(), "fluid", out, false,
                        {"contacts.model=\"linear_spring_dashpot\"", "dem.substeps=30"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary["status"], "ok") << r.summary.dump(2);
  EXPECT_EQ(r.summary["replay"]["identical"], false) << r.summary["replay"].dump();
  // The first exchange is of the initial lattice, before any contact acts.
  EXPECT_GE(r.summary["replay"]["first_difference"]["step"].get<int>(), 1);
  EXPECT_EQ(r.summary["balance"]["enforced"], false);
  EXPECT_EQ(r.summary["effects"]["dem"]["contacts"]["model"], "linear_spring_dashpot");
}

// The swap the record is for: the flow dem_node's bed made, replayed as the fluid, against another
// DEM, LIGGGHTS (docs/liggghts.md). The same contact law in the same prescribed flow moves the
// beads as dem_node did, to within the two codes' round-off growing through the contacts: the
// particle side's fields stay within a small fraction of the recorded ones over the whole replay.
TEST_F(ReplayBed, RecordedFluidDrivesLiggghtsAsItDroveDemNode) {
  const std::string out = fresh_dir("replay-bed-liggghts");
  const auto r = replay(recording(), "fluid", out, false, {"dem.engine=\"liggghts\""});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary["status"], "ok") << r.summary.dump(2);
  EXPECT_EQ(r.summary["engine"]["dem"]["name"], "liggghts");
  EXPECT_EQ(r.summary["replay"]["steps_compared"], 500);
  const File a = File::open_read(recording()), b = File::open_read(out + "/run.h5");
  const auto fa = all(a, "particles", "force_on_particles"),
             fb = all(b, "particles", "force_on_particles");
  ASSERT_EQ(fa.size(), fb.size());
  double worst = 0;  // the largest difference of the beads' total fluid force, relative to it
  for (size_t i = 0; i < fa.size(); i += 3) {
    const double d = std::hypot(fa[i] - fb[i], fa[i + 1] - fb[i + 1], fa[i + 2] - fb[i + 2]);
    worst = std::max(worst, d / std::hypot(fa[i], fa[i + 1], fa[i + 2]));
  }
  EXPECT_LT(worst, 1e-3);
  const auto pa = all(a, "particles", "porosity"), pb = all(b, "particles", "porosity");
  double eps = 0;
  for (size_t i = 0; i < pa.size(); ++i) eps = std::max(eps, std::abs(pa[i] - pb[i]));
  EXPECT_LT(eps, 1e-3);
  std::cout << "LIGGGHTS against dem_node's recording: fluid force on the beads within " << worst
            << " (relative), porosity within " << eps << "\n";
  // The replayed fluid applies the impulse it recorded, dem_node's: the audit, which only reports
  // in a replay that changed the live side, measures how far LIGGGHTS's forces are from it.
  EXPECT_EQ(r.summary["balance"]["enforced"], false);
  EXPECT_LT(r.summary["balance"]["max_rel_imbalance"].get<double>(), 1e-3);
}

TEST_F(ReplayBed, SetOfTheRecordedSideOrTheGridIsRefused) {
  for (const std::string& set :
       {std::string("fluid.viscosity=2e-3"), std::string("domain.cells=[4, 4, 12]")}) {
    const std::string out = fresh_dir("replay-bed-refused");
    const auto r = replay(recording(), "fluid", out, false, {set});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("may change only the live particle side's keys"), std::string::npos)
        << r.output;
  }
}

}  // namespace
}  // namespace coflux::test
