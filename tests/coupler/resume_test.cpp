// Checkpoints and resume over real processes: a run whose fluid_node (then, in another scene,
// dem_node) is SIGKILLed at a random step is noticed within 2 s, leaves a run.h5 that reads up to
// its last complete step with exactly the rows of an uninterrupted run, and `coflux run --resume`
// from its latest checkpoint ends with the uninterrupted run's fields bit for bit (same build, one
// OpenMP thread per node as the launcher gives on this 2-core machine, so nothing but the restored
// state can make a difference).
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <random>
#include <sstream>
#include <thread>

#include "common/h5/checkpoint_file.hpp"
#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

using namespace std::chrono;
namespace fs = std::filesystem;

// What the record holds per step, compared whole: the exchanged fields both ways, the particle
// snapshots and the balance (the coupler's own state).
const std::vector<std::string> kDoubleSets = {
    "steps/time",
    "fields/fluid/velocity",
    "fields/fluid/pressure_gradient",
    "fields/particles/porosity",
    "fields/particles/solid_velocity",
    "fields/particles/force_on_fluid",
    "fields/particles/beta",
    "fields/particles/force_on_particles",
    "particles/position",
    "particles/velocity",
    "balance/impulse_particles",
    "balance/impulse_fluid",
    "balance/cum_impulse_particles",
    "balance/cum_impulse_fluid",
};

struct Record {
  uint64_t steps = 0;                               // complete recorded rows (/steps/step)
  uint64_t balances = 0;                            // complete balance rows (/balance/step)
  std::vector<uint64_t> snapshot_steps;             // of the complete snapshot rows
  std::map<std::string, std::vector<double>> rows;  // the complete rows of each set
};

// Rows of a set that cover the first `steps` steps: snapshots have their own cadence.
uint64_t rows_for(const Record& r, const std::string& path, uint64_t steps, uint64_t balances) {
  if (path.rfind("balance/", 0) == 0) return balances;
  if (path.rfind("particles/", 0) != 0) return steps;
  const uint64_t last = steps > 0 && steps <= r.steps ? steps : r.steps;
  uint64_t n = 0;
  for (uint64_t k : r.snapshot_steps) n += k < last;
  return n;
}

Record read_record(const std::string& file) {
  const h5::File f = h5::File::open_read(file);
  Record r;
  r.steps = f.root().open_dataset("steps/step").rows();
  r.balances = f.root().open_dataset("balance/step").rows();
  // A killed run's extents may run ahead of their data; complete_rows counts the rows flushed
  // whole (coupler/record_layout.hpp).
  EXPECT_TRUE(f.root().has_attribute("complete_rows")) << file;
  if (f.root().has_attribute("complete_rows")) {
    const auto complete = f.root().u64_attribute("complete_rows");
    EXPECT_LE(complete.at(0), r.steps) << file;
    EXPECT_LE(complete.at(1), r.balances) << file;
    r.steps = std::min(r.steps, complete.at(0));
    r.balances = std::min(r.balances, complete.at(1));
  }
  auto steps = f.root().open_dataset("steps/step").read_all_u64();
  steps.resize(r.steps);
  if (f.root().has("particles/step")) {
    for (uint64_t k : f.root().open_dataset("particles/step").read_all_u64())
      if (k < r.steps) r.snapshot_steps.push_back(k);
  }
  for (uint64_t i = 0; i < steps.size(); ++i) EXPECT_EQ(steps[i], i) << file;
  for (const auto& path : kDoubleSets) {
    // The optional arrays are there when the scene's exchange carries them; both records of a
    // scene must agree on which (the maps compared then differ otherwise).
    if (!f.root().has(path)) continue;
    const h5::Dataset d = f.root().open_dataset(path);
    // A killed run may have extended a set by the step in flight.
    const uint64_t complete = rows_for(r, path, r.steps, r.balances);
    EXPECT_GE(d.rows(), complete) << file << " " << path;
    std::vector<double>& out = r.rows[path];
    std::vector<double> row;
    for (uint64_t i = 0; i < complete; ++i) {
      d.read_row(i, row);
      out.insert(out.end(), row.begin(), row.end());
    }
  }
  return r;
}

// Bit for bit: the first `rows` rows of `a` are those of `b`.
void expect_same_rows(const Record& a, const Record& b, uint64_t steps, uint64_t balances,
                      const std::string& what) {
  for (const auto& path : kDoubleSets) {
    ASSERT_EQ(a.rows.count(path), b.rows.count(path))
        << what << ": " << path << " in one record only";
    if (!a.rows.count(path)) continue;  // an array this scene's exchange leaves out
    const auto& x = a.rows.at(path);
    const auto& y = b.rows.at(path);
    const uint64_t n = rows_for(b, path, steps, balances);
    const uint64_t all = rows_for(b, path, b.steps, b.balances);
    ASSERT_GT(all, 0u);
    const size_t per_row = y.size() / all, len = n * per_row;
    ASSERT_GE(x.size(), len) << what << " " << path;
    ASSERT_GE(y.size(), len) << what << " " << path;
    size_t first = len;
    for (size_t i = 0; i < len && first == len; ++i)
      if (std::memcmp(&x[i], &y[i], sizeof(double)) != 0) first = i;
    EXPECT_EQ(first, len) << what << ": " << path << " first differs at value " << first << " (row "
                          << first / per_row << "): " << x[first] << " vs " << y[first];
  }
}

// Seconds since local midnight, as spdlog stamps the logs ("[13:37:46.845] ...").
double time_of_day(system_clock::time_point t) {
  const std::time_t s = system_clock::to_time_t(t);
  std::tm tm{};
  localtime_r(&s, &tm);
  const double frac =
      double(duration_cast<milliseconds>(t.time_since_epoch()).count() % 1000) / 1000.0;
  return tm.tm_hour * 3600.0 + tm.tm_min * 60.0 + tm.tm_sec + frac;
}

// When the coupler logged the run's failure (seconds since local midnight), or -1.
double logged_error_at(const std::string& log) {
  std::istringstream in(read_file(log));
  for (std::string line; std::getline(in, line);) {
    int h = 0, m = 0;
    double s = 0;
    if (line.find("[error]") != std::string::npos &&
        std::sscanf(line.c_str(), "[%d:%d:%lf]", &h, &m, &s) == 3)
      return h * 3600.0 + m * 60.0 + s;
  }
  return -1;
}

struct Case {
  std::string name;
  std::vector<std::string> scene;  // scene file and --set overrides
  std::string kill;                // the node to SIGKILL
};

class Resume : public ::testing::TestWithParam<Case> {};

TEST_P(Resume, KilledNodeIsNoticedAndTheResumedRunEndsAsTheUninterruptedOne) {
  const Case c = GetParam();
  constexpr uint64_t kEvery = 20;

  // The uninterrupted run, without checkpoints: writing them must not change a bit either.
  const std::string ref_dir = fresh_dir("resume-ref-" + c.name);
  const auto ref = run(c.scene, ref_dir);
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  const uint64_t n = ref.summary["steps"].get<uint64_t>();
  const double loop_s = ref.summary["timing"]["loop_s"].get<double>();
  const Record want = read_record(ref_dir + "/run.h5");
  ASSERT_EQ(want.steps, n);

  // The same run with a checkpoint every kEvery steps, killed at a random step past the first.
  auto args = c.scene;
  args.insert(args.end(), {"--set", "output.checkpoint_every=" + std::to_string(kEvery)});
  const std::string dir = fresh_dir("resume-" + c.name);
  std::mt19937 rng(std::random_device{}());
  const uint64_t target = kEvery * std::uniform_int_distribution<uint64_t>(1, n / kEvery - 2)(rng);
  const double step_s = loop_s / double(n);
  const auto extra = milliseconds(std::uniform_int_distribution<int64_t>(
      0, std::max<int64_t>(1, int64_t(1000 * step_s * kEvery)))(rng));
  auto launcher = start_run(args, dir);
  const auto t0 = steady_clock::now();
  auto latest = [&] {
    const auto cks = checkpoint::complete_checkpoints(dir + "/checkpoints");
    return cks.empty() ? uint64_t(0) : cks.back().first;
  };
  while (latest() < target && launcher->running() && steady_clock::now() - t0 < seconds(60))
    std::this_thread::sleep_for(milliseconds(5));
  ASSERT_GE(latest(), target) << read_file(dir + "/launcher.out");
  std::this_thread::sleep_for(extra);
  const auto procs = read_json(dir + "/processes.json");
  const pid_t victim = procs[c.kill].get<int>(), coupler = procs["coupler"].get<int>();
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  const auto killed_at = steady_clock::now();
  const double killed_tod = time_of_day(system_clock::now());
  // The coupler is the launcher's child, reaped at once: kill(pid, 0) fails once it has ended.
  while (::kill(coupler, 0) == 0 && steady_clock::now() - killed_at < seconds(15))
    std::this_thread::sleep_for(milliseconds(5));
  const double ended_s = duration<double>(steady_clock::now() - killed_at).count();
  const auto failed = finish_run(*launcher, dir, seconds(30));
  // Noticed: the coupler's error line (the run stops there); ended: its process is gone, after
  // writing run.xdmf and coupler.json and leaving the bus.
  const double noticed_s = logged_error_at(dir + "/coupler.log") - killed_tod;
  std::cout << c.name << ": killed " << c.kill << " after checkpoint " << target << " + "
            << extra.count() << " ms; the coupler noticed " << noticed_s << " s and ended "
            << ended_s << " s later\n";
  EXPECT_GE(noticed_s, -0.01) << "no error in the coupler's log";
  EXPECT_LT(noticed_s, 2.0);
  EXPECT_LT(ended_s, 5.0);
  EXPECT_NE(failed.exit_code, 0);
  EXPECT_EQ(failed.summary.value("status", ""), "error");
  EXPECT_NE(failed.summary.value("error", "").find(c.kill), std::string::npos)
      << failed.summary.dump(2);

  // The record of the killed run: readable, every complete row that of the uninterrupted run.
  const Record broken = read_record(dir + "/run.h5");
  EXPECT_GE(broken.steps, target);
  EXPECT_LT(broken.steps, n);
  expect_same_rows(broken, want, broken.steps, broken.balances, "killed run");
  const auto cks = checkpoint::complete_checkpoints(dir + "/checkpoints");
  ASSERT_FALSE(cks.empty());
  const uint64_t resumed_at = cks.back().first;
  EXPECT_LE(resumed_at, broken.steps);
  std::cout << c.name << ": " << broken.steps << " complete steps recorded, resuming from "
            << resumed_at << "\n";

  // Resumed: the same folder, from its latest complete checkpoint.
  auto resumed_launcher = [&] {
    runtime::SpawnOptions o;
    o.stdout_file = dir + "/resume.out";
    o.stderr_file = "=stdout";
    o.env = loopback_env();
    return std::make_unique<runtime::ChildProcess>(
        std::vector<std::string>{bin("coflux"), "run", "--resume", dir, "--quiet"}, o);
  }();
  const auto rc = resumed_launcher->wait_for(seconds(120));
  ASSERT_TRUE(rc.has_value());
  ASSERT_EQ(*rc, 0) << read_file(dir + "/resume.out") << read_file(dir + "/coupler.log");
  const auto summary = read_json(dir + "/summary.json");
  EXPECT_EQ(summary["checkpoints"]["first_step"].get<uint64_t>(), resumed_at);
  EXPECT_EQ(summary["steps"], ref.summary["steps"]);
  EXPECT_EQ(summary["sim_time"], ref.summary["sim_time"]);
  EXPECT_EQ(summary["metrics"], ref.summary["metrics"]);
  EXPECT_EQ(summary["balance"]["cum_impulse_particles"],
            ref.summary["balance"]["cum_impulse_particles"]);
  EXPECT_EQ(summary["balance"]["cum_impulse_fluid"], ref.summary["balance"]["cum_impulse_fluid"]);
  EXPECT_EQ(summary["balance"]["max_rel_imbalance"], ref.summary["balance"]["max_rel_imbalance"]);
  const Record got = read_record(dir + "/run.h5");
  EXPECT_EQ(got.steps, want.steps);
  EXPECT_EQ(got.balances, want.balances);
  expect_same_rows(got, want, want.steps, want.balances, "resumed run");
  // The logs of the run that stopped are kept.
  EXPECT_TRUE(fs::exists(dir + "/coupler.log.before-step-" + std::to_string(resumed_at)));
}

INSTANTIATE_TEST_SUITE_P(
    TwoWayScenes, Resume,
    ::testing::Values(
        // The bead settling in water solved by vans (two-way, explicit): kill the fluid side.
        Case{"vans_sphere",
             {source("launch/scenes/fluid_settling_sphere.toml"), "--set", "scene.duration=0.3"},
             "fluid_node"},
        // Beads poured into a column as the insertion adds them, Hertz-Mindlin with friction
        // (tangential springs, a neighbour list and the insertion's count carried over the
        // checkpoint; the first beads land at about 0.15 s): kill the DEM side.
        Case{"pour_column",
             {source("launch/scenes/pour_column.toml"), "--set", "scene.duration=0.25"},
             "dem_node"},
        // A pour with LIGGGHTS moving the beads (docs/liggghts.md), which inserts none: 200 beads
        // dropped from a loose lattice (2.6 mm pitch) at the start. Its restart file and the
        // forces the last step left (LIGGGHTS's set-up pass would recompute them with other
        // velocities) carry it over the checkpoint bit for bit.
        Case{
            "pour_column_liggghts",
            {source("launch/scenes/pour_column.toml"), "--set", "scene.duration=0.12", "--set",
             "dem.engine=\"liggghts\"", "--set", "insertion.count=0", "--set",
             "particles.init=\"lattice\"", "--set", "particles.count=200", "--set",
             "particles.lattice_spacing=0.0026", "--set", "particles.lattice_lo=[0.0, 0.0, 0.0027]",
             "--set", "particles.lattice_hi=[0.024, 0.024, 0.03]"},
            "dem_node"},
        // The default scene's bed, its figures averaged from the start: the resumed run must
        // average the samples taken before the checkpoint too (the pressure drop's on the fluid
        // side, the bed height's on the DEM side), not only those after it.
        Case{"fluidized_bed",
             {source("launch/scenes/fluidized_bed_small.toml"), "--set", "scene.duration=0.2",
              "--set", "output.average_from=0.0", "--set", "output.record_every=1"},
             "fluid_node"},
        // A bed of two sizes (docs/polydisperse.md): each bead's diameter, and the
        // size_segregation figure's samples, carried over the checkpoint: kill the DEM side.
        Case{"binary_bed",
             {source("launch/scenes/binary_bed.toml"), "--set", "scene.duration=0.12", "--set",
              "output.average_from=0.0", "--set", "output.record_every=1", "--set",
              "output.snapshot_every=5"},
             "dem_node"}),
    [](const auto& info) { return info.param.name; });

// Flips one bit of the first value of /state/<key> in a checkpoint file, in place: HDF5 reads the
// file as before, only the value differs.
void flip_a_bit_of(const std::string& file, const std::string& key) {
  haddr_t offset = HADDR_UNDEF;
  {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0) << file;
    const hid_t d = H5Dopen2(f, ("/state/" + key).c_str(), H5P_DEFAULT);
    ASSERT_GE(d, 0) << key;
    offset = H5Dget_offset(d);
    H5Dclose(d);
    H5Fclose(f);
  }
  ASSERT_NE(offset, HADDR_UNDEF) << key << " is not stored contiguously";
  std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(std::streamoff(offset));
  char byte = 0;
  io.read(&byte, 1);
  byte = char(byte ^ 0x10);
  io.seekp(std::streamoff(offset));
  io.write(&byte, 1);
  ASSERT_TRUE(io.good());
}

// A checkpoint damaged after it was written (one bit of one bead's position) is caught by its
// checksum, and the resume passes over it, saying why, for the newest intact one before it, and
// still ends as the uninterrupted run. A checkpoint cut short is passed over the same way.
TEST(Resume, ADamagedCheckpointIsPassedOverForTheNewestIntactOne) {
  const std::vector<std::string> scene{source("launch/scenes/pour_column.toml"), "--set",
                                       "scene.duration=0.1", "--set", "output.checkpoint_every=20"};
  const std::string dir = fresh_dir("resume-damaged");
  const auto ref = run(scene, dir);
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  const auto cks = checkpoint::complete_checkpoints(dir + "/checkpoints");
  ASSERT_GE(cks.size(), 3u);
  const auto& newest = cks[cks.size() - 1];
  const auto& before = cks[cks.size() - 2];
  flip_a_bit_of(checkpoint::file_in(newest.second, "dem"), "particles.z");
  fs::resize_file(checkpoint::file_in(before.second, "fluid"),
                  fs::file_size(checkpoint::file_in(before.second, "fluid")) / 2);
  const uint64_t want_step = cks[cks.size() - 3].first;

  runtime::SpawnOptions o;
  o.stdout_file = dir + "/resume.out";
  o.stderr_file = "=stdout";
  o.env = loopback_env();
  runtime::ChildProcess p({bin("coflux"), "run", "--resume", dir, "--quiet"}, o);
  ASSERT_EQ(p.wait_for(seconds(120)).value_or(-1), 0) << read_file(dir + "/resume.out");
  const std::string said = read_file(dir + "/resume.out");
  EXPECT_NE(said.find("passing over a damaged checkpoint: " +
                      checkpoint::file_in(newest.second, "dem") + ": damaged (its checksum"),
            std::string::npos)
      << said;
  EXPECT_NE(said.find("passing over a damaged checkpoint: " +
                      checkpoint::file_in(before.second, "fluid")),
            std::string::npos)
      << said;
  const auto summary = read_json(dir + "/summary.json");
  EXPECT_EQ(summary["checkpoints"]["first_step"].get<uint64_t>(), want_step);
  EXPECT_EQ(summary["metrics"], ref.summary["metrics"]);
  EXPECT_EQ(summary["balance"]["cum_impulse_particles"],
            ref.summary["balance"]["cum_impulse_particles"]);
}

TEST(Resume, RefusesARunWithoutCheckpointsAndASceneChange) {
  const std::string dir = fresh_dir("resume-none");
  const auto r =
      run({source("launch/scenes/settling_sphere.toml"), "--set", "scene.duration=0.02"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  runtime::SpawnOptions o;
  o.stdout_file = dir + "/resume.out";
  o.stderr_file = "=stdout";
  o.env = loopback_env();
  runtime::ChildProcess p({bin("coflux"), "run", "--resume", dir}, o);
  EXPECT_EQ(p.wait_for(seconds(30)).value_or(-1), 2);
  EXPECT_NE(read_file(dir + "/resume.out").find("no complete and intact checkpoint in"),
            std::string::npos)
      << read_file(dir + "/resume.out");
  o.stdout_file = dir + "/resume-set.out";
  runtime::ChildProcess q({bin("coflux"), "run", "--resume", dir, "--set", "fluid.density=900"}, o);
  EXPECT_EQ(q.wait_for(seconds(30)).value_or(-1), 2);
  EXPECT_NE(read_file(dir + "/resume-set.out").find("would make it another run"), std::string::npos)
      << read_file(dir + "/resume-set.out");
}

}  // namespace
}  // namespace coflux::test
