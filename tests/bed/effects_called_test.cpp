// "Simulate only the effects a scene calls for", counted, not timed: for three shipped scenes the
// summary lists exactly the effects the scene names, each with its work counters, and every
// registered style the scene left out was never even built (counters.*.built = 0), so it can
// have done no work. One scene is also run with effects dropped, and what was dropped shows 0.
#include <gtest/gtest.h>

#include <set>

#include "common/h5/dataset.hpp"
#include "common/h5/file.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

std::set<std::string> keys(const nlohmann::json& o) {
  std::set<std::string> out;
  for (const auto& [k, v] : o.items()) out.insert(k);
  return out;
}

// Every style of `built` (name -> count) in `used` was built (the contact model twice: once to
// check the step against its stability limit), every other one never.
void expect_built_only(const nlohmann::json& built, const std::set<std::string>& used,
                       const std::string& what) {
  ASSERT_TRUE(built.is_object()) << what;
  for (const auto& [name, count] : built.items()) {
    if (used.count(name))
      EXPECT_GE(count.get<uint64_t>(), 1u) << what << " " << name;
    else
      EXPECT_EQ(count.get<uint64_t>(), 0u) << what << " " << name << " was left out";
  }
}

struct Case {
  const char* name;
  std::vector<std::string> args;
  std::set<std::string> dem_effects, fluid_effects;
  const char* contact_model;  // nullptr: none
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class EffectsCalled : public ::testing::TestWithParam<Case> {};

TEST_P(EffectsCalled, OnlyTheSceneEffectsAreBuiltAndCounted) {
  const Case c = GetParam();
  const std::string out = fresh_dir(std::string("effects-") + c.name);
  const auto r = run(c.args, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto& s = r.summary;
  const auto& dem = s["counters"]["dem"];
  auto listed = keys(s["effects"]["dem"]);
  std::set<std::string> expected = c.dem_effects;
  if (c.contact_model) expected.insert("contacts");
  EXPECT_EQ(listed, expected);
  expect_built_only(dem["built"]["effect"], c.dem_effects, "dem effect");
  expect_built_only(
      dem["built"]["contact_model"],
      c.contact_model ? std::set<std::string>{c.contact_model} : std::set<std::string>{},
      "contact model");
  // The per-interval fluid forces evaluate every particle once per interval, no more: as many
  // evaluations as the particle counts the DEM sent each interval (the record's, every step;
  // the pour's count grows as its insertion adds beads).
  const auto counts = h5::File::open_read(out + "/run.h5")
                          .root()
                          .open_group("fields")
                          .open_group("particles")
                          .open_dataset("particle_count")
                          .read_all_u64();
  const uint64_t intervals = dem["intervals"];
  ASSERT_EQ(counts.size(), intervals);
  uint64_t evaluations = 0;
  for (uint64_t n : counts) evaluations += n;
  EXPECT_GT(evaluations, 0u);
  for (const auto& e : {"drag", "pressure_gradient"}) {
    if (c.dem_effects.count(e)) {
      EXPECT_EQ(s["effects"]["dem"][e]["particle_evaluations"].get<uint64_t>(), evaluations) << e;
    }
  }
  if (!c.fluid_effects.empty()) {
    EXPECT_EQ(keys(s["effects"]["fluid"]), c.fluid_effects);
    expect_built_only(s["counters"]["fluid"]["built"]["fluid_effect"], c.fluid_effects,
                      "fluid effect");
  }
}

const std::string kBed = COFLUX_SOURCE_DIR "/launch/scenes/fluidized_bed_small.toml";
const std::string kSphere = COFLUX_SOURCE_DIR "/launch/scenes/settling_sphere.toml";
const std::string kPour = COFLUX_SOURCE_DIR "/launch/scenes/pour_column.toml";

INSTANTIATE_TEST_SUITE_P(
    Scenes, EffectsCalled,
    ::testing::Values(Case{"fluidized_bed",
                           {kBed, "--set", "scene.duration=0.01"},
                           {"gravity", "pressure_gradient", "drag"},
                           {"advection", "viscosity", "gravity", "particle_coupling"},
                           "hertz_mindlin"},
                      Case{"fluidized_bed_dropped",
                           {kBed, "--set", "scene.duration=0.01", "--set",
                            "dem.effects=[\"gravity\", \"drag\"]", "--set",
                            "fluid.effects=[\"viscosity\", \"gravity\", \"particle_coupling\"]"},
                           {"gravity", "drag"},
                           {"viscosity", "gravity", "particle_coupling"},
                           "hertz_mindlin"},
                      Case{"settling_sphere",
                           {kSphere, "--set", "scene.duration=0.05"},
                           {"gravity", "pressure_gradient", "drag"},
                           {},
                           nullptr},
                      Case{"pour_column",
                           {kPour, "--set", "scene.duration=0.01"},
                           {"gravity", "pressure_gradient", "drag"},
                           {},
                           "hertz_mindlin"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace coflux::test
