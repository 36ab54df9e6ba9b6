// Conjugate gradient preconditioned by one geometric multigrid V-cycle: the fast path.
//   levels   cells merged 2 x 2 x 2 (an axis stops coarsening at one cell), coarse operator
//            A_c = P^T A P with P the piecewise-constant prolongation, so every level keeps the
//            variable face coefficients, the outlets and the pinned cell of the fine matrix;
//   smoother symmetric Gauss-Seidel (forward before the coarse correction, backward after), so
//            the V-cycle is a symmetric positive definite preconditioner and CG stays CG;
//   coarsest below 512 cells, solved exactly by sparse Cholesky (LDL^T).
// Stops at |b - A x| / |b| <= tolerance, the same criterion as the reference path.
#define EIGEN_DONT_PARALLELIZE  // see pressure_solver_cg.cpp
#include <Eigen/SparseCholesky>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "fluid_node/models/vans/pressure_solver.hpp"

namespace coflux::fluid::vans {
namespace {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

struct Level {
  RowMatrix a;
  Eigen::VectorXd inv_diag, x, b, r;
  std::vector<int> parent;  // coarse cell of each cell (empty on the coarsest level)
  std::array<int, 3> n{};
};

class MultigridCg final : public PressureSolver {
 public:
  MultigridCg(double tolerance, int max_iterations, std::array<int, 3> cells)
      : tolerance_(tolerance), max_iterations_(max_iterations), cells_(cells) {}
  const char* name() const override { return "multigrid"; }

  void set_matrix(const SparseMatrix& a) override {
    levels_.clear();
    levels_.emplace_back();
    levels_[0].a = a;
    levels_[0].n = cells_;
    while (levels_.back().a.rows() >= 512) {
      Level& fine = levels_.back();
      std::array<int, 3> nc;
      for (int d = 0; d < 3; ++d) nc[d] = (fine.n[d] + 1) / 2;
      if (nc == fine.n) break;
      fine.parent.resize(size_t(fine.a.rows()));
      for (int k = 0; k < fine.n[2]; ++k)
        for (int j = 0; j < fine.n[1]; ++j)
          for (int i = 0; i < fine.n[0]; ++i)
            fine.parent[size_t(i + fine.n[0] * (j + fine.n[1] * k))] =
                i / 2 + nc[0] * (j / 2 + nc[1] * (k / 2));
      std::vector<Eigen::Triplet<double, int>> t;
      t.reserve(size_t(fine.a.nonZeros()));
      for (int row = 0; row < fine.a.outerSize(); ++row)
        for (RowMatrix::InnerIterator it(fine.a, row); it; ++it)
          t.emplace_back(fine.parent[size_t(row)], fine.parent[size_t(it.col())], it.value());
      Level coarse;
      coarse.n = nc;
      const int m = nc[0] * nc[1] * nc[2];
      coarse.a.resize(m, m);
      coarse.a.setFromTriplets(t.begin(), t.end());
      coarse.a.prune(0.0);
      levels_.push_back(std::move(coarse));
    }
    for (auto& l : levels_) {
      const Eigen::Index m = l.a.rows();
      l.inv_diag = l.a.diagonal().cwiseInverse();
      l.x.setZero(m);
      l.b.setZero(m);
      l.r.setZero(m);
    }
    coarsest_.compute(SparseMatrix(levels_.back().a));
    if (coarsest_.info() != Eigen::Success)
      throw std::runtime_error("multigrid: coarsest-level factorisation failed");
  }

  SolveResult solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    const double bnorm = b.norm();
    if (bnorm == 0.0) {
      x.setZero();
      return {0, 0.0, true};
    }
    const RowMatrix& a = levels_[0].a;
    Eigen::VectorXd r = b - a * x, z(b.size()), p(b.size()), ap(b.size());
    double rel = r.norm() / bnorm;
    if (rel <= tolerance_) return {0, rel, true};
    precondition(r, z);
    p = z;
    double rz = r.dot(z);
    int it = 0;
    while (it < max_iterations_) {
      ap.noalias() = a * p;
      const double alpha = rz / p.dot(ap);
      x += alpha * p;
      r -= alpha * ap;
      ++it;
      rel = r.norm() / bnorm;
      if (rel <= tolerance_) break;
      precondition(r, z);
      const double rz_new = r.dot(z);
      p = z + (rz_new / rz) * p;
      rz = rz_new;
    }
    return {it, rel, rel <= tolerance_};
  }

 private:
  void precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) {
    levels_[0].b = r;
    vcycle(0);
    z = levels_[0].x;
  }

  // One Gauss-Seidel sweep over the rows, forward or backward.
  static void sweep(Level& l, bool forward) {
    const Eigen::Index m = l.a.rows();
    for (Eigen::Index s = 0; s < m; ++s) {
      const Eigen::Index row = forward ? s : m - 1 - s;
      double sum = l.b[row];
      for (RowMatrix::InnerIterator it(l.a, row); it; ++it)
        if (it.col() != row) sum -= it.value() * l.x[it.col()];
      l.x[row] = sum * l.inv_diag[row];
    }
  }

  void vcycle(size_t k) {
    Level& l = levels_[k];
    if (k + 1 == levels_.size()) {
      l.x = coarsest_.solve(l.b);
      return;
    }
    l.x.setZero();
    sweep(l, true);
    sweep(l, true);
    l.r.noalias() = l.b - l.a * l.x;
    Level& c = levels_[k + 1];
    c.b.setZero();
    for (Eigen::Index i = 0; i < l.r.size(); ++i) c.b[l.parent[size_t(i)]] += l.r[i];
    vcycle(k + 1);
    for (Eigen::Index i = 0; i < l.x.size(); ++i) l.x[i] += c.x[l.parent[size_t(i)]];
    sweep(l, false);
    sweep(l, false);
  }

  double tolerance_;
  int max_iterations_;
  std::array<int, 3> cells_;
  std::vector<Level> levels_;
  Eigen::SimplicialLDLT<SparseMatrix> coarsest_;
};

}  // namespace

std::unique_ptr<PressureSolver> make_multigrid_solver(double tolerance, int max_iterations,
                                                      std::array<int, 3> cells) {
  return std::make_unique<MultigridCg>(tolerance, max_iterations, cells);
}

}  // namespace coflux::fluid::vans
