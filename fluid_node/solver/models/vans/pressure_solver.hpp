#pragma once
// The pressure Poisson solve of the projection, -div(K grad q) = b with K > 0 per face (SPD once
// the constant is fixed). Picked by fluid.pressure_solver; every path stops at the relative
// residual |b - A q| / |b| <= fluid.pressure_tolerance.
//   cg         Eigen's conjugate gradient, incomplete-Cholesky preconditioner (reference path)
//   cg_jacobi  the same with a diagonal preconditioner (cheap set-up, more iterations)
//   multigrid  conjugate gradient preconditioned by a geometric multigrid V-cycle (fast path)
#include <Eigen/Sparse>
#include <array>
#include <memory>
#include <string>

namespace coflux::fluid::vans {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

struct SolveResult {
  int iterations = 0;
  double relative_residual = 0.0;
  bool converged = false;
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual const char* name() const = 0;
  // Called when the matrix changes; the solver may factorise it.
  virtual void set_matrix(const SparseMatrix& a) = 0;
  // x holds the initial guess on entry.
  virtual SolveResult solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
};

// cells: the grid (cell index i + nx (j + ny k)), which the multigrid coarsens.
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance,
                                                     int max_iterations, std::array<int, 3> cells);

}  // namespace coflux::fluid::vans
