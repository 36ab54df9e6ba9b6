// Shared by the scene tests (scene_load_test, scene_canonical_test, scene_errors_test): the
// shipped scene and the bad fixtures they load, the smallest valid scene, and reading a
// SceneError's message.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "common/scene.hpp"

namespace scene_test_helpers {

inline const std::string kSourceDir = COFLUX_SOURCE_DIR;
inline const std::string kSettlingSphere = kSourceDir + "/launch/scenes/settling_sphere.toml";
inline const std::string kBadDir = kSourceDir + "/tests/scenes_bad/";

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The SceneError message of `f`, or a test failure if it does not throw one.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const coflux::scene::SceneError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a SceneError";
  return "";
}

// The smallest valid scene; sections are appended per test.
inline const std::string kMinimal = R"([scene]
name = "minimal"
duration = 1

[domain]
lo = [0, 0, 0]
hi = [1, 1, 1]
cells = [1, 2, 3]

[coupling]
interval = 0.01
)";

}  // namespace scene_test_helpers
