// The pressure paths against an exact factorisation, on the matrices the projection assembles:
// -div(K grad q) on a grid of cells with a positive coefficient per face, closed walls (no flux),
// periodic axes (the stencil wraps), Dirichlet outlet faces (a larger diagonal) and solid cells
// (a row of its own diagonal). Every path must stop at |b - A x| / |b| <= tolerance, and so lie
// within cond(A) * tolerance of the exact answer, checked against Eigen's LDL^T. The grids are
// large enough (over 512 cells) for the multigrid to coarsen at least once; the odd and two-cell
// periodic axes are where its 2 x 2 x 2 aggregates fold both neighbours of a cell into one
// coarse cell.
#include "fluid_node/solver/models/vans/pressure_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <array>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using coflux::fluid::vans::make_pressure_solver;
using coflux::fluid::vans::SparseMatrix;

struct Grid {
  std::array<int, 3> n;
  std::array<bool, 3> periodic;
  bool outlet_top = false;    // Dirichlet faces on z = top: the matrix is nonsingular
  bool solid_centre = false;  // one solid cell: its row is its own diagonal
};

SparseMatrix poisson(const Grid& g, std::mt19937& rng) {
  std::uniform_real_distribution<double> coef(0.2, 5.0);  // porosity-weighted faces vary
  const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
  auto cell = [&](int i, int j, int k) { return i + nx * (j + ny * k); };
  const int m = nx * ny * nz, solid = g.solid_centre ? cell(nx / 2, ny / 2, nz / 2) : -1;
  std::vector<Eigen::Triplet<double, int>> t;
  std::vector<double> diag(size_t(m), 0.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::array<int, 3> p{i, j, k};
        for (int a = 0; a < 3; ++a) {
          std::array<int, 3> q = p;
          if (++q[a] == g.n[size_t(a)]) {
            if (!g.periodic[size_t(a)]) continue;
            q[a] = 0;
          }
          const int c0 = cell(p[0], p[1], p[2]), c1 = cell(q[0], q[1], q[2]);
          if (c0 == c1 || c0 == solid || c1 == solid) continue;  // one-cell periodic axis
          const double w = coef(rng);
          t.emplace_back(c0, c1, -w);
          t.emplace_back(c1, c0, -w);
          diag[size_t(c0)] += w;
          diag[size_t(c1)] += w;
        }
        if (g.outlet_top && k == nz - 1 && cell(i, j, k) != solid)
          diag[size_t(cell(i, j, k))] += 2.0 * coef(rng);
      }
  if (solid >= 0) diag[size_t(solid)] = 1.0;
  if (!g.outlet_top) diag[0] += diag[0];  // the pinned cell of a closed system
  for (int c = 0; c < m; ++c) t.emplace_back(c, c, diag[size_t(c)]);
  SparseMatrix a(m, m);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

void expect_solves(const Grid& g, const std::string& name) {
  std::mt19937 rng(7);
  const SparseMatrix a = poisson(g, rng);
  const Eigen::Index m = a.rows();
  Eigen::VectorXd b(m);
  std::normal_distribution<double> normal;
  for (Eigen::Index i = 0; i < m; ++i) b[i] = normal(rng);
  Eigen::SimplicialLDLT<SparseMatrix> exact(a);
  ASSERT_EQ(exact.info(), Eigen::Success);
  const Eigen::VectorXd x_exact = exact.solve(b);

  // cond(A) by power iteration on A and on A^-1 (the factorisation): both extreme eigenvalues
  // are approached from inside, so the estimate is low, by less than the factor 2 the bound allows.
  auto largest = [&](auto&& apply) {
    Eigen::VectorXd v = Eigen::VectorXd::Ones(m), w(m);
    double lambda = 0;
    for (int it = 0; it < 300; ++it) {
      w = apply(v);
      lambda = v.dot(w) / v.dot(v);
      v = w / w.norm();
    }
    return lambda;
  };
  const double lambda_max =
      largest([&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return a * v; });
  const double lambda_min =
      1.0 / largest([&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return exact.solve(v); });
  ASSERT_GT(lambda_min, 0.0) << "the test matrix is not positive definite";
  const double cond = 2.0 * lambda_max / lambda_min;

  const double tolerance = 1e-10;
  auto solver = make_pressure_solver(name, tolerance, 20000, g.n);
  ASSERT_TRUE(solver);
  solver->set_matrix(a);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m);
  const auto r = solver->solve(b, x);
  EXPECT_TRUE(r.converged) << name << ": stopped at " << r.relative_residual;
  const double residual = (b - a * x).norm() / b.norm();
  EXPECT_LE(residual, tolerance * (1 + 1e-6)) << name << " reports " << r.relative_residual;
  EXPECT_LE((x - x_exact).norm() / x_exact.norm(), cond * tolerance)
      << name << " on " << g.n[0] << "x" << g.n[1] << "x" << g.n[2] << ", cond " << cond;

  // A second solve from the answer is the warm start of a settled flow: no iteration at all.
  const auto again = solver->solve(b, x);
  EXPECT_EQ(again.iterations, 0);
}

class PressureSolvers : public ::testing::TestWithParam<std::string> {};

TEST_P(PressureSolvers, ClosedBoxWithAPinnedCellMatchesTheExactSolve) {
  expect_solves({{18, 16, 15}, {false, false, false}, false, false}, GetParam());
}

TEST_P(PressureSolvers, OutletAboveAndASolidCellMatchTheExactSolve) {
  expect_solves({{16, 16, 20}, {false, false, false}, true, true}, GetParam());
}

TEST_P(PressureSolvers, OddAndTwoCellPeriodicAxesMatchTheExactSolve) {
  // x: 21 cells periodic, whose last aggregate holds one cell that neighbours the first one;
  // y: 2 cells periodic, both neighbours of a cell in one coarse cell from the first level.
  expect_solves({{21, 2, 50}, {true, true, false}, true, false}, GetParam());
}

TEST_P(PressureSolvers, PeriodicBoxWithAOneCellAxisMatchesTheExactSolve) {
  expect_solves({{24, 1, 26}, {true, true, true}, false, false}, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Paths, PressureSolvers, ::testing::Values("cg", "cg_jacobi", "multigrid"));

// Each solver registers itself by name; an unknown name is refused with the registered ones.
TEST(PressureSolverRegistry, UnknownNameListsTheKnownSolvers) {
  try {
    make_pressure_solver("gauss_seidel", 1e-8, 100, {4, 4, 4});
    FAIL() << "an unknown pressure solver must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown pressure solver 'gauss_seidel'"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("(known: cg, cg_jacobi, multigrid)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
