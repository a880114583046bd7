// The CHOLMOD factorizations of field/sparse_cholesky.h in both of CHOLMOD's modes (the
// switch 0 forces the supernodal LL^T, a huge one the simplicial LDL^T; the meshes of
// the tests are too small to reach kSupernodalSwitch on their own):
//  - both solve the Dirichlet grid Laplacian (real) and a Hermitian connection
//    Laplacian (complex) to round-off, and agree with each other;
//  - DefiniteCholesky tells a positive definite matrix from one with a single negative
//    eigenvalue whose diagonal is positive (the grid Laplacian shifted between its two
//    smallest eigenvalues, known in closed form), in both modes.
#include <gtest/gtest.h>

#include <Eigen/Sparse>
#include <cmath>
#include <complex>
#include <vector>

#include "skewframe/field/sparse_cholesky.h"

using namespace skewframe;

namespace {

constexpr double kSupernodal = 0, kSimplicial = 1e30;

// The 5-point Laplacian of an n x n grid with Dirichlet boundary, minus sigma I.
Eigen::SparseMatrix<double> grid_laplacian(int n, double sigma) {
  std::vector<Eigen::Triplet<double>> trip;
  auto id = [n](int i, int j) { return i * n + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      trip.emplace_back(id(i, j), id(i, j), 4.0 - sigma);
      if (i + 1 < n) { trip.emplace_back(id(i, j), id(i + 1, j), -1.0); trip.emplace_back(id(i + 1, j), id(i, j), -1.0); }
      if (j + 1 < n) { trip.emplace_back(id(i, j), id(i, j + 1), -1.0); trip.emplace_back(id(i, j + 1), id(i, j), -1.0); }
    }
  Eigen::SparseMatrix<double> A(n * n, n * n);
  A.setFromTriplets(trip.begin(), trip.end());
  return A;
}

// Eigenvalues of the n x n Dirichlet grid Laplacian: mu_k + mu_l, mu_k = 2 - 2 cos(k pi / (n + 1)).
double grid_mu(int n, int k) { return 2.0 - 2.0 * std::cos(k * M_PI / (n + 1)); }

}  // namespace

TEST(SparseCholesky, BothModesSolveTheGridLaplacianAlike) {
  const int n = 60;
  const Eigen::SparseMatrix<double> A = grid_laplacian(n, 0.0);
  Eigen::VectorXd b(A.rows());
  for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = std::sin(0.37 * static_cast<double>(i)) + 0.1;
  Eigen::VectorXd x[2];
  int m = 0;
  for (double sw : {kSupernodal, kSimplicial}) {
    DefiniteCholesky f(sw);
    f.compute(A);
    ASSERT_EQ(f.info(), Eigen::Success);
    EXPECT_EQ(f.supernodal(), sw == kSupernodal);
    EXPECT_TRUE(f.positive_definite());
    x[m] = f.solve(b);
    EXPECT_LT((A * x[m] - b).norm(), 1e-11 * b.norm());
    ++m;
  }
  EXPECT_LT((x[0] - x[1]).norm(), 1e-11 * x[1].norm());
}

TEST(SparseCholesky, TellsASingleNegativeEigenvalueInBothModes) {
  const int n = 40;
  const double l1 = 2 * grid_mu(n, 1), l2 = grid_mu(n, 1) + grid_mu(n, 2);
  ASSERT_LT(l1, l2);
  for (double sw : {kSupernodal, kSimplicial}) {
    const char* mode = sw == kSupernodal ? "supernodal" : "simplicial";
    // Below the smallest eigenvalue: definite.
    DefiniteCholesky below(sw);
    below.compute(grid_laplacian(n, 0.5 * l1));
    EXPECT_TRUE(below.positive_definite()) << mode;
    // Between the two smallest: one negative eigenvalue, every diagonal entry about 4.
    DefiniteCholesky between(sw);
    between.compute(grid_laplacian(n, 0.5 * (l1 + l2)));
    EXPECT_FALSE(between.positive_definite()) << mode;
    // The same object factors a definite matrix again afterwards (the descent grows mu
    // and refactors).
    between.factorize(grid_laplacian(n, 0.5 * l1));
    EXPECT_TRUE(between.positive_definite()) << mode;
  }
}

TEST(SparseCholesky, BothModesSolveAHermitianSystemAlike) {
  // A ring of n nodes with connection e^{i t} per edge (a discrete connection Laplacian
  // whose holonomy n t is not a multiple of 2 pi, so it is definite), plus its 2-ring.
  using Cx = std::complex<double>;
  const int n = 3000;
  std::vector<Eigen::Triplet<Cx>> trip;
  for (int i = 0; i < n; ++i)
    for (int step : {1, 2}) {
      const int j = (i + step) % n;
      const Cx r = std::polar(1.0, 0.013 * step);
      trip.emplace_back(i, i, 1.0);
      trip.emplace_back(j, j, 1.0);
      trip.emplace_back(i, j, -r);
      trip.emplace_back(j, i, -std::conj(r));
    }
  Eigen::SparseMatrix<Cx> A(n, n);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::VectorXcd b(n);
  for (int i = 0; i < n; ++i) b[i] = Cx(std::cos(0.1 * i), std::sin(0.23 * i));
  Eigen::VectorXcd x[2];
  int m = 0;
  for (double sw : {kSupernodal, kSimplicial}) {
    Eigen::CholmodDecomposition<Eigen::SparseMatrix<Cx>> f;
    configure_cholmod(f, sw);
    f.compute(A);
    ASSERT_EQ(f.info(), Eigen::Success);
    x[m] = f.solve(b);
    EXPECT_LT((A * x[m] - b).norm(), 1e-9 * b.norm());
    ++m;
  }
  EXPECT_LT((x[0] - x[1]).norm(), 1e-9 * x[1].norm());
}
