// The centre porosity model cannot feed a two-way fluid (dem_node/solver/scene_check.cpp): it is
// refused at start, naming the key and the size of the jump, and still accepted where eps never
// reaches the fluid (one_way coupling).
#include <gtest/gtest.h>

#include <numbers>

#include "common/scene.hpp"
#include "dem_node/solver/scene_check.hpp"

namespace coflux {
namespace {

scene::Scene scene_with(const std::vector<std::string>& sets) {
  return scene::Scene::load_file(COFLUX_SOURCE_DIR "/launch/scenes/fluidized_bed_small.toml", sets);
}

TEST(PorosityFeedback, CentreRefusedForTwoWay) {
  const auto s = scene_with({"dem.porosity_model=\"centre\""});
  try {
    dem::check_scene_names(s);
    FAIL() << "centre with two-way vans was accepted";
  } catch (const scene::SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dem.porosity_model"), std::string::npos) << what;
    // One 2 mm bead in a 5 mm cube: V_p / V_cell = 4.19e-9 / 1.25e-7 = 0.0335.
    const double jump = std::numbers::pi / 6 * 8e-9 / 1.25e-7;
    char expect[32];
    std::snprintf(expect, sizeof expect, "%.3g", jump);
    EXPECT_NE(what.find(expect), std::string::npos) << what;
    // The value came from an override, and the message says so (a file's would say FILE:LINE).
    EXPECT_NE(what.find("--set dem.porosity_model"), std::string::npos) << what;
  }
}

TEST(PorosityFeedback, CentreAcceptedOneWayAndKernelTwoWay) {
  EXPECT_NO_THROW(dem::check_scene_names(
      scene_with({"dem.porosity_model=\"centre\"", "coupling.scheme=\"one_way\""})));
  EXPECT_NO_THROW(dem::check_scene_names(scene_with({})));
}

}  // namespace
}  // namespace coflux
