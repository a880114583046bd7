// The descend phase of the field optimizer: a Riemannian L-BFGS on the manifold of
// unit directions (MATH.md sec. 8: "a manifold descent with a real line search and a
// projected-gradient stop"), 2D and 3D alike.
//
// The unknowns are the free direction slots of an MboProblem (2D: the double-angle
// vectors ub, vb, each on the unit circle, so the manifold is a torus and this is an
// L-BFGS on the direction angles; 3D: each direction on the unit sphere S^2, so the
// manifold is a product of spheres and a frame moves by rotation and skew of its three
// directions). It minimizes the true smoothness energy E_s (Desobry et al. Eq. 2) at
// unit vectors; the relaxed terms of the MBO diffusion (E_b, the proximal term) play
// no part here. Per iteration:
//   - g = P_x grad E_s(x), the Riemannian gradient (each slot's Euclidean gradient
//     minus its component along the slot's direction);
//   - p = -H g by the L-BFGS two-loop recursion over the last `memory` pairs (s, y),
//     the result projected onto the tangent space at x (vector transport by
//     projection, as in Huang, Gallivan and Absil 2015, "A Broyden class of
//     quasi-Newton methods for Riemannian optimization");
//   - x <- R_x(a p), the retraction normalizing every slot, with a backtracking line
//     search (Armijo, quadratic interpolation) on E_s itself;
//   - s = P_x'(a p), y = g' - P_x'(g), kept when s.y > 0.
// Frames stay valid: a trial step that would make a facet's frame degenerate
// (MboProblem::degenerate) is not taken; it is halved (up to 6 times) while it still
// makes one degenerate, and a facet still made degenerate then is held where it is from
// then on (its directions leave the unknowns, an active set) and the L-BFGS memory
// restarts.
// The stationarity test then holds on the other facets; `held_facets` counts them.
// A frame already degenerate when the descent starts (left so by the MBO steps, e.g.
// from a random start) is first repaired (MboProblem::repair: in 2D its free line
// made orthogonal, in 3D its free directions turned the least that makes the frame
// valid, frame_repair_3d.h), `repaired_facets`.
// Written by hand: the L-BFGS libraries Debian ships (LBFGSpp) are Euclidean, without
// retraction and transport, and give no per-iteration record.
//
// Stop rules, each beside its parameter in DescendOptions; `stop_reason` says which held:
//   "converged"       |g| <= gradient_tolerance * max(g_ref, |g_0|)  (the stationarity check)
//   "zero energy"     E <= E_zero (the caller's threshold)
//   "stalled"         the relative decrease over `window` iterations fell below
//                     energy_tolerance (with |g| still above its bound: a plateau)
//   "line search failed"  no step along p lowered E_s (round-off at a minimum)
//   "iteration cap"   max_iterations reached.
//
// Deterministic for any thread count: the energy and gradient sums use fixed chunks
// (gauss_newton.h), every other sum here is serial.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <string>

#include "skewframe/field/descend_options.h"
#include "skewframe/field/mbo.h"

namespace skewframe {

struct DescendResult {
  Eigen::VectorXd X;
  double initial_energy = 0, final_energy = 0;
  double initial_gradient_norm = 0, gradient_norm = 0;  // projected (Riemannian) gradient
  int iterations = 0;
  int evaluations = 0;  // energy evaluations (with or without gradient)
  int factorizations = 0;  // sparse factorizations (Gauss-Newton descent)
  int cg_iterations = 0;   // preconditioned CG iterations (Gauss-Newton descent)
  int held_facets = 0;  // facets held at the edge of degeneracy (see above)
  int repaired_facets = 0;
  std::vector<double> energies;  // after each iteration
  std::vector<double> seconds;   // after each iteration, since the start of the phase
  std::vector<double> gradient_norms;  // after each iteration
  std::string stop_reason;
};

// Minimizes E_s over the free slots of P (P.energy, or P.model when it has one: the
// parallel kernel) from X0 (free slots renormalized first); stops as "zero energy" at
// E <= E_zero, and as "converged" at |g| <= gradient_tolerance * max(g_ref, |g_0|)
// (the caller passes the gradient norm at the start of the whole optimization).
DescendResult descend(const Eigen::VectorXd& X0, const MboProblem& P, const DescendOptions& opt,
                      double E_zero, double g_ref = 0);

// The same problem and stop rules by Levenberg-Marquardt steps on the tangent spaces
// (descend_newton.cpp); needs P.model. descend() calls it for DescendMethod::GaussNewton.
DescendResult descend_gauss_newton(const Eigen::VectorXd& X0, const MboProblem& P, const DescendOptions& opt,
                                   double E_zero, double g_ref = 0);

// The Riemannian gradient norm of E_s at X over the free slots of P (X unit on them).
double projected_gradient_norm(const Eigen::VectorXd& X, const MboProblem& P);

}  // namespace skewframe
