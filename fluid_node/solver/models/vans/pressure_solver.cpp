// The pressure solvers' registry lookup (pressure_solver.hpp); the solvers register themselves
// from pressure_solver_*.cpp.
#include "fluid_node/solver/models/vans/pressure_solver.hpp"

#include "common/scene_keys.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(
    Key("fluid.pressure_solver", Kind::String,
        "pressure Poisson solver (a registered name: cg, cg_jacobi, multigrid; checked by "
        "fluid_node)")
        .or_default(R"("cg")"),
    Key("fluid.pressure_tolerance", Kind::Double,
        "relative residual at which the pressure solve stops")
        .gt(0)
        .le(1e-2)
        .or_default("1e-10"),
    Key("fluid.pressure_max_iterations", Kind::Int, "iteration cap of the pressure solve")
        .ge(1)
        .or_default("10000"))

namespace coflux::fluid::vans {

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance,
                                                     int max_iterations, std::array<int, 3> cells) {
  return PressureSolverRegistry::instance().make(name, {tolerance, max_iterations, cells});
}

}  // namespace coflux::fluid::vans
