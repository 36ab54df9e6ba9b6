// The resolved scene as text: canonical text and its hash, and the schema's own defaults.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "common/scene.hpp"
#include "common/scene_schema.hpp"
#include "tests/scene_test_helpers.hpp"

namespace {

using coflux::scene::Scene;
using namespace scene_test_helpers;

uint64_t fnv1a64(std::string_view s) {
  uint64_t h = 14695981039346656037ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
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
[insertion]
region_lo = [[0.0, 0.0, 0.0]]
region_hi = [[0.01, 0.01, 0.01]]
count = 1
)",
                                   "all.toml");
  for (const auto& key : coflux::scene::all_keys()) {
    EXPECT_EQ(s.has(key.path), key.required || key.default_toml.has_value()) << key.path;
  }
  EXPECT_DOUBLE_EQ(s.get_double("drag.mn"), 3.0);
  EXPECT_TRUE(s.get_strings("output.metrics").empty());
}

}  // namespace
