// The constrained least-squares solve and the greedy rounding of a mixed-integer
// least-squares map (Bommes, Zimmer, Kobbelt,
// "Mixed-Integer Quadrangulation", SIGGRAPH 2009, Sec. 3.2), shared by the planar /
// surface integer-grid map (integer_grid_map.h) and the cut 3D map
// (integer_grid_map_3d.h). Linear constraints are rows sum_j a_j x_j = rhs; rounding a
// variable appends the row x_j = value. The loop:
//  - variables within 1e-9 of an integer are fixed there at once;
//  - otherwise the one of lowest group (the caller's order: singular first, ...) and,
//    within it, closest to an integer is fixed at the nearest integer and the map solved
//    again;
//  - a rounding the constraints cannot meet (the solve's residual exceeds 1e-6: the value
//    is already implied, and not that integer) is undone and the variable left to them;
//  - a rounding that folds more elements than before tries the other neighbouring
//    integer and keeps the one that folds fewer.
// Written here because no Debian package offers a mixed-integer constrained
// least-squares solver (CoMISo is not packaged).
#pragma once
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace skewframe {

struct LinearRow {
  std::vector<std::pair<int, double>> terms;
  double rhs = 0;
};

// minimize x^T H x - 2 g^T x subject to the rows C x = d, by an augmented Lagrangian on
// the penalty system (H + reg I + W C^T C) x = g + C^T (W d - y): one factorization per
// call, then multiplier_iterations + 1 solves with updates y += W (C x - d). The fill-in
// ordering is computed once (rows added by rounding only touch the diagonal); H and g are
// read at every call (the planar map stiffens H between calls). Written here because
// CoMISo, which eliminates the constraints instead, is not packaged.
class ConstrainedSolve {
 public:
  using SpMat = Eigen::SparseMatrix<double>;
  // `what` starts the NumericalError messages ("integer-grid map", ...).
  ConstrainedSolve(const SpMat& H, const Eigen::VectorXd& g, double W, double reg, int multiplier_iterations,
                   std::string what);
  // Solves into x and returns the largest |C x - d| (0 without rows).
  double operator()(const std::vector<LinearRow>& rows, Eigen::VectorXd& x);

 private:
  const SpMat& H_;
  const Eigen::VectorXd& g_;
  double W_;
  SpMat reg_;
  int iterations_;
  std::string what_;
  Eigen::SimplicialLDLT<SpMat> solver_;
  bool analyzed_ = false;
};

// The classes of unknowns the rows tie together exactly, ignoring the energy: each row
// that reduces to two unknowns with coefficients +-1 once the others' classes are
// substituted (a transition with its translation rounded, an iso-line row) joins them,
// x_a = +-x_b + c, and a row that reduces to one unknown fixes its class. Rows of more
// unknowns (a transition whose translation is still free) join nothing. x_i =
// sign[i] x_{root[i]} + offset[i]; root[i] = -1 when x_i is fixed at offset[i]. Two
// unknowns with the same (root, sign, offset) are equal under every solution.
struct RowClasses {
  std::vector<int> root;
  std::vector<double> sign, offset;
  bool same(int a, int b) const {
    return root[a] == root[b] && sign[a] == sign[b] && std::abs(offset[a] - offset[b]) <= 1e-9;
  }
};
RowClasses row_classes(int n, const std::vector<LinearRow>& rows);

// `solve` re-solves x under the current rows and returns the largest constraint
// residual; `count_flips` counts the folded elements of the current x. `fixed` marks the
// variables already rounded (or given up on). Returns the number of rounding steps;
// x ends solved under the final rows.
// batch > 1 (the 3D map, whose singular-edge vertices make thousands of candidates):
// each step first tries to fix the `batch` candidates of the lowest group nearest to
// integers together, with one solve; kept when the constraints hold and no more elements
// fold than before, else undone, the batch halved and one candidate rounded as above.
int greedy_round(Eigen::VectorXd& x, const std::vector<int>& candidates, const std::vector<int>& group,
                 std::vector<char>& fixed, std::vector<LinearRow>& rows, const std::function<double()>& solve,
                 const std::function<int()>& count_flips, int batch = 1);

}  // namespace skewframe
