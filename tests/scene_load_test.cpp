// Loading a scene: the shipped scenes and the embedded default, --set overrides, and the typed
// getters.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "common/scene.hpp"
#include "tests/scene_test_helpers.hpp"

namespace {

using coflux::scene::Scene;
using coflux::scene::SceneError;
using coflux::scene::Vec3;
using namespace scene_test_helpers;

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
  EXPECT_GE(loaded, 16u);  // a floor: a moved or emptied folder must not pass by loading nothing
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

}  // namespace
