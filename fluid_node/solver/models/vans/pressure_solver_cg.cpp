// Conjugate gradient on the SPD pressure matrix (Eigen), preconditioned by incomplete Cholesky
// or by its diagonal.
//
// Eigen would split each sparse product over OpenMP threads; on the coupling grid's sizes (10^3 to
// 10^6 cells) with two shared cores the threads' spin-waiting costs more than it saves (measured:
// 30x slower on a 64 x 64 grid while another build ran), so this file's products stay serial.
#define EIGEN_DONT_PARALLELIZE
#include <Eigen/IterativeLinearSolvers>
#include <stdexcept>

#include "fluid_node/solver/models/vans/pressure_solver.hpp"

namespace coflux::fluid::vans {
namespace {

template <class Preconditioner>
class ConjugateGradient final : public PressureSolver {
 public:
  ConjugateGradient(const char* name, double tolerance, int max_iterations) : name_(name) {
    cg_.setTolerance(tolerance);
    cg_.setMaxIterations(max_iterations);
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

}  // namespace

std::unique_ptr<PressureSolver> make_multigrid_solver(double tolerance, int max_iterations,
                                                      std::array<int, 3> cells);

std::unique_ptr<PressureSolver> make_cg_solver(const std::string& name, double tolerance,
                                               int max_iterations) {
  if (name == "cg")
    return std::make_unique<ConjugateGradient<
        Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>>(
        "cg", tolerance, max_iterations);
  if (name == "cg_jacobi")
    return std::make_unique<ConjugateGradient<Eigen::DiagonalPreconditioner<double>>>(
        "cg_jacobi", tolerance, max_iterations);
  return nullptr;
}

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance,
                                                     int max_iterations, std::array<int, 3> cells) {
  if (auto s = make_cg_solver(name, tolerance, max_iterations)) return s;
  if (name == "multigrid") return make_multigrid_solver(tolerance, max_iterations, cells);
  throw std::invalid_argument("unknown pressure solver '" + name +
                              "' (known: cg, cg_jacobi, multigrid)");
}

}  // namespace coflux::fluid::vans
