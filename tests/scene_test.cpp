#include "common/scene.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>

#include "common/scene_schema.hpp"

namespace {

using coflux::scene::Scene;
using coflux::scene::SceneError;
using coflux::scene::Vec3;

const std::string kSourceDir = COFLUX_SOURCE_DIR;
const std::string kSettlingSphere = kSourceDir + "/launch/scenes/settling_sphere.toml";
const std::string kBadDir = kSourceDir + "/tests/scenes_bad/";

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// 1-based line of the first line whose text, less leading blanks, starts with `prefix`; keeps the
// tests right when someone edits the shipped scene.
int line_of(const std::string& text, std::string_view prefix) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto b = line.find_first_not_of(" \t");
    if (b != std::string::npos && std::string_view(line).substr(b).starts_with(prefix)) return n;
  }
  ADD_FAILURE() << "no line starts with " << prefix;
  return -1;
}

// The SceneError message of `f`, or a test failure if it does not throw one.
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const SceneError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a SceneError";
  return "";
}

// The smallest valid scene; sections are appended per test.
const std::string kMinimal = R"([scene]
name = "minimal"
duration = 1

[domain]
lo = [0, 0, 0]
hi = [1, 1, 1]
cells = [1, 2, 3]

[coupling]
interval = 0.01
)";

uint64_t fnv1a64(std::string_view s) {
  uint64_t h = 14695981039346656037ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

// ---------------------------------------------------------------------------------------------
// The shipped scene and the embedded default

TEST(SettlingSphere, LoadsItsValues) {
  const Scene s = Scene::load_file(kSettlingSphere);
  EXPECT_EQ(s.source_name(), kSettlingSphere);
  EXPECT_EQ(s.get_string("scene.name"), "settling_sphere");
  EXPECT_DOUBLE_EQ(s.get_double("scene.duration"), 1.0);
  EXPECT_EQ(s.get_vec3("domain.hi"), Vec3(0.1, 0.1, 1.0));
  EXPECT_EQ(s.get_int3("domain.cells"), (std::array<int64_t, 3>{5, 5, 50}));
  EXPECT_EQ(s.get_string("fluid.model"), "reservoir");
  EXPECT_DOUBLE_EQ(s.get_double("fluid.density"), 1000.0);
  EXPECT_DOUBLE_EQ(s.get_double("fluid.viscosity"), 1.0e-3);
  EXPECT_EQ(s.get_vec3("gravity.g"), Vec3(0.0, 0.0, -9.81));
  EXPECT_DOUBLE_EQ(s.get_double("particles.diameter"), 2.0e-3);
  ASSERT_EQ(s.get_vec3_list("particles.positions").size(), 1u);
  EXPECT_EQ(s.get_vec3_list("particles.positions")[0], Vec3(0.05, 0.05, 0.95));
  EXPECT_EQ(s.get_int("dem.substeps"), 10);
  EXPECT_EQ(s.get_strings("dem.effects"),
            (std::vector<std::string>{"gravity", "pressure_gradient", "drag"}));
  EXPECT_DOUBLE_EQ(s.get_double("drag.mn"), 4.7);
  EXPECT_EQ(s.get_strings("output.metrics"), std::vector<std::string>{"terminal_velocity"});
  EXPECT_TRUE(s.overrides().empty());
  EXPECT_EQ(s.original_text(), read_file(kSettlingSphere));
}

TEST(SettlingSphere, FillsDefaultsAndLeavesOptionalKeysUnset) {
  const Scene s = Scene::load_file(kSettlingSphere);
  // Present in the file's sections but not written: filled.
  EXPECT_DOUBLE_EQ(s.get_double("coupling.ready_timeout"), 30.0);
  EXPECT_DOUBLE_EQ(s.get_double("coupling.step_deadline"), 60.0);
  EXPECT_EQ(s.get_int("output.progress_every"), 1);
  // Whole section absent but needing nothing: filled too.
  ASSERT_TRUE(s.has("contacts.model"));
  EXPECT_EQ(s.get_string("contacts.model"), "none");
  EXPECT_DOUBLE_EQ(s.get_double("contacts.restitution"), 0.9);
  EXPECT_DOUBLE_EQ(s.get_double("contacts.friction"), 0.3);
  // Optional without default: absent, and reading it says so.
  EXPECT_FALSE(s.has("scene.description"));
  EXPECT_FALSE(s.has("particles.velocities"));
  const std::string e = error_of([&] { s.get_vec3_list("particles.velocities"); });
  EXPECT_NE(e.find("particles.velocities: not set and has no default"), std::string::npos) << e;
}

TEST(DefaultScene, EmbeddedDefaultIsTheShippedFile) {
  const std::string shipped = kSourceDir + "/launch/scenes/fluidized_bed_small.toml";
  const Scene file = Scene::load_file(shipped);
  const Scene embedded = Scene::embedded_default();
  EXPECT_EQ(embedded.source_name(), "<default scene>");
  EXPECT_EQ(embedded.original_text(), read_file(shipped));
  EXPECT_EQ(embedded.hash(), file.hash());
  EXPECT_EQ(embedded.get_string("scene.name"), "fluidized_bed_small");
  const Scene changed = Scene::embedded_default({"particles.density=7800"});
  EXPECT_DOUBLE_EQ(changed.get_double("particles.density"), 7800.0);
  EXPECT_NE(changed.hash(), embedded.hash());
}

TEST(ShippedScenes, EveryOneLoadsAgainstTheSchema) {
  // A misspelt key or a value out of range in a scene the docs tell users to run is found here,
  // not an hour into the run.
  size_t loaded = 0;
  for (const char* dir : {"/launch/scenes", "/bench/scenes"})
    for (const auto& e : std::filesystem::directory_iterator(kSourceDir + dir)) {
      if (e.path().extension() != ".toml") continue;
      SCOPED_TRACE(e.path().string());
      try {
        const Scene s = Scene::load_file(e.path().string());
        EXPECT_FALSE(s.get_string("scene.name").empty());
        EXPECT_GT(s.get_double("scene.duration"), 0.0);
        ++loaded;
      } catch (const SceneError& x) {
        ADD_FAILURE() << x.what();
      }
    }
  EXPECT_GE(loaded, 16u);  // the scenes shipped when this test was written
}

// ---------------------------------------------------------------------------------------------
// Canonical text and hash

TEST(Canonical, RoundTripKeepsTextAndHash) {
  const Scene s = Scene::load_file(kSettlingSphere, {"contacts.model=hertz_mindlin"});
  const Scene back = Scene::load_text(s.canonical_text(), "canonical");
  EXPECT_EQ(back.canonical_text(), s.canonical_text());
  EXPECT_EQ(back.hash(), s.hash());
  EXPECT_EQ(back.get_string("contacts.model"), "hertz_mindlin");
}

TEST(Canonical, RoundTripKeepsAwkwardStringsAndNumbers) {
  const Scene s = Scene::load_text(
      kMinimal, "awkward.toml",
      {R"(scene.description="say \"hi\"\n\ttab \\ back")", "coupling.interval=0.1",
       "coupling.ready_timeout=1e-300", "gravity.g=[0.1, -0.0, 123456789.123456789]"});
  EXPECT_EQ(s.get_string("scene.description"), "say \"hi\"\n\ttab \\ back");
  const Scene back = Scene::load_text(s.canonical_text(), "canonical");
  EXPECT_EQ(back.get_string("scene.description"), s.get_string("scene.description"));
  EXPECT_EQ(back.get_double("coupling.ready_timeout"), 1e-300);
  EXPECT_EQ(back.get_vec3("gravity.g"), s.get_vec3("gravity.g"));
  EXPECT_EQ(back.hash(), s.hash());
}

TEST(Canonical, IndependentOfFormattingOrderAndComments) {
  const Scene a = Scene::load_text(kMinimal, "a.toml");
  const Scene b = Scene::load_text(R"(# same scene, written differently
[coupling]
interval = 1e-2   # s
[domain]
cells = [1, 2, 3]
hi = [1.0, 1.0, 1.0]
lo = [0.0, 0.0, 0.0]
[scene]
duration = 1.0
name = 'minimal'
)",
                                   "b.toml");
  EXPECT_EQ(a.canonical_text(), b.canonical_text());
  EXPECT_EQ(a.hash(), b.hash());
  // Integers given for doubles come out as doubles.
  EXPECT_NE(a.canonical_text().find("duration = 1.0\n"), std::string::npos) << a.canonical_text();
}

TEST(Canonical, HashIsFnv1aOfCanonicalText) {
  const Scene s = Scene::load_file(kSettlingSphere);
  EXPECT_EQ(s.hash(), fnv1a64(s.canonical_text()));
  EXPECT_NE(s.hash(), fnv1a64(""));
}

TEST(Canonical, ValueChangeChangesHash) {
  const Scene a = Scene::load_text(kMinimal, "a.toml");
  const Scene b = Scene::load_text(kMinimal, "a.toml", {"scene.duration=2"});
  EXPECT_NE(a.hash(), b.hash());
}

// ---------------------------------------------------------------------------------------------
// Overrides

TEST(Overrides, ChangeTheValueAndTheHash) {
  const Scene base = Scene::load_file(kSettlingSphere);
  const std::vector<std::string> set = {"particles.density=7800"};
  const Scene s = Scene::load_file(kSettlingSphere, set);
  EXPECT_DOUBLE_EQ(s.get_double("particles.density"), 7800.0);
  EXPECT_NE(s.hash(), base.hash());
  EXPECT_EQ(s.overrides(), set);
  EXPECT_EQ(s.original_text(), base.original_text());
}

TEST(Overrides, TakeTomlListsAndBareStrings) {
  const Scene s = Scene::load_file(kSettlingSphere, {"fluid.velocity=[0,0,0.1]", "drag.law=paper",
                                                     "coupling.scheme=semi_implicit",
                                                     "scene.name=42", "dem.effects=[\"drag\"]"});
  EXPECT_EQ(s.get_vec3("fluid.velocity"), Vec3(0.0, 0.0, 0.1));
  EXPECT_EQ(s.get_string("drag.law"), "paper");
  EXPECT_EQ(s.get_string("coupling.scheme"), "semi_implicit");
  EXPECT_EQ(s.get_string("scene.name"), "42");
  EXPECT_EQ(s.get_strings("dem.effects"), std::vector<std::string>{"drag"});
}

TEST(Overrides, LastOneWins) {
  const Scene s = Scene::load_text(kMinimal, "m.toml", {"scene.duration=2", "scene.duration=3"});
  EXPECT_DOUBLE_EQ(s.get_double("scene.duration"), 3.0);
}

TEST(Overrides, CanAddKeysAndSections) {
  // [contacts] is absent from the shipped scene; [fluid] is absent from kMinimal.
  const Scene s = Scene::load_file(kSettlingSphere, {"contacts.model=hertz_mindlin"});
  EXPECT_EQ(s.get_string("contacts.model"), "hertz_mindlin");
  const Scene m =
      Scene::load_text(kMinimal, "m.toml",
                       {"fluid.density=1000", "fluid.viscosity=1e-3", "scene.description=added"});
  EXPECT_DOUBLE_EQ(m.get_double("fluid.density"), 1000.0);
  EXPECT_EQ(m.get_string("fluid.model"), "reservoir");  // defaults of the new section filled
  EXPECT_EQ(m.get_string("scene.description"), "added");
  EXPECT_FALSE(Scene::load_text(kMinimal, "m.toml").has("fluid.model"));
}

TEST(Overrides, ReplaceABadFileValueBeforeValidation) {
  const Scene s = Scene::load_file(kBadDir + "wrong_type.toml", {"particles.density=2500"});
  EXPECT_DOUBLE_EQ(s.get_double("particles.density"), 2500.0);
}

TEST(Overrides, UnknownKeyIsRefusedWithSuggestion) {
  const std::string e = error_of([] { Scene::load_file(kSettlingSphere, {"fluid.densty=3"}); });
  EXPECT_EQ(e, "--set fluid.densty=3: unknown key 'fluid.densty' (did you mean 'fluid.density'?)");
}

TEST(Overrides, WrongTypeIsRefusedNamingTheOverride) {
  const std::string e =
      error_of([] { Scene::load_file(kSettlingSphere, {"fluid.density=heavy"}); });
  EXPECT_EQ(e,
            "--set fluid.density=heavy: fluid.density: expected a number (kg/m^3), found a string");
  const std::string e2 = error_of([] { Scene::load_file(kSettlingSphere, {"dem.substeps=2.5"}); });
  EXPECT_EQ(e2,
            "--set dem.substeps=2.5: dem.substeps: expected an integer, found a floating-point "
            "number");
}

TEST(Overrides, OutOfRangeIsRefusedNamingTheOverride) {
  const std::string e =
      error_of([] { Scene::load_file(kSettlingSphere, {"contacts.restitution=1.5"}); });
  EXPECT_EQ(e, "--set contacts.restitution=1.5: contacts.restitution: must be in [0, 1], got 1.5");
}

TEST(Overrides, MalformedOverridesAreRefused) {
  EXPECT_EQ(error_of([] { Scene::load_file(kSettlingSphere, {"fluid.density"}); }),
            "--set fluid.density: expected KEY=VALUE");
  EXPECT_EQ(error_of([] { Scene::load_file(kSettlingSphere, {"=3"}); }),
            "--set =3: expected KEY=VALUE");
  EXPECT_EQ(error_of([] { Scene::load_file(kSettlingSphere, {"fluid=3"}); }),
            "--set fluid=3: 'fluid' is a section; set its keys one at a time");
}

TEST(Overrides, BadChoiceSuggestsTheChoiceItAbbreviates) {
  const std::string e =
      error_of([] { Scene::load_file(kSettlingSphere, {"coupling.scheme=semi"}); });
  EXPECT_EQ(e.rfind("--set coupling.scheme=semi: coupling.scheme: must be one of ", 0), 0u) << e;
  EXPECT_NE(e.find("(did you mean 'semi_implicit'?)"), std::string::npos) << e;
}

TEST(Overrides, NewSectionMustStillBeComplete) {
  const std::string e =
      error_of([] { Scene::load_text(kMinimal, "m.toml", {"particles.diameter=0.001"}); });
  EXPECT_EQ(e.rfind("--set particles.diameter=0.001: particles.density: missing required key", 0),
            0u)
      << e;
}

// ---------------------------------------------------------------------------------------------
// fail(): callers' cross-key checks point where the key was set

TEST(Fail, PointsAtTheFileLine) {
  const Scene s = Scene::load_file(kSettlingSphere);
  const int line = line_of(read_file(kSettlingSphere), "hi =");
  const std::string e = error_of([&] { s.fail("domain.hi", "must be above domain.lo"); });
  EXPECT_EQ(e,
            kSettlingSphere + ":" + std::to_string(line) + ": domain.hi: must be above domain.lo");
}

TEST(Fail, PointsAtTheOverride) {
  const Scene s = Scene::load_file(kSettlingSphere, {"domain.hi=[0, 0, 0]"});
  const std::string e = error_of([&] { s.fail("domain.hi", "must be above domain.lo"); });
  EXPECT_EQ(e, "--set domain.hi=[0, 0, 0]: domain.hi: must be above domain.lo");
}

TEST(Fail, DefaultsAndUnsetKeysPointAtTheirSection) {
  const Scene s = Scene::load_file(kSettlingSphere);
  const std::string text = read_file(kSettlingSphere);
  const std::string e = error_of([&] { s.fail("coupling.ready_timeout", "too short"); });
  EXPECT_EQ(e, kSettlingSphere + ":" + std::to_string(line_of(text, "[coupling]")) +
                   ": coupling.ready_timeout: too short (the value is the default)");
  const std::string e2 = error_of([&] { s.fail("particles.velocities", "needed here"); });
  EXPECT_EQ(e2, kSettlingSphere + ":" + std::to_string(line_of(text, "[particles]")) +
                    ": particles.velocities: needed here");
}

// ---------------------------------------------------------------------------------------------
// Getters

TEST(Getters, UnknownKeyIsRefusedWithSuggestion) {
  const Scene s = Scene::load_file(kSettlingSphere);
  const std::string e = error_of([&] { s.get_double("fluid.densty"); });
  EXPECT_NE(e.find("fluid.densty: not a scene key (did you mean 'fluid.density'?)"),
            std::string::npos)
      << e;
  EXPECT_NE(error_of([&] { s.has("particle.diameter"); }).find("'particles.diameter'"),
            std::string::npos);
}

TEST(Getters, KindMismatchIsRefused) {
  const Scene s = Scene::load_file(kSettlingSphere);
  const std::string e = error_of([&] { s.get_int("fluid.density"); });
  EXPECT_NE(e.find("fluid.density: is a Double key"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { s.get_vec3("domain.cells"); }).find("domain.cells"), std::string::npos);
}

TEST(Getters, IntegersAreAcceptedForDoubles) {
  const Scene s = Scene::load_text(kMinimal, "m.toml");
  EXPECT_DOUBLE_EQ(s.get_double("scene.duration"), 1.0);
  EXPECT_EQ(s.get_vec3("domain.hi"), Vec3(1.0, 1.0, 1.0));
}

TEST(Getters, FarOffKeyGetsNoSuggestion) {
  const Scene s = Scene::load_file(kSettlingSphere);
  const std::string e = error_of([&] { s.get_double("fluid.zzzzzzzzzz"); });
  EXPECT_NE(e.find("fluid.zzzzzzzzzz: not a scene key"), std::string::npos) << e;
  EXPECT_EQ(e.find("did you mean"), std::string::npos) << e;
}

// ---------------------------------------------------------------------------------------------
// The schema itself

TEST(Schema, KeysAreUniqueAndInKnownSections) {
  std::set<std::string> seen;
  std::set<std::string> sections_with_keys;
  for (const auto& key : coflux::scene::all_keys()) {
    EXPECT_TRUE(seen.insert(key.path).second) << "duplicate " << key.path;
    EXPECT_FALSE(key.name().empty()) << key.path;
    EXPECT_NE(coflux::scene::find_section(key.section()), nullptr) << key.path;
    EXPECT_FALSE(key.required && key.default_toml.has_value()) << key.path;
    EXPECT_FALSE(key.description.empty()) << key.path;
    sections_with_keys.insert(std::string(key.section()));
  }
  for (const auto& section : coflux::scene::all_sections()) {
    EXPECT_TRUE(sections_with_keys.count(section.name)) << "empty section " << section.name;
  }
}

TEST(Schema, EveryDefaultIsValidAndFilled) {
  // Every section present, so every default is parsed and checked by the loader.
  const Scene s = Scene::load_text(kMinimal + R"(
[fluid]
density = 1000
viscosity = 1e-3
[gravity]
[particles]
diameter = 1e-3
density = 2500
[dem]
[drag]
[contacts]
[output]
)",
                                   "all.toml");
  for (const auto& key : coflux::scene::all_keys()) {
    EXPECT_EQ(s.has(key.path), key.required || key.default_toml.has_value()) << key.path;
  }
  EXPECT_DOUBLE_EQ(s.get_double("drag.mn"), 3.0);
  EXPECT_TRUE(s.get_strings("output.metrics").empty());
}

// ---------------------------------------------------------------------------------------------
// Malformed scenes: each names the file, the line and the key

struct BadScene {
  std::string file;
  int line;  // 0: the error has no line
  std::string key;
  std::string message;  // a part of the message after "KEY: "
};

void PrintTo(const BadScene& b, std::ostream* os) { *os << b.file; }

const std::vector<BadScene>& bad_scenes() {
  static const std::vector<BadScene> list = {
      {"syntax_error.toml", 19, "particles.diameter", "syntax error: "},
      {"syntax_error_in_array.toml", 23, "particles.positions", "syntax error: "},
      {"syntax_error_header.toml", 18, "particles", "syntax error: "},
      {"unknown_key.toml", 17, "fluid.velocty", "unknown key (did you mean 'fluid.velocity'?)"},
      {"unknown_section.toml", 18, "partcles",
       "unknown section [partcles] (did you mean 'particles'?)"},
      {"top_level_key.toml", 2, "seed", "unknown key"},
      {"section_not_table.toml", 2, "gravity",
       "expected a table [gravity], found a floating-point number"},
      {"wrong_type.toml", 20, "particles.density", "expected a number (kg/m^3), found a string"},
      {"negative_diameter.toml", 19, "particles.diameter", "must be in (0, 1] m, got -0.002 m"},
      {"restitution_above_one.toml", 25, "contacts.restitution", "must be in [0, 1], got 1.2"},
      {"missing_required.toml", 14, "fluid.viscosity", "missing required key in [fluid]"},
      {"missing_section.toml", 0, "coupling", "missing required section [coupling]"},
      {"velocities_length_mismatch.toml", 22, "particles.velocities",
       "has 1 entry but particles.positions has 2 entries"},
      {"nan_value.toml", 16, "fluid.viscosity", "must be a finite number, found nan"},
      {"float_for_int.toml", 24, "dem.substeps",
       "expected an integer, found a floating-point number"},
      {"bad_choice.toml", 12, "coupling.scheme",
       R"(must be one of "explicit", "semi_implicit", "one_way", got "implicit" (did you mean 'explicit'?))"},
      {"duplicate_effect.toml", 24, "dem.effects", R"(element [2]: "gravity" is listed twice)"},
      {"vec3_wrong_length.toml", 8, "domain.hi",
       "expected an array of 3 numbers (m), found an array of 2 elements"},
      {"cells_out_of_range.toml", 9, "domain.cells", "element [1]: must be in [1, 4096], got 0"},
      {"element_error_in_multiline_array.toml", 23, "particles.positions",
       "element [1][1]: expected a number (m), found a string"},
  };
  return list;
}

class BadSceneTest : public testing::TestWithParam<BadScene> {};

TEST_P(BadSceneTest, IsRefusedAtFileLineAndKey) {
  const BadScene& bad = GetParam();
  const std::string path = kBadDir + bad.file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const std::string e = error_of([&] { Scene::load_file(path); });
  const std::string where = bad.line > 0 ? path + ":" + std::to_string(bad.line) : path;
  const std::string prefix = where + ": " + bad.key + ": ";
  EXPECT_EQ(e.rfind(prefix, 0), 0u) << "expected prefix: " << prefix << "\ngot: " << e;
  EXPECT_NE(e.find(bad.message, prefix.size()), std::string::npos)
      << "expected: " << bad.message << "\ngot: " << e;
}

INSTANTIATE_TEST_SUITE_P(Fixtures, BadSceneTest, testing::ValuesIn(bad_scenes()),
                         [](const testing::TestParamInfo<BadScene>& info) {
                           std::string name = info.param.file.substr(0, info.param.file.find('.'));
                           return name;
                         });

TEST(BadScenes, EveryFixtureIsChecked) {
  std::set<std::string> listed;
  for (const auto& b : bad_scenes()) listed.insert(b.file);
  size_t found = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kBadDir)) {
    if (entry.path().extension() != ".toml") continue;
    ++found;
    EXPECT_TRUE(listed.count(entry.path().filename().string()))
        << entry.path() << " is not in bad_scenes()";
  }
  EXPECT_EQ(found, listed.size());
}

TEST(BadScenes, MissingFileNamesThePath) {
  const std::string path = kBadDir + "does_not_exist.toml";
  const std::string e = error_of([&] { Scene::load_file(path); });
  EXPECT_EQ(e.rfind(path + ": cannot open scene file", 0), 0u) << e;
}

TEST(BadScenes, LoadTextUsesTheGivenSourceName) {
  const std::string e = error_of([] { Scene::load_text("[scene]\nname = 3\n", "inline"); });
  EXPECT_EQ(e, "inline:2: scene.name: expected a string, found an integer");
}

}  // namespace
