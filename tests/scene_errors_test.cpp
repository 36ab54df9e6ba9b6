// Error messages: fail() pointing where a key was set, and every malformed scene fixture refused
// at its file, line and key.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "common/scene.hpp"
#include "tests/scene_test_helpers.hpp"

namespace {

using coflux::scene::Scene;
using namespace scene_test_helpers;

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

// What is not a scene file is refused before it is read: a device (/dev/zero was read until the
// allocator gave up), a FIFO (read forever), a folder, a file past the size bound.
TEST(BadScenes, SpecialAndOversizedFilesAreRefusedUnread) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("coflux-scene-special-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string fifo = (dir / "scene.fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {std::string("/dev/zero"), fifo, dir.string()}) {
    const std::string e = error_of([&] { Scene::load_file(path); });
    EXPECT_EQ(e,
              path + ": not a regular file (a device, a FIFO or a folder): a scene is a TOML file");
  }
  const std::string big = (dir / "big.toml").string();
  {
    std::ofstream f(big);
    f << "# " << std::string((64u << 20) + 1, 'x') << "\n";
  }
  const std::string e = error_of([&] { Scene::load_file(big); });
  EXPECT_NE(e.find("bytes; a scene is at most 64 MiB"), std::string::npos) << e;
  std::filesystem::remove_all(dir);
}

// An override that is not UTF-8 is refused naming it, its bytes escaped: the message goes into
// summary.json, which must stay valid (the launcher once aborted there).
TEST(BadScenes, OverrideThatIsNotUtf8IsRefusedWithItsBytesEscaped) {
  const std::string e =
      error_of([] { Scene::load_file(kSettlingSphere, {std::string("scene.name=\"\xff\xfe\"")}); });
  EXPECT_EQ(e, "--set scene.name=\"\\xff\\xfe\": not valid UTF-8 (a scene is UTF-8 text)");
}

TEST(BadScenes, LoadTextUsesTheGivenSourceName) {
  const std::string e = error_of([] { Scene::load_text("[scene]\nname = 3\n", "inline"); });
  EXPECT_EQ(e, "inline:2: scene.name: expected a string, found an integer");
}

}  // namespace
