// The pressure solvers' registry lookup (pressure_solver.hpp); the solvers register themselves
// from pressure_solver_*.cpp.
#include "fluid_node/solver/models/vans/pressure_solver.hpp"

namespace coflux::fluid::vans {

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance,
                                                     int max_iterations, std::array<int, 3> cells) {
  return PressureSolverRegistry::instance().make(name, {tolerance, max_iterations, cells});
}

}  // namespace coflux::fluid::vans
