#pragma once
// A small scene for the DEM library tests: 2 mm glass beads in a 20 mm box, no fluid forces and
// no gravity unless a test asks, so that contacts alone act. Tests set the rest with overrides.
#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "common/scene.hpp"
#include "common/scene_grid.hpp"

namespace coflux::dem::test {

inline constexpr double kDiameter = 2e-3, kDensity = 2442.0;

// The 20 mm box of 2 x 2 x 2 cells at a 10 us interval: [scene], [domain], [coupling].
inline constexpr const char* kSmallBox = R"([scene]
name = "dem_test"
duration = 1.0
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.02, 0.02, 0.02]
cells = [2, 2, 2]
[coupling]
interval = 1.0e-5
)";

// Water and the paper's glass beads: the [fluid] table and the head of [particles].
inline constexpr const char* kWaterAndGlassBeads = R"([fluid]
density = 1000.0
viscosity = 1.0e-3
[particles]
diameter = 2.0e-3
density = 2442.0
)";
inline double bead_mass() {
  return kDensity * std::numbers::pi * kDiameter * kDiameter * kDiameter / 6.0;
}

inline std::string vec_list(const std::vector<Eigen::Vector3d>& v) {
  std::string s = "[";
  char buf[128];
  for (size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g, %.17g]", i ? ", " : "", v[i].x(), v[i].y(),
                  v[i].z());
    s += buf;
  }
  return s + "]";
}

// positions/velocities: one per bead. `sets` are extra KEY=VALUE overrides.
inline scene::Scene bead_scene(const std::vector<Eigen::Vector3d>& positions,
                               const std::vector<Eigen::Vector3d>& velocities,
                               std::vector<std::string> sets) {
  const std::string text = std::string(kSmallBox) + kWaterAndGlassBeads +
                           "positions = " + vec_list(positions) +
                           "\nvelocities = " + vec_list(velocities) + R"(
[dem]
substeps = 10
effects = []
)";
  return scene::Scene::load_text(text, "dem_test.toml", sets);
}

}  // namespace coflux::dem::test
