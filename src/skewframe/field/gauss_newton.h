// Gauss-Newton solver of the MBO diffusion step (Desobry et al. Eq. 6; MATH.md sec. 4):
//   x_{n+1} = argmin_x  E_s(x) + b E_b(x) + tau |x - x_n|^2,   fixed directions held.
// The paper solves this with L-BFGS to convergence and remarks that Newton would do.
// Every term is a sum of squares, so we take Gauss-Newton steps: the coefficients are
// linearized, c_t(x_t + d_t) ~ c_t + J_t d_t, giving the SPD system
//   H d = -g,  H = 2 sum_(i,j) w_ij A_ij^T B A_ij + 8 b sum_s x_s x_s^T + 2 tau I,
// with A_ij d = J_i d_i - J_j d_j (the Gauss-Newton part of E_b keeps only its
// rank-one term). H is never assembled: it is applied facet by facet from the stored
// J_t, and the system is solved by conjugate gradients with a block-Jacobi
// preconditioner (one V x V block per facet), then a backtracking (Armijo) line search
// on the true objective. A few such steps replace the L-BFGS run of each MBO iteration.
//
// Per-facet work (coefficients, Jacobians, the operator) runs on all threads (OpenMP)
// when the problem is large enough to gain from it (gauss_newton.cpp, kParallelWork2D / 3D);
// every sum is taken over fixed chunks in a fixed order, so results do not depend on
// the number of threads.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "skewframe/field/smoothness_model.h"

namespace skewframe {

struct GaussNewtonOptions {
  int max_steps = 1;             // Gauss-Newton steps per diffusion solve
  int cg_max_iterations = 60;    // conjugate-gradient iterations per step
  double cg_tolerance = 1e-2;    // relative residual the CG stops at
  // The CG starts from the last accepted step of this solver, scaled to the multiple
  // that minimizes the quadratic model (gauss_newton.cpp), instead of from d = 0: in a
  // run of slow MBO steps the next step is close to the last. The stop test stays
  // relative to |g|, so a good start needs fewer iterations (none when it already meets
  // the tolerance) and the step is as accurate as from 0.
  bool warm_start = false;
};

// Whether the per-facet loops run on the OpenMP team: Auto by the problem's size
// (gauss_newton.cpp); Always / Never for tests (the results are the same bits either way).
enum class ParallelLoops { Auto, Always, Never };

class GaussNewtonDiffusion {
 public:
  // dim components per direction slot; free_slots / boundary_slots as in MboProblem.
  GaussNewtonDiffusion(SmoothnessModel model, int num_facets, int dim,
                       const std::vector<int>& free_slots, const std::vector<int>& boundary_slots,
                       double b, ParallelLoops loops = ParallelLoops::Auto);
  bool parallel() const { return parallel_; }
  // Lowers the diffusion objective from X (= x_n) in place; returns the number of
  // CG iterations used. Fixed entries of X never change.
  int solve(Eigen::VectorXd& X, double tau, const GaussNewtonOptions& opt) const;
  // E_s at X alone (the sum over pairs, in the same fixed-chunk order); with grad, its
  // gradient (set, not added) with the fixed entries zeroed.
  double smoothness(const Eigen::VectorXd& X, Eigen::VectorXd* grad) const;
  // The diffusion objective at X for the proximal centre Xn (for tests).
  double objective(const Eigen::VectorXd& X, const Eigen::VectorXd& Xn, double tau) const;

 private:
  template <int K, int V>
  friend struct GnKernels;
  // f at X; with grad: also the gradient (masked to the free entries), the
  // coefficients' Jacobians into J_ and, relaxed, their float copies into Jf_ and the
  // preconditioner blocks into Pf_.
  double evaluate(const Eigen::VectorXd& X, const Eigen::VectorXd& Xn, double tau,
                  Eigen::VectorXd* grad) const;
  // d = the preconditioned-CG solution of H d = -g at the last linearization.
  int cg(const Eigen::VectorXd& X, double tau, const Eigen::VectorXd& g, const GaussNewtonOptions& opt,
         Eigen::VectorXd& d) const;

  SmoothnessModel m_;
  int nf_, dim_, K_, V_;
  double b_;
  bool parallel_;                         // the per-facet loops run on the OpenMP team
  Eigen::VectorXd free_;                  // 1 on free entries, 0 on fixed ones
  std::vector<char> bnd_;                 // per slot: in the E_b term
  std::vector<int> nbr_start_;            // CSR of facet neighbours: entries of facet t
  std::vector<int> nbr_j_;                // per entry: the neighbour
  std::vector<double> nbr_w_;             // per entry: the pair's weight
  std::vector<double> wsum_;              // sum of pair weights per facet
  // Transport on curved surfaces (smoothness_model.h): per entry, (cos k t, sin k t) of
  // each coefficient pair, t the entry's connection angle seen from its facet; empty
  // when every angle is 0 (planar domains, 3D).
  std::vector<double> nbr_rot_;
  // Per facet, its first entry that turns (angle != 0): entries [nbr_start_[t],
  // nbr_turn_start_[t]) are compared as they are, the rest after transport; without
  // transport nbr_turn_start_[t] = nbr_start_[t + 1].
  std::vector<int> nbr_turn_start_;
  // Per facet 1 when all its entries are free and none is in the E_b term, so the CG
  // skips the masks (the same arithmetic: the masks multiply by 1).
  std::vector<char> plain_;
  mutable std::vector<double> c_, J_, u_;
  mutable std::vector<float> Jf_, Pf_;      // float copies of J_ and the preconditioner blocks (CG)
  mutable std::vector<double> r_, z_, p_, q_;  // CG vectors
  mutable Eigen::VectorXd d_prev_;             // the last accepted step (warm_start)
};

}  // namespace skewframe
