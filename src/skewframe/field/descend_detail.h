// Pieces shared by the two descents of the field optimizer (descend.cpp: the
// Riemannian L-BFGS; descend_newton.cpp: the Gauss-Newton / Levenberg-Marquardt one).
#pragma once
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "skewframe/field/gauss_newton.h"
#include "skewframe/field/mbo.h"

namespace skewframe::descend_detail {

// E_s and its Euclidean gradient (fixed entries zero) through the parallel kernel when
// the problem has a least-squares model, else through P.energy.
struct Smoothness {
  const MboProblem& P;
  std::vector<int> free_idx;
  std::unique_ptr<GaussNewtonDiffusion> kernel;
  int evaluations = 0;

  explicit Smoothness(const MboProblem& p);
  double operator()(const Eigen::VectorXd& X, Eigen::VectorXd* grad);
};

// v minus, per free slot, its component along the slot's direction in X (X unit there).
void project_tangent(const Eigen::VectorXd& X, const MboProblem& P, Eigen::VectorXd& v);

// Every free slot of X normalized.
void retract(Eigen::VectorXd& X, const MboProblem& P);

// Repairs the frames of X that are degenerate at the start (MboProblem::repair: their
// free directions made orthogonal to the others); `mask` is 1 on the free entries.
// Sets was_degenerate[t] for the facets still degenerate after it (fully fixed or
// unrepairable: left alone). Returns the number repaired.
int repair_degenerate(Eigen::VectorXd& X, const MboProblem& P, const Eigen::VectorXd& mask,
                      std::vector<char>& was_degenerate);

}  // namespace skewframe::descend_detail
