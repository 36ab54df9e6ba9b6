#pragma once
// The windows a run averages its figures over. A scene with a constant inlet velocity has one
// plateau, averaged from output.average_from (default: half the duration) to the end. A scene
// whose inlet follows fluid.inlet_table (t0, U0, t1, U1, ...) has one plateau per hold of one
// velocity: between equal consecutive velocities, before the table's first time and after its
// last (the inlet holds the end values), neighbouring holds at one velocity being one plateau.
// The bed needs time to settle after each change, so each plateau is averaged over its second
// half, as the paper averages each velocity of its sweep.
#include <string>
#include <vector>

#include "common/scene.hpp"

namespace coflux {

struct Plateau {
  double begin = 0.0, end = 0.0;  // the averaging window, s
  double velocity = 0.0;          // superficial inlet velocity, m/s
  bool rising = true;             // fluidization branch (true) or defluidization (false)
};

std::vector<Plateau> plateaus_from_scene(const scene::Scene& s);

// True when the scene's inlet velocity follows a table with more than one plateau.
bool is_sweep(const std::vector<Plateau>& p);

}  // namespace coflux
