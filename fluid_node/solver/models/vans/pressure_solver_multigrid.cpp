// Conjugate gradient preconditioned by one geometric multigrid V-cycle: the fast path.
//   levels   cells merged 2 x 2 x 2 (an axis stops coarsening at one cell), coarse operator
//            A_c = P^T A P with P the piecewise-constant prolongation, so every level keeps the
//            variable face coefficients, the outlets and the pinned cell of the fine matrix;
//   smoother symmetric Gauss-Seidel, one forward sweep before the coarse correction and one
//            backward after, so the V-cycle is a symmetric positive definite preconditioner and CG
//            stays CG (more sweeps each way save fewer CG iterations than they cost:
//            bench/fluid_step_bench; bench-results/fluid_solver_notes.txt has the figures);
//   coarsest below 512 cells, solved exactly by sparse Cholesky (LDL^T).
// Stops at |b - A x| / |b| <= tolerance, the same criterion as the reference path.
#define EIGEN_DONT_PARALLELIZE  // see pressure_solver_cg.cpp
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "fluid_node/solver/models/vans/pressure_solver.hpp"

namespace coflux::fluid::vans {
namespace {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

// A level's operator as rows of a fixed width: the diagonal apart, then up to `width` neighbours
// (six on the 7-point grid and on every coarse level, which P^T A P keeps face-coupled), padded
// with zero weights on the row's own cell. The sweeps and products then run without the sparse
// format's row pointers and diagonal test, at a width the compiler knows on the grid, which makes
// the smoother and the products faster than on Eigen's row-major matrix (bench/fluid_step_bench;
// bench-results/fluid_solver_notes.txt has the figures).
struct Stencil {
  int width = 0;
  std::vector<int> col;     // width per row, in increasing column order (the sparse row's order)
  std::vector<double> val;  // width per row
  Eigen::VectorXd diag;

  void assign(const RowMatrix& a) {
    const Eigen::Index m = a.rows();
    width = 0;
    for (Eigen::Index row = 0; row < m; ++row) {
      int off = 0;
      for (RowMatrix::InnerIterator it(a, row); it; ++it) off += it.col() != row;
      width = std::max(width, off);
    }
    col.assign(size_t(m) * size_t(width), 0);
    val.assign(size_t(m) * size_t(width), 0.0);
    diag.setZero(m);
    for (Eigen::Index row = 0; row < m; ++row) {
      size_t slot = size_t(row) * size_t(width);
      const size_t end = slot + size_t(width);
      for (RowMatrix::InnerIterator it(a, row); it; ++it)
        if (it.col() == row)
          diag[row] = it.value();
        else
          col[slot] = int(it.col()), val[slot++] = it.value();
      for (; slot < end; ++slot) col[slot] = int(row);  // val 0: no weight
    }
  }

  // The off-diagonal part of row `row` applied to x; W the width when the compiler should know it.
  template <int W = 0>
  double off(Eigen::Index row, const Eigen::VectorXd& x) const {
    const int w = W ? W : width;
    const size_t s = size_t(row) * size_t(w);
    double sum = 0.0;
    for (int j = 0; j < w; ++j) sum += val[s + size_t(j)] * x[col[s + size_t(j)]];
    return sum;
  }

  // y = A x
  void apply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
    const Eigen::Index m = diag.size();
    if (width == 6)
      for (Eigen::Index row = 0; row < m; ++row) y[row] = diag[row] * x[row] + off<6>(row, x);
    else
      for (Eigen::Index row = 0; row < m; ++row) y[row] = diag[row] * x[row] + off(row, x);
  }
};

struct Level {
  RowMatrix a;  // kept to build the next level and the coarsest factorisation
  Stencil s;
  Eigen::VectorXd inv_diag, x, b, r;
  std::vector<int> parent;  // coarse cell of each cell (empty on the coarsest level)
  std::array<int, 3> n{};
};

class MultigridCg final : public PressureSolver {
 public:
  explicit MultigridCg(const PressureSolverSettings& s)
      : tolerance_(s.tolerance), max_iterations_(s.max_iterations), cells_(s.cells) {}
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
      l.s.assign(l.a);
      l.inv_diag = l.s.diag.cwiseInverse();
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
    const Stencil& a = levels_[0].s;
    Eigen::VectorXd r(b.size()), z(b.size()), p(b.size()), ap(b.size());
    a.apply(x, r);
    r = b - r;
    double rel = r.norm() / bnorm;
    if (rel <= tolerance_) return {0, rel, true};
    precondition(r, z);
    p = z;
    double rz = r.dot(z);
    int it = 0;
    while (it < max_iterations_) {
      a.apply(p, ap);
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
  template <int W>
  static void sweep_width(Level& l, bool forward) {
    const Eigen::Index m = l.x.size();
    if (forward)
      for (Eigen::Index row = 0; row < m; ++row)
        l.x[row] = (l.b[row] - l.s.off<W>(row, l.x)) * l.inv_diag[row];
    else
      for (Eigen::Index row = m - 1; row >= 0; --row)
        l.x[row] = (l.b[row] - l.s.off<W>(row, l.x)) * l.inv_diag[row];
  }
  static void sweep(Level& l, bool forward) {
    l.s.width == 6 ? sweep_width<6>(l, forward) : sweep_width<0>(l, forward);
  }

  void vcycle(size_t k) {
    Level& l = levels_[k];
    if (k + 1 == levels_.size()) {
      l.x = coarsest_.solve(l.b);
      return;
    }
    l.x.setZero();
    sweep(l, true);
    l.s.apply(l.x, l.r);
    l.r = l.b - l.r;
    Level& c = levels_[k + 1];
    c.b.setZero();
    for (Eigen::Index i = 0; i < l.r.size(); ++i) c.b[l.parent[size_t(i)]] += l.r[i];
    vcycle(k + 1);
    for (Eigen::Index i = 0; i < l.x.size(); ++i) l.x[i] += c.x[l.parent[size_t(i)]];
    sweep(l, false);
  }

  double tolerance_;
  int max_iterations_;
  std::array<int, 3> cells_;
  std::vector<Level> levels_;
  Eigen::SimplicialLDLT<SparseMatrix> coarsest_;
};

}  // namespace
}  // namespace coflux::fluid::vans

COFLUX_REGISTER_PRESSURE_SOLVER("multigrid", coflux::fluid::vans::MultigridCg)
