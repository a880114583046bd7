// The connection Laplacian of a 2D frame field's double-angle slots on a curved surface
// (MATH.md sec. 9; the Hermitian "connection Laplacian" of Knoeppel et al. 2013,
// "Globally optimal direction fields"), used as the Riemannian descent's preconditioner
// (descend.cpp) where the plain facet-graph Laplacian would compare vectors written in
// differently turned tangent bases.
//
// Per pair (i, j, w, t) and slot a of i: w |x_ia - e^{-2it} x_jb|^2 with x a slot's
// double-angle vector as a complex number (a direction turned by t turns its double
// angle by 2 t), b the slot of j that holds the same direction in the field X the
// descent starts from (the slots carry no order: b = a or the other one); fixed slots
// enter as Dirichlet terms (dropped), plus a shift of 1e-4 of the mean diagonal.
// Factored once (complex LDL^T).
// Inputs: the smoothness model (pairs with their connection angles), the free slots
// (slot s = X[2s], X[2s+1]) and the field X. apply(v, out) = M^-1 v on the free slots
// (other entries 0).
#pragma once
#include <Eigen/Sparse>
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <complex>
#include <vector>

#include "skewframe/field/smoothness_model.h"

namespace skewframe {

class ConnectionLaplacian2D {
 public:
  ConnectionLaplacian2D(const SmoothnessModel& model, const std::vector<int>& free_slots, const Eigen::VectorXd& X);
  bool ok() const { return ok_; }
  void apply(const Eigen::VectorXd& v, Eigen::VectorXd& out) const;

  // Whether a model carries transport (a curved surface in 2D): any pair angle != 0.
  static bool needed(const SmoothnessModel& model, int dim);

 private:
  bool ok_ = false;
  std::vector<int> row_, slot_;
  // CHOLMOD (faster than Eigen's own), simplicial or supernodal (sparse_cholesky.h).
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<std::complex<double>>> ldlt_;
};

}  // namespace skewframe
