// MBO optimization of a non-orthogonal frame field, 2D or 3D (Desobry et al., Eq. 6;
// MATH.md sec. 4). Each iteration:
//   1. diffusion: x_{n+1} = argmin_x E_s(x) + b E_b(x) + tau |x - x_n|^2 over the free
//      directions (fixed ones held exactly), by L-BFGS (LBFGSpp);
//   2. renormalization of every free direction to unit length.
// Two phases (ours; MATH.md sec. 7 asks for a rule that neither stops on a plateau
// nor mistakes slow progress for convergence):
//  - explore: the plain scheme at the nominal tau, as in the paper. Its steps may raise
//    E_s (at unit vectors) for a while: that is how it jumps across barriers, e.g. when
//    singularity pairs annihilate. It ends when the mean change over `window`
//    iterations stops decreasing E_s; the best iterate is kept.
//  - descend: from the best iterate, a step that raises E_s is undone and retried with
//    tau doubled (a shorter step); after a run of 5 accepted steps tau is halved back
//    toward its nominal value. E_s never rises in this phase.
// The diffusion step is solved by Gauss-Newton with matrix-free preconditioned CG
// (field/gauss_newton.h, the default) or by truncated L-BFGS. `MboSolver::Paper` is the
// paper's scheme as printed, kept as the reference for speed and quality: plain MBO
// iterations at the nominal tau with L-BFGS to convergence in each, until the stop rule
// below holds; the best iterate is returned.
// Stop rule (both phases): the mean decrease over the last `window` iterations falls
// below `tolerance * E + absolute_tolerance * E_0`; or E <= absolute_tolerance * E_0;
// or the iteration cap. The window keeps the scheme going across plateaus where the
// energy decreases slowly but steadily (the 30 deg rhombus).
#pragma once
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "skewframe/field/gauss_newton.h"
#include "skewframe/field/smoothness_model.h"

namespace skewframe {

enum class MboSolver {
  GaussNewton,  // two phases, Gauss-Newton + CG diffusion steps (default)
  Lbfgs,        // two phases, L-BFGS diffusion steps truncated at inner_max_iterations
  Paper,        // the paper's scheme: plain MBO, L-BFGS to convergence every step
};
const char* solver_name(MboSolver s);

struct MboOptions {
  double tau = 0.5;                 // proximal weight (paper: 1/2)
  double b = 10;                    // unit-norm weight on boundary facets (paper: 10)
  int max_iterations = 1000;        // MBO iteration cap
  double tolerance = 1e-5;          // relative mean decrease per iteration to stop at
  double absolute_tolerance = 1e-12;  // relative to the initial energy
  int window = 10;                  // iterations the mean decrease is taken over
  int explore_iterations = 200;     // cap of the explore phase (0: descend only)
  MboSolver solver = MboSolver::GaussNewton;
  GaussNewtonOptions gauss_newton;  // Gauss-Newton steps, CG iterations and tolerance
  int inner_max_iterations = 50;    // L-BFGS iterations per diffusion step (Lbfgs)
  double inner_tolerance = 1e-8;    // L-BFGS relative gradient tolerance (Lbfgs, Paper)
  std::function<void(int iter, double energy, double rel_change, double seconds)> on_iteration;
};

struct MboIteration {
  int iteration;
  double energy;    // E_s at unit vectors after the step
  double tau;       // tau used for the accepted step
  int inner_iterations;  // L-BFGS iterations, or CG iterations (Gauss-Newton)
  bool descend;     // false in the explore phase, true in the monotone descend phase
  double seconds = 0;  // since the start of this optimization
};

// The state X holds `dim` components per direction; direction slot s is
// X[dim * s .. dim * s + dim - 1]. Free slots move and are renormalized; the others are
// fixed directions and never change.
struct MboProblem {
  int dim = 2;
  std::vector<int> free_slots;
  std::vector<int> boundary_slots;  // free slots of boundary facets (the E_b term)
  // E_s(X); adds dE_s/dX to *grad when grad is non-null.
  std::function<double(const Eigen::VectorXd& X, Eigen::VectorXd* grad)> energy;
  // The least-squares structure of `energy` (required by MboSolver::GaussNewton).
  SmoothnessModel model;

};

struct MboResult {
  Eigen::VectorXd X;
  double initial_energy = 0;
  double final_energy = 0;
  std::vector<MboIteration> iterations;
  int rejected_steps = 0;
  std::string stop_reason;  // "converged", "zero energy", "iteration cap", "no descent", "fully constrained"
};

MboResult optimize_mbo(const Eigen::VectorXd& X0, const MboProblem& problem, const MboOptions& opt);

}  // namespace skewframe
