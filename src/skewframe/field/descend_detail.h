// Pieces shared by the two descents of the field optimizer (descend.cpp: the
// Riemannian L-BFGS; descend_newton.cpp: the Gauss-Newton / Levenberg-Marquardt one).
#pragma once
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "skewframe/field/descend.h"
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

// The slots of facet j matched to those of facet i (a frame's slots carry no order, 3D
// directions no sign): slot a of i to slot perm[a] of j, the permutation with the
// largest sum of agreements. 2D: the dot products of the double-angle vectors, j's
// turned by -2 angle into i's tangent basis (a pair's connection angle, 0 on planar
// domains), sign[a] = 1; 3D: |dot| of the directions, sign[a] the sign of the dot.
// Used by the descents' Laplacian preconditioners (descend.cpp, connection_laplacian.cpp).
void match_slots(const Eigen::VectorXd& X, int dim, int vars, int i, int j, double angle, int* perm, double* sign);

// v minus, per free slot, its component along the slot's direction in X (X unit there).
void project_tangent(const Eigen::VectorXd& X, const MboProblem& P, Eigen::VectorXd& v);

// Every free slot of X normalized.
void retract(Eigen::VectorXd& X, const MboProblem& P);

// Repairs the frames of X that are degenerate at the start (MboProblem::repair: their
// free directions turned the least that makes them valid); `mask` is 1 on the free entries.
// Sets was_degenerate[t] for the facets still degenerate after it (fully fixed or
// unrepairable: left alone). Returns the number repaired.
int repair_degenerate(Eigen::VectorXd& X, const MboProblem& P, const Eigen::VectorXd& mask,
                      std::vector<char>& was_degenerate);

// The unknowns both descents move: the free slots of X minus the facets held at the
// edge of degeneracy (descend.h). The constructor retracts X and repairs the frames
// degenerate at the start (R.repaired_facets).
struct ActiveSet {
  const MboProblem& P;
  Eigen::VectorXd mask;  // 1 on the entries still free (not fixed, not held)
  std::vector<char> held, was_degenerate;

  ActiveSet(const MboProblem& p, Eigen::VectorXd& X, DescendResult& R);
  // E_s at X; out = its Riemannian gradient over the active entries.
  double gradient(Smoothness& S, const Eigen::VectorXd& X, Eigen::VectorXd& out) const;
  // Holds every facet whose frame X makes degenerate (not held yet, not degenerate at
  // the start; R.held_facets counts them); true when any was.
  bool hold_new_degenerate(const Eigen::VectorXd& X, DescendResult& R);
  // Whether X makes a frame degenerate that is not held yet (nor degenerate at the start).
  bool makes_new_degenerate(const Eigen::VectorXd& X) const;
  // Whether facet t is such a frame in X.
  bool newly_degenerate(const Eigen::VectorXd& X, int t) const;
};

// The stop test on the stationarity measure: "zero energy" (E <= E_zero), "converged"
// (|g| <= g_stop), else nullptr.
const char* stationary(double E, double E_zero, double gn, double g_stop);

// Records an accepted iteration in R (energy, time, projected gradient norm), calls
// opt.on_iteration and returns the stop reason that holds after it: "interrupted"
// (opt.should_stop), stationary(), "stalled" (the window rule of DescendOptions), or
// nullptr to go on.
const char* record_iteration(DescendResult& R, double E, double gn, double seconds, const DescendOptions& opt,
                             double E_zero, double g_stop);

}  // namespace skewframe::descend_detail
