// The field optimizer, 2D or 3D: the MBO scheme of Desobry et al. (Eq. 6; MATH.md sec.
// 4) and the solvers built on it. An MBO iteration is
//   1. diffusion: x_{n+1} = argmin_x E_s(x) + b E_b(x) + tau |x - x_n|^2 over the free
//      directions (fixed ones held exactly);
//   2. renormalization of every free direction to unit length.
// Solvers (MboSolver):
//  - Manifold (the default): explore, then descend to a stationary point.
//      explore: plain MBO iterations at the nominal tau, each diffusion step taken by
//        Gauss-Newton with matrix-free preconditioned CG (field/gauss_newton.h). Its
//        steps may raise E_s for a while: that is how it jumps across barriers, e.g.
//        when singularity pairs annihilate (MATH.md sec. 7), and where it places the
//        singularities (sec. 8). It ends when the mean change over `window`
//        iterations stops decreasing E_s, or at `explore_iterations`; the best iterate
//        is kept.
//      settle: monotone MBO steps as in the two-phase descend below, with momentum, to
//        `settle_tolerance`.
//      descend: a Riemannian L-BFGS on the unit directions with a line search on the
//        true E_s, stopped by the projected-gradient test (field/descend.h).
//  - GaussNewton, Lbfgs (the former two-phase solvers, kept for comparison): the same
//    explore phase (diffusion by Gauss-Newton or truncated L-BFGS), then a descend
//    phase of MBO steps in which a step that raises E_s is undone and retried with tau
//    doubled, tau halved back after 5 accepted steps until a halving is undone by the
//    next step, stopped by the window rule below.
//  - Paper: the paper's scheme as printed, the reference for speed and quality: plain
//    MBO iterations at the nominal tau with L-BFGS (LBFGSpp) to convergence in every
//    diffusion step, until one step lowers E_s by less than `tolerance` relative (or
//    raises it); the last iterate is returned.
// Window rule (explore phase, two-phase descend): the mean decrease over the last
// `window` iterations falls below `tolerance * E + E_zero`. Every solver also stops at
// E <= E_zero = absolute_tolerance * (the total pair weight) ("zero energy": a mean
// squared coefficient difference of absolute_tolerance per pair) and at the
// iteration cap, which counts explore and descend iterations together.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "skewframe/field/descend_options.h"
#include "skewframe/field/gauss_newton.h"
#include "skewframe/field/smoothness_model.h"

namespace skewframe {

enum class MboSolver {
  Manifold,     // explore with Gauss-Newton MBO steps, then Riemannian L-BFGS (default)
  GaussNewton,  // two phases, Gauss-Newton + CG diffusion steps (the former default)
  Lbfgs,        // two phases, L-BFGS diffusion steps truncated at inner_max_iterations
  Paper,        // the paper's scheme: plain MBO, L-BFGS to convergence every step
};
const char* solver_name(MboSolver s);

struct MboOptions {
  double tau = 0.5;                 // proximal weight (paper: 1/2)
  double b = 10;                    // unit-norm weight on boundary facets (paper: 10)
  int max_iterations = 1000;        // MBO iteration cap
  double tolerance = 1e-5;          // relative mean decrease per iteration to stop at
  double absolute_tolerance = 1e-12;  // per unit of pair weight (see above)
  int window = 10;                  // iterations the mean decrease is taken over
  int explore_iterations = 200;     // cap of the explore phase (0: descend only)
  MboSolver solver = MboSolver::Manifold;
  int threads = 0;                  // OpenMP threads of the computation (0: every core)
  DescendOptions descend;           // the Riemannian L-BFGS of MboSolver::Manifold
  // Manifold: the window tolerance of its MBO descend steps, after which the Riemannian
  // L-BFGS (when `polish`) takes over. 3e-4 was chosen by measurement (docs/design-2d.md).
  double settle_tolerance = 3e-4;
  // Manifold: each settle step starts from the last accepted one extrapolated, X +
  // momentum (X - X_prev) renormalized (the heavy ball of Polyak 1964 on the MBO map);
  // when that step raises E it counts as rejected and the step is taken from X. The
  // slow modes (a singularity drifting) move further per step; measured in
  // docs/design-2d.md (10-40% fewer steps where the settle phase is long, no energy
  // higher). 0: off.
  double momentum = 0.5;
  GaussNewtonOptions gauss_newton;  // Gauss-Newton steps, CG iterations and tolerance
  // The monotone steps (Manifold's settle, the two-phase descend) start each diffusion
  // solve's CG from the last accepted step (GaussNewtonOptions::warm_start); the explore
  // phase always starts from 0. On in 3D (default_mbo_options_3d), off here (2D):
  // measured in docs/design-3d.md ("A warm start in the monotone steps"), 3D runs take
  // 25 to 40% less time on the larger CAD models (s17o_sphere 66 -> 41 s) at the same
  // or lower E_s on every 3D bench mesh; 2D runs gain about 10% but the 36k bent plate
  // ends 0.85% higher. Warm explore steps were faster still but took other paths (n13o
  // 456 -> 522, the 36k plate 513.7 -> 519.9).
  bool warm_start = false;
  int inner_max_iterations = 50;    // L-BFGS iterations per diffusion step (Lbfgs)
  double inner_tolerance = 1e-8;    // L-BFGS relative gradient tolerance (Lbfgs, Paper)
  std::function<void(int iter, double energy, double rel_change, double seconds)> on_iteration;
  // Called when a phase begins: "explore", "settle" (the monotone MBO steps of Manifold),
  // "descend" (two-phase solvers' monotone steps, Manifold's Riemannian L-BFGS), "mbo" (Paper).
  std::function<void(const char* stage)> on_stage;
  // Called by a pipeline that chains optimizer runs (the 3D continuation,
  // field/pipeline_3d.cpp) before each run, with its name: "continuation 1/2",
  // "continuation 2/2" (the final stage from the continuation's field), "final stage
  // from the initial field". optimize_mbo itself never calls it.
  std::function<void(const char* run)> on_run;
  // Polled after every iteration: true ends the optimization with the best field so far
  // and stop_reason "interrupted".
  std::function<bool()> should_stop;
  // Called after each MBO iteration listed in `checkpoint_iterations` (none: never), with
  // the field the run would return if it ended there; true ends it there with
  // stop_reason "abandoned" (the 3D continuation stage, field/pipeline_3d.cpp).
  std::vector<int> checkpoint_iterations;
  std::function<bool(const Eigen::VectorXd& X)> abandon;
  // Two-phase solvers: end with the Riemannian L-BFGS of `descend` from the MBO result
  // (it repairs degenerate frames, MboProblem::degenerate, first and never makes one,
  // descend.h), to its projected-gradient test or for at most repair_iterations
  // iterations; its iterations are descend iterations and its stop reason the run's,
  // when it is kept (MboResult::repair; mbo.cpp says when).
  bool final_descent = false;
  int repair_iterations = 300;
  double repair_energy_slack = 0.05;
  // Each MBO step's renormalization also repairs every frame the step left degenerate
  // (MboProblem::repair, the least turn of its free directions in 3D): the steps then
  // stay on valid frames. Off by default: the MBO path often passes through degenerate
  // frames on its way to a valid minimum, and holding it to valid ones ends higher
  // (docs/design-3d.md, "Frames that flatten"); the 3D pipeline runs a stage with it
  // where the default leaves degenerate frames (field/pipeline_3d.cpp).
  bool valid_frames = false;
};

struct MboIteration {
  int iteration;
  double energy;    // E_s at unit vectors after the step
  double tau;       // tau used for the accepted step
  int inner_iterations;  // L-BFGS iterations, or CG iterations (Gauss-Newton)
  bool descend;     // false in the explore phase, true in the monotone descend phase
  double seconds = 0;  // since the start of this optimization
  double gradient_norm = -1;  // the projected gradient norm (Riemannian descent; -1: not computed)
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
  // Whether the frame of one facet (its dim * dim values, dim directions of dim
  // components) is degenerate (MATH.md sec. 6: a pair under 10 deg, in 3D also flat).
  // The Riemannian descent never makes a frame degenerate (descend.h).
  std::function<bool(const double* frame)> degenerate;
  // Makes a degenerate frame valid again by changing its free directions only (the
  // fixed ones come first in a facet, as the constraints store them): 2D vb = -ub (the
  // orthogonal line), 3D the least turn of the free directions (frame_repair_3d.h).
  // `fixed`: how many of its directions are fixed.
  std::function<void(double* frame, int fixed)> repair;
  // The facets in the order the Gauss-Newton descent numbers its unknowns for CHOLMOD
  // (empty: facet order). CHOLMOD's minimum-degree ordering fills more from some
  // numberings than from others: the 2D pipeline, which optimizes in breadth-first facet
  // order (mesh/facet_order.h), passes the input's order (the 100k plate's peak RSS 366 ->
  // 344 MB, the same result).
  std::vector<int> factor_order;
};

struct MboResult {
  Eigen::VectorXd X;
  double initial_energy = 0;
  double final_energy = 0;
  // Every iteration that ran and was kept: explore (MBO) steps, then descend steps
  // (MBO steps of the two-phase solvers, Riemannian L-BFGS iterations of Manifold).
  std::vector<MboIteration> iterations;
  int rejected_steps = 0;   // descend MBO steps undone (two-phase solvers)
  int evaluations = 0;      // energy evaluations of the Riemannian descent
  int factorizations = 0;   // sparse factorizations of the Gauss-Newton descent
  int cg_iterations = 0;    // preconditioned CG iterations of the Gauss-Newton descent
  // The final descent of a two-phase run (MboOptions::final_descent), which repairs
  // the degenerate frames first: "none" (not run), "kept", "rejected" (it left a
  // degenerate frame where there was none, or where it repaired some it did not lower
  // their count or raised E by more than repair_energy_slack: the MBO result was kept
  // and the descent's iterations count as rejected steps).
  std::string repair = "none";
  int held_facets = 0;      // facets the descent held at the edge of degeneracy
  int repaired_facets = 0;  // degenerate frames the descent found and repaired (MboProblem::repair)
  // The Riemannian gradient norm of E_s (over the free directions, at unit vectors) at
  // the start and at the returned field: the stationarity measure.
  double initial_gradient_norm = 0, gradient_norm = 0;
  // "converged" (the projected-gradient test held), "zero energy", "stalled" (relative
  // decrease below the tolerance: not a stationarity check), "iteration cap",
  // "no descent", "line search failed", "fully constrained", "abandoned" (see
  // MboOptions::abandon), "repair cap" (the final descent ran its repair_iterations: no
  // degenerate frame left, not yet stationary).
  std::string stop_reason;
  int iterations_run() const { return static_cast<int>(iterations.size()) + rejected_steps; }
};

MboResult optimize_mbo(const Eigen::VectorXd& X0, const MboProblem& problem, const MboOptions& opt);

}  // namespace skewframe
