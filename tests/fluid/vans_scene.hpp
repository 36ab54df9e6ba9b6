#pragma once
// Builds a scene for the vans solver alone (no DDS): the sections every scene needs plus the
// fluid keys a test sets, written as TOML lines ("boundary_z_hi = \"outlet\"").
#include <string>
#include <vector>

#include "common/scene.hpp"

namespace coflux::fluid::test {

struct VansScene {
  std::string lo = "[0.0, 0.0, 0.0]", hi = "[1.0, 1.0, 1.0]", cells = "[4, 4, 4]";
  double interval = 1e-3;
  std::string scheme = "explicit";
  std::string gravity = "[0.0, 0.0, -9.81]";
  double density = 1000.0, viscosity = 1e-3;
  std::vector<std::string> fluid;   // extra lines of the [fluid] table
  std::vector<std::string> domain;  // extra lines of the [domain] table (a stretched grid's core)

  scene::Scene build(const std::string& name = "vans_test") const {
    std::string t = "[scene]\nname = \"" + name + "\"\nduration = 1.0\n";
    t += "[domain]\nlo = " + lo + "\nhi = " + hi + "\ncells = " + cells + "\n";
    for (const auto& l : domain) t += l + "\n";
    t += "[coupling]\nscheme = \"" + scheme + "\"\ninterval = " + std::to_string(interval) + "\n";
    t += "[gravity]\ng = " + gravity + "\n";
    t += "[fluid]\nmodel = \"vans\"\ndensity = " + std::to_string(density) +
         "\nviscosity = " + std::to_string(viscosity) + "\n";
    for (const auto& l : fluid) t += l + "\n";
    return scene::Scene::load_text(t, name + ".toml");
  }
};

}  // namespace coflux::fluid::test
