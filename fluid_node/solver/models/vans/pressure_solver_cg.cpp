// Conjugate gradient on the SPD pressure matrix (Eigen), preconditioned by incomplete Cholesky
// ("cg") or by its diagonal ("cg_jacobi").
//
// Eigen would split each sparse product over OpenMP threads; on the coupling grid's sizes with
// the few cores a node shares, the threads' spin-waiting costs more than the split saves, so this
// file's products stay serial (bench-results/fluid_solver_notes.txt has the measurement).
#define EIGEN_DONT_PARALLELIZE
#include <Eigen/IterativeLinearSolvers>
#include <stdexcept>

#include "fluid_node/solver/models/vans/pressure_solver.hpp"

namespace coflux::fluid::vans {
namespace {

template <class Preconditioner>
class ConjugateGradient : public PressureSolver {
 public:
  ConjugateGradient(const char* name, const PressureSolverSettings& s) : name_(name) {
    cg_.setTolerance(s.tolerance);
    cg_.setMaxIterations(s.max_iterations);
  }
  const char* name() const override { return name_; }
  void set_matrix(const SparseMatrix& a) override {
    cg_.compute(a);
    if (cg_.info() != Eigen::Success)
      throw std::runtime_error("pressure preconditioner set-up failed");
  }
  SolveResult solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    if (b.squaredNorm() == 0.0) {
      x.setZero();
      return {0, 0.0, true};
    }
    x = cg_.solveWithGuess(b, x);
    return {int(cg_.iterations()), cg_.error(), cg_.info() == Eigen::Success};
  }

 private:
  const char* name_;
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Preconditioner> cg_;
};

class IncompleteCholeskyCg final
    : public ConjugateGradient<
          Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>> {
 public:
  explicit IncompleteCholeskyCg(const PressureSolverSettings& s) : ConjugateGradient("cg", s) {}
};

class JacobiCg final : public ConjugateGradient<Eigen::DiagonalPreconditioner<double>> {
 public:
  explicit JacobiCg(const PressureSolverSettings& s) : ConjugateGradient("cg_jacobi", s) {}
};

}  // namespace
}  // namespace coflux::fluid::vans

COFLUX_REGISTER_PRESSURE_SOLVER("cg", coflux::fluid::vans::IncompleteCholeskyCg)
COFLUX_REGISTER_PRESSURE_SOLVER("cg_jacobi", coflux::fluid::vans::JacobiCg)
