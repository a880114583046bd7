// Options of the Riemannian L-BFGS descent (field/descend.h), each stop rule beside
// its parameter.
#pragma once
#include <functional>

namespace skewframe {

// How the descent steps: a Riemannian L-BFGS (descend.cpp) or a Levenberg-Marquardt
// Gauss-Newton method on the tangent spaces with a sparse factorization per step
// (descend_newton.cpp).
// GaussNewton is the default (2D); default_mbo_options_3d() picks Lbfgs, whose steps
// cost no factorization of the 3D system (docs/design-2d.md, docs/design-3d.md).
enum class DescendMethod { Lbfgs, GaussNewton };
inline const char* descent_name(DescendMethod m) { return m == DescendMethod::Lbfgs ? "lbfgs" : "gauss-newton"; }

struct DescendOptions {
  DescendMethod method = DescendMethod::GaussNewton;
  int max_iterations = 3000;          // "iteration cap"
  int memory = 10;                    // (s, y) pairs kept by the L-BFGS
  // "converged": |g| <= this * |g_ref| (projected gradients; g_ref: at the start of the
  // optimization). At 1e-4 the energy is within about 1e-6 of its limit on the plate.
  double gradient_tolerance = 1e-4;
  // The same test for the Newton steps (GaussNewton with exact_hessian). They converge
  // quadratically, so the tighter test costs one or two steps; at 1e-4 they stopped
  // 2e-4 above the limit on the 36k plate (a flat valley: a singularity's position).
  double newton_gradient_tolerance = 1e-6;
  double energy_tolerance = 1e-10;    // "stalled": E_{k-window} - E_k <= this * window * E_k
  int window = 20;
  // GaussNewton: add the residuals' second-order term to the Gauss-Newton matrix (a
  // Riemannian Newton step in a trust region; descend_newton.cpp). E_s keeps a
  // non-zero residual at its minima, where Gauss-Newton alone converges only linearly.
  bool exact_hessian = true;
  // Per iteration: index (1-based, within the phase), E_s, |g|, seconds since the phase began.
  std::function<void(int, double, double, double)> on_iteration;
  // Polled after every iteration: true stops with stop_reason "interrupted".
  std::function<bool()> should_stop;
};

}  // namespace skewframe
