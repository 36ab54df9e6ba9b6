#pragma once
// Builds a scene for the vans solver alone (no DDS): the sections every scene needs plus the
// fluid keys a test sets, written as TOML lines ("boundary_z_hi = \"outlet\"").
#include <cmath>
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

inline constexpr double kSphereD = 1e-3;  // m

// The fixed sphere of the drag tests: 1 mm in water at Re = 1000 U; cells per diameter n, box
// half-width w d (quarter) or the full box, lengths in d upstream and downstream.
inline VansScene sphere_box(double re, int n, double w, double up, double down, bool quarter) {
  VansScene sc;
  const double u = re * 1e-3;
  const double x0 = quarter ? 0.0 : -w * kSphereD;
  auto num = [](double x) { return std::to_string(x); };
  sc.lo = "[" + num(x0) + ", " + num(x0) + ", 0.0]";
  sc.hi =
      "[" + num(w * kSphereD) + ", " + num(w * kSphereD) + ", " + num((up + down) * kSphereD) + "]";
  const int nx = int(std::lround((quarter ? 1 : 2) * w * n)),
            nz = int(std::lround((up + down) * n));
  sc.cells = "[" + std::to_string(nx) + ", " + std::to_string(nx) + ", " + std::to_string(nz) + "]";
  sc.gravity = "[0.0, 0.0, 0.0]";
  sc.interval = 1e-3;
  sc.fluid = {"effects = [\"advection\", \"viscosity\", \"immersed_sphere\"]",
              "velocity = [0.0, 0.0, " + num(u) + "]",
              "inlet_velocity = " + num(u),
              "boundary_x_lo = \"slip\"",
              "boundary_y_lo = \"slip\"",
              "boundary_x_hi = \"slip\"",
              "boundary_y_hi = \"slip\"",
              "boundary_z_lo = \"inlet\"",
              "boundary_z_hi = \"outlet\"",
              "sphere_centre = [0.0, 0.0, " + num(up * kSphereD) + "]",
              "sphere_diameter = " + num(kSphereD),
              "sphere_mask = \"inner\"",
              "pressure_solver = \"multigrid\"",
              "pressure_tolerance = 1e-10",
              "[output]",
              "metrics = [\"drag_force\", \"drag_coefficient\", \"reynolds\"]"};
  return sc;
}

// A line of the [fluid] table rewritten ("sphere_mask", "\"interpolated\"").
inline void set_fluid_key(VansScene& sc, const std::string& key, const std::string& value) {
  for (auto& l : sc.fluid)
    if (l.rfind(key + " =", 0) == 0) l = key + " = " + value;
}

}  // namespace coflux::fluid::test
