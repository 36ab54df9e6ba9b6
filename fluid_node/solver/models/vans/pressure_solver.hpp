#pragma once
// The pressure Poisson solve of the projection, -div(K grad q) = b with K > 0 per face (SPD once
// the constant is fixed). Picked by name (fluid.pressure_solver) from a registry that each solver
// joins from its own file with COFLUX_REGISTER_PRESSURE_SOLVER, so a new solver is one new file;
// every path stops at the relative residual |b - A q| / |b| <= fluid.pressure_tolerance.
//   cg         Eigen's conjugate gradient, incomplete-Cholesky preconditioner (reference path)
//   cg_jacobi  the same with a diagonal preconditioner (cheap set-up, more iterations)
//   multigrid  conjugate gradient preconditioned by a geometric multigrid V-cycle (fast path)
#include <Eigen/Sparse>
#include <array>
#include <memory>
#include <string>

#include "common/registry.hpp"

namespace coflux::fluid::vans {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

struct SolveResult {
  int iterations = 0;
  double relative_residual = 0.0;
  bool converged = false;
};

// What every pressure solver is built from.
struct PressureSolverSettings {
  double tolerance;          // relative residual at which a solve stops
  int max_iterations;        // per solve
  std::array<int, 3> cells;  // the grid (cell index i + nx (j + ny k)), which a multigrid coarsens
};

class PressureSolver {
 public:
  static constexpr const char* kind = "pressure solver";
  virtual ~PressureSolver() = default;
  virtual const char* name() const = 0;
  // Called when the matrix changes; the solver may factorise it.
  virtual void set_matrix(const SparseMatrix& a) = 0;
  // x holds the initial guess on entry.
  virtual SolveResult solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
};

using PressureSolverRegistry = Registry<PressureSolver, const PressureSolverSettings&>;

// The registered solver `name`; an unknown name throws std::invalid_argument listing the known.
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance,
                                                     int max_iterations, std::array<int, 3> cells);

}  // namespace coflux::fluid::vans

// COFLUX_REGISTER_PRESSURE_SOLVER("name", CLASS): CLASS has a constructor from
// PressureSolverSettings (COFLUX_REGISTER builds from a scene; a pressure solver is built from its
// settings alone, so that tests can build one without a scene).
#define COFLUX_REGISTER_PRESSURE_SOLVER(NAME, CLASS)                                \
  namespace {                                                                       \
  [[maybe_unused]] const bool COFLUX_CONCAT(registered_, __LINE__) =                \
      ::coflux::fluid::vans::PressureSolverRegistry::instance().add(                \
          NAME, [](const ::coflux::fluid::vans::PressureSolverSettings& settings) { \
            return std::unique_ptr<::coflux::fluid::vans::PressureSolver>(          \
                std::make_unique<CLASS>(settings));                                 \
          });                                                                       \
  }
