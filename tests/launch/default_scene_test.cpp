// The scene `coflux run` runs without a file is the shipped file, byte for byte.
#include "launch/default_scene.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "common/scene.hpp"

namespace {

using coflux::scene::Scene;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DefaultScene, EmbeddedDefaultIsTheShippedFile) {
  const std::string shipped =
      std::string(COFLUX_SOURCE_DIR) + "/launch/scenes/fluidized_bed_small.toml";
  const Scene file = Scene::load_file(shipped);
  const Scene embedded = coflux::launch::default_scene();
  EXPECT_EQ(embedded.source_name(), "<default scene>");
  EXPECT_EQ(embedded.original_text(), read_file(shipped));
  EXPECT_EQ(embedded.hash(), file.hash());
  EXPECT_EQ(embedded.get_string("scene.name"), "fluidized_bed_small");
  const Scene changed = coflux::launch::default_scene({"particles.density=7800"});
  EXPECT_DOUBLE_EQ(changed.get_double("particles.density"), 7800.0);
  EXPECT_NE(changed.hash(), embedded.hash());
}

}  // namespace
