// The MBO scheme of Desobry et al., Eq. 6, in two phases (explore, then a monotone
// descend; see mbo.h), for any dimension: Gauss-Newton (field/gauss_newton.h) or L-BFGS
// (LBFGSpp) diffusion steps over the free directions, then renormalization; and the
// paper's plain scheme with L-BFGS to convergence as the reference.
#include "skewframe/field/mbo.h"

#include <LBFGS.h>
#include <algorithm>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <cmath>
#include <tuple>
#include <utility>

#include "skewframe/core/errors.h"
#include "skewframe/field/descend.h"
#include "skewframe/field/descend_detail.h"
#include "skewframe/field/energy_2d.h"

namespace skewframe {

namespace {

// The diffusion objective over the free entries of X.
struct DiffusionObjective {
  const MboProblem& problem;
  const std::vector<int>& free_idx;  // indices into X
  Eigen::VectorXd X;                  // full state (fixed entries never change)
  Eigen::VectorXd x_prev;             // free entries at the start of the step
  double b, tau;
  Eigen::VectorXd gX;
  double best_f = INFINITY;
  Eigen::VectorXd best_x;
  int nonfinite = 0;     // evaluations with a NaN or infinite objective
  int finite_moves = 0;  // finite evaluations away from the start of the step

  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    for (std::size_t k = 0; k < free_idx.size(); ++k) X[free_idx[k]] = x[k];
    gX.setZero(X.size());
    double f = problem.energy(X, &gX) + unit_norm_energy(X, problem.boundary_slots, &gX, b, problem.dim);
    const Eigen::VectorXd d = x - x_prev;
    f += tau * d.squaredNorm();
    g.resize(x.size());
    for (std::size_t k = 0; k < free_idx.size(); ++k) g[k] = gX[free_idx[k]];
    g += 2 * tau * d;
    if (!std::isfinite(f) || !g.allFinite()) ++nonfinite;
    else if (d.squaredNorm() > 0) ++finite_moves;
    if (std::isfinite(f) && f < best_f) { best_f = f; best_x = x; }
    return f;
  }
};

void renormalize(Eigen::VectorXd& X, const MboProblem& P) {
  for (int s : P.free_slots) {
    auto x = X.segment(P.dim * s, P.dim);
    const double n = x.norm();
    if (n > 1e-300) { x /= n; } else { x.setZero(); x[0] = 1; }
  }
}

}  // namespace

const char* solver_name(MboSolver s) {
  switch (s) {
    case MboSolver::Manifold: return "manifold";
    case MboSolver::GaussNewton: return "gauss-newton";
    case MboSolver::Lbfgs: return "lbfgs";
    case MboSolver::Paper: return "paper";
  }
  return "?";
}

MboResult optimize_mbo(const Eigen::VectorXd& X0, const MboProblem& P, const MboOptions& opt) {
  if (!(opt.tau > 0)) throw UsageError("tau must be positive");
  const auto t0 = std::chrono::steady_clock::now();
  Eigen::VectorXd X = X0;
  renormalize(X, P);
  std::vector<int> free_idx;
  for (int s : P.free_slots) {
    for (int c = 0; c < P.dim; ++c) free_idx.push_back(P.dim * s + c);
  }
  MboResult R;
  double E = P.energy(X, nullptr);
  if (!std::isfinite(E)) throw NumericalError("the initial field has a non-finite energy");
  R.initial_energy = E;
  const double E0 = E;
  // "Zero energy" is judged on a scale that does not depend on the start (which may be
  // exact already): the total pair weight, i.e. a mean squared coefficient difference
  // per pair of absolute_tolerance.
  double scale = 0;
  for (const auto& p : P.model.pairs) scale += p.w;
  const double E_zero = opt.absolute_tolerance * (scale > 0 ? scale : E0);
  DiffusionObjective obj{P, free_idx, X, {}, opt.b, opt.tau, {}, INFINITY, {}};
  LBFGSpp::LBFGSParam<double> param;
  param.epsilon = 1e-12;
  param.epsilon_rel = opt.inner_tolerance;
  const bool paper = opt.solver == MboSolver::Paper;
  const bool manifold = opt.solver == MboSolver::Manifold;
  // Gauss-Newton needs the least-squares structure of the energy; a problem without it
  // is solved by L-BFGS.
  const bool gn = (opt.solver == MboSolver::GaussNewton || manifold) && P.model.coeffs > 0;
  // The paper solves every diffusion step to convergence.
  param.max_iterations = paper ? 100000 : opt.inner_max_iterations;
  param.past = 1;
  param.delta = 1e-12;
  LBFGSpp::LBFGSSolver<double> solver(param);
  std::unique_ptr<GaussNewtonDiffusion> newton;
  if (gn) {
    newton = std::make_unique<GaussNewtonDiffusion>(P.model, static_cast<int>(X.size() / (P.model.vars)), P.dim,
                                                    P.free_slots, P.boundary_slots, opt.b);
  }

  // MboOptions::valid_frames: the renormalization also repairs the frames the step made
  // degenerate, as the descent repairs those it starts from (descend_detail.h).
  Eigen::VectorXd free_mask;
  std::vector<char> still_degenerate;
  if (opt.valid_frames && P.degenerate && P.repair) {
    free_mask.setZero(X.size());
    for (int i : free_idx) free_mask[i] = 1;
    still_degenerate.assign(X.size() / (P.dim * P.dim), 0);
  }
  auto make_valid = [&](Eigen::VectorXd& Y) {
    if (free_mask.size() > 0) descend_detail::repair_degenerate(Y, P, free_mask, still_degenerate);
  };
  // One MBO iteration from X at the given tau: diffusion (Eq. 6) then renormalization.
  int inner = 0;
  bool monotone_phase = false;  // MboOptions::warm_start
  auto mbo_step = [&](const Eigen::VectorXd& Xc, double tau, int it) {
    if (gn) {
      Eigen::VectorXd Xn = Xc;
      GaussNewtonOptions go = opt.gauss_newton;
      go.warm_start = go.warm_start || (opt.warm_start && monotone_phase);
      inner = newton->solve(Xn, tau, go);
      renormalize(Xn, P);
      make_valid(Xn);
      const double En = P.energy(Xn, nullptr);
      if (!std::isfinite(En)) throw NumericalError("MBO iteration " + std::to_string(it) + ": the energy became non-finite");
      return std::pair{Xn, En};
    }
    Eigen::VectorXd x(free_idx.size());
    for (std::size_t k = 0; k < free_idx.size(); ++k) x[k] = Xc[free_idx[k]];
    obj.X = Xc;
    obj.x_prev = x;
    obj.tau = tau;
    obj.best_f = INFINITY;
    obj.best_x.resize(0);
    obj.nonfinite = obj.finite_moves = 0;
    Eigen::VectorXd y = x;
    double fy;
    try {
      inner = solver.minimize(obj, y, fy);
    } catch (const std::runtime_error&) {
      // The line search gave up near the minimum: keep the best point it evaluated.
    } catch (const std::logic_error&) {
    }
    if (obj.best_x.size() == 0 || (obj.nonfinite > 0 && obj.finite_moves == 0)) {
      throw NumericalError("MBO iteration " + std::to_string(it) + ": the diffusion energy is not finite");
    }
    Eigen::VectorXd Xn = Xc;
    for (std::size_t k = 0; k < free_idx.size(); ++k) Xn[free_idx[k]] = obj.best_x[k];
    renormalize(Xn, P);
    make_valid(Xn);
    const double En = P.energy(Xn, nullptr);
    if (!std::isfinite(En)) throw NumericalError("MBO iteration " + std::to_string(it) + ": the energy became non-finite");
    return std::pair{Xn, En};
  };
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto report = [&](int it, double e, double prev) {
    if (opt.on_iteration) opt.on_iteration(it, e, prev > 0 ? (prev - e) / prev : 0.0, elapsed());
  };
  auto stop_requested = [&] { return opt.should_stop && opt.should_stop(); };
  auto stage = [&](const char* name) { if (opt.on_stage) opt.on_stage(name); };
  // The checkpoints (MboOptions::abandon): after the iterations checkpoint_iterations
  // lists, with the field the run would return there.
  auto checkpoint = [&](int iteration, const Eigen::VectorXd& Xr) {
    const auto& cps = opt.checkpoint_iterations;
    if (std::find(cps.begin(), cps.end(), iteration) == cps.end() || !opt.abandon || !opt.abandon(Xr)) return false;
    R.stop_reason = "abandoned";
    return true;
  };
  // Mean decrease over the last `window` entries of h is below the tolerance.
  auto stalled = [&](const std::vector<double>& h, double tolerance) {
    const int n = static_cast<int>(h.size()) - 1;
    if (n < opt.window) return false;
    const double mean_dec = (h[n - opt.window] - h[n]) / opt.window;
    return mean_dec <= tolerance * h[n] + E_zero;
  };

  R.stop_reason = "iteration cap";
  int it = 0;
  if (free_idx.empty() || E <= E_zero) {
    R.stop_reason = free_idx.empty() ? "fully constrained" : "zero energy";
    it = opt.max_iterations;  // nothing to do
  }
  R.initial_gradient_norm = R.gradient_norm = free_idx.empty() ? 0.0 : projected_gradient_norm(X, P);
  auto finish = [&](Eigen::VectorXd Xf, double Ef) {
    R.X = std::move(Xf);
    R.final_energy = Ef;
    R.gradient_norm = free_idx.empty() ? 0.0 : projected_gradient_norm(R.X, P);
    return R;
  };
  if (paper) {
    // The paper's scheme as printed (Eq. 6): plain MBO steps at the nominal tau, each
    // diffusion solved by L-BFGS to convergence, until the energy at unit vectors stops
    // decreasing by more than the relative tolerance from one step to the next (or the
    // cap); the last iterate is returned.
    stage("mbo");
    while (it < opt.max_iterations) {
      if (stop_requested()) { R.stop_reason = "interrupted"; break; }
      ++it;
      auto [Xn, En] = mbo_step(X, opt.tau, it);
      report(it, En, E);
      const double prev = E;
      X = std::move(Xn);
      E = En;
      R.iterations.push_back({it, E, opt.tau, inner, false, elapsed()});
      if (E <= E_zero) { R.stop_reason = "zero energy"; break; }
      if (prev - E <= opt.tolerance * prev) { R.stop_reason = "stalled"; break; }
    }
    return finish(X, E);
  }
  // Phase 1, explore: the plain scheme at the nominal tau. Its steps may raise the
  // energy for a while (they jump across barriers, e.g. to annihilate singularity
  // pairs); the best iterate is kept. It ends when the mean change over `window`
  // iterations stops decreasing E_s.
  Eigen::VectorXd Xbest = X;
  double Ebest = E;
  std::vector<double> hist{E};
  if (opt.explore_iterations > 0 && it < opt.max_iterations) stage("explore");
  for (int k = 0; k < opt.explore_iterations && it < opt.max_iterations; ++k) {
    if (stop_requested()) { R.stop_reason = "interrupted"; break; }
    ++it;
    auto [Xn, En] = mbo_step(X, opt.tau, it);
    report(it, En, E);
    X = std::move(Xn);
    E = En;
    R.iterations.push_back({it, E, opt.tau, inner, false, elapsed()});
    hist.push_back(E);
    if (E < Ebest) { Ebest = E; Xbest = X; }
    if (E <= E_zero) { R.stop_reason = "zero energy"; break; }
    if (checkpoint(it, Xbest)) break;
    if (stalled(hist, opt.tolerance)) break;
  }
  X = Xbest;
  E = Ebest;
  if (R.stop_reason == "zero energy" || R.stop_reason == "interrupted" || R.stop_reason == "abandoned" ||
      it >= opt.max_iterations)
    return finish(X, E);
  // Phase 2, descend (two-phase MBO solvers): steps that raise the energy are undone
  // and retried with tau doubled; after a run of accepted steps tau is halved back
  // toward the nominal value. Its stop rule is the window rule ("stalled").
  hist.assign(1, E);
  double tau = opt.tau;
  int accepted_run = 0;
  // Once a halving is undone by the very next step (rejected, tau doubled straight
  // back), tau is not halved again in this phase. Without this the phase paid one or two
  // rejected steps every 5 accepted ones where its step needs the larger tau: 14% fewer
  // steps run on the 36k plate, the same minima (docs/design-2d.md); in 3D up to 11%
  // fewer, the same field on 14 of 16 models (docs/design-3d.md).
  bool just_halved = false, halving_done = false;
  Eigen::VectorXd X_prev;  // the field before the last accepted step (MboOptions::momentum)
  if (it < opt.max_iterations) stage(manifold ? "settle" : "descend");
  monotone_phase = true;
  while (it < opt.max_iterations) {
    if (stop_requested()) { R.stop_reason = "interrupted"; break; }
    ++it;
    Eigen::VectorXd Xn;
    double En = E;
    bool accepted = false;
    if (manifold && opt.momentum > 0 && X_prev.size() == X.size()) {
      Eigen::VectorXd Xm = X + opt.momentum * (X - X_prev);
      renormalize(Xm, P);
      std::tie(Xn, En) = mbo_step(Xm, tau, it);
      accepted = En <= E * (1 + 1e-12);
      if (!accepted) ++R.rejected_steps;
    }
    for (int attempt = 0; attempt < 30 && !accepted; ++attempt) {
      std::tie(Xn, En) = mbo_step(X, tau, it);
      accepted = En <= E * (1 + 1e-12);
      if (!accepted) {
        ++R.rejected_steps;
        tau *= 2;
        accepted_run = 0;
        halving_done = halving_done || just_halved;
        just_halved = false;
      }
    }
    if (!accepted) { R.stop_reason = "no descent"; break; }
    report(it, En, E);
    X_prev = std::move(X);
    X = std::move(Xn);
    E = En;
    R.iterations.push_back({it, E, tau, inner, true, elapsed()});
    hist.push_back(E);
    just_halved = false;
    if (++accepted_run >= 5 && !halving_done) {
      just_halved = tau > opt.tau;
      tau = std::max(opt.tau, 0.5 * tau);
      accepted_run = 0;
    }
    if (E <= E_zero) { R.stop_reason = "zero energy"; break; }
    if (checkpoint(it, X)) break;
    if (stalled(hist, manifold ? opt.settle_tolerance : opt.tolerance)) { R.stop_reason = "stalled"; break; }
  }
  // Two-phase solvers with final_descent: the MBO result is only where the window rule
  // stopped (a relative decrease, no stationarity check), so the run ends with the
  // Riemannian L-BFGS of the manifold solver from it, to the projected-gradient test,
  // for at most repair_iterations iterations. MBO steps also renormalize each direction
  // on its own, so a free direction can end within a few degrees of another; the
  // descent repairs those frames first and holds every frame it would make degenerate
  // (descend.h). The descended field is kept when it has no degenerate frame (it is a
  // descent: its E is lower) or, where it repaired some, when it has fewer and an
  // energy at most repair_energy_slack above the MBO result's: where the model asks for
  // frames that narrow, even the least repair may cost too much (MboResult::repair).
  auto count_degenerate = [&](const Eigen::VectorXd& Y) {
    const int facet_size = P.dim * P.dim, nfacets = static_cast<int>(Y.size()) / facet_size;
    int n = 0;
    for (int f = 0; f < nfacets; ++f) n += P.degenerate(Y.data() + f * facet_size);
    return n;
  };
  const bool may_go_on = R.stop_reason != "zero energy" && R.stop_reason != "interrupted" &&
                         R.stop_reason != "abandoned" && it < opt.max_iterations;
  const bool final_descent = may_go_on && !manifold && opt.final_descent && P.degenerate;
  const int degenerate_before = final_descent ? count_degenerate(X) : 0;
  if (may_go_on && (manifold || final_descent)) {
    // Phase 2: the Riemannian L-BFGS on the true E_s (descend.h), to a stationary point.
    DescendOptions d = opt.descend;
    d.max_iterations = std::min(d.max_iterations, opt.max_iterations - it);
    if (final_descent) d.max_iterations = std::min(d.max_iterations, opt.repair_iterations);
    d.should_stop = opt.should_stop;
    stage("descend");
    const double t_explore = elapsed();
    const int it0 = it;
    double prev = E;
    if (opt.on_iteration) {
      d.on_iteration = [&](int k, double e, double, double) {
        opt.on_iteration(it0 + k, e, prev > 0 ? (prev - e) / prev : 0.0, elapsed());
        prev = e;
      };
    }
    // The MBO steps are over: their Gauss-Newton buffers (Jacobians, CG vectors: about
    // 0.8 KB per triangle) are freed before the descent allocates its own.
    newton.reset();
    DescendResult D = descend(X, P, d, E_zero, R.initial_gradient_norm);
    const int degenerate_after = final_descent ? count_degenerate(D.X) : 0;
    const bool better = degenerate_before > 0
                            ? degenerate_after < degenerate_before && D.final_energy <= (1 + opt.repair_energy_slack) * E
                            : degenerate_after == 0 && D.final_energy <= E;
    if (final_descent && !better) {
      // Not kept: the MBO result stands; the descent's iterations ran and count as
      // rejected steps.
      R.repair = "rejected";
      R.rejected_steps += D.iterations;
      return finish(X, E);
    }
    if (final_descent) R.repair = "kept";
    for (int k = 0; k < D.iterations; ++k)
      R.iterations.push_back({it0 + k + 1, D.energies[k], 0.0, 0, true, t_explore + D.seconds[k], D.gradient_norms[k]});
    R.evaluations = D.evaluations;
    R.factorizations = D.factorizations;
    R.cg_iterations = D.cg_iterations;
    R.held_facets = D.held_facets;
    R.repaired_facets = D.repaired_facets;
    R.stop_reason = D.stop_reason;
    // The final descent's own cap, not the run's: frames valid, not yet stationary.
    if (final_descent && D.stop_reason == "iteration cap" && it0 + D.iterations < opt.max_iterations) R.stop_reason = "repair cap";
    R.X = std::move(D.X);
    R.final_energy = D.final_energy;
    R.gradient_norm = D.gradient_norm;  // over the facets not held (the stationarity measure)
    return R;
  }
  return finish(X, E);
}

}  // namespace skewframe
