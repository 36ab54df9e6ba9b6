#pragma once
// Scenes in the paper's 42.3 mm column (a cylinder wall of radius 21.15 mm) with 2 mm glass beads
// and no fluid forces, for the DEM library tests and bench/nscd_pour_bench.cpp: the parts they
// share, and the pour of tests/dem/pour_test.cpp.
#include <cstdio>
#include <string>

#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem::test {

// [scene], [domain] from the floor to `top` (m) in `cells`, [coupling], [fluid] and the beads'
// diameter and density; then `particles_to_contacts` (the rest of [particles], then [dem] and
// [contacts]), and [walls]: `walls` (e.g. planes) and the cylinder.
inline std::string column_scene(const char* name, double duration, double top, const char* cells,
                                double interval, const std::string& particles_to_contacts,
                                const std::string& walls = "") {
  auto real = [](double v) {  // a TOML float, never an integer
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", v);
    std::string t = b;
    return t.find_first_of(".en") == std::string::npos ? t + ".0" : t;
  };
  char head[512];
  std::snprintf(head, sizeof head, R"([scene]
name = "%s"
duration = %s
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.0423, 0.0423, %s]
cells = %s
[coupling]
interval = %s
)",
                name, real(duration).c_str(), real(top).c_str(), cells, real(interval).c_str());
  return std::string(head) + kWaterAndGlassBeads + particles_to_contacts + "[walls]\n" + walls +
         "cylinder_axis = [0.02115, 0.02115]\ncylinder_radius = 0.02115\n";
}

// The paper's restitution and friction, bead-bead and bead-wall, as a [contacts] table's head.
inline constexpr const char* kPaperContacts = R"([contacts]
restitution = 0.9
wall_restitution = 0.9
friction = 0.3
wall_friction = 0.3
)";

// The pour box is the column up to 50 mm: a cloud of solid fraction 0.3 (random addition fills it
// quickly), falling at most 25 mm onto the bed below, impacts under 1 m/s; e = 0.9 and mu = 0.3
// for bead-bead and bead-wall pairs. Each test or run sets the contact model and the step.
inline std::string pour_column() {
  return column_scene("pour", 2.0, 0.06, "[2, 2, 3]", 1e-3, R"(init = "pour"
count = 5000
pour_lo = [0.0, 0.0, 0.0]
pour_hi = [0.0423, 0.0423, 0.05]
[dem]
effects = ["gravity"]
)" + std::string(kPaperContacts) + "max_impact_speed = 1.0\n",
                      "planes = [\"z_lo\"]\n");
}

}  // namespace coflux::dem::test
