// MBO scheme of Desobry et al., Eq. 6, with a monotone step control (see mbo_2d.h).
#include "skewframe/field/mbo_2d.h"

#include <LBFGS.h>

#include <chrono>
#include <cmath>

#include "skewframe/core/errors.h"

namespace skewframe {

namespace {

// The diffusion objective over the free entries of X.
struct DiffusionObjective {
  const SmoothnessEnergy2D& energy;
  const std::vector<int>& bslots;
  const std::vector<int>& free_idx;  // indices into X
  Eigen::VectorXd X;                  // full state (fixed entries never change)
  Eigen::VectorXd x_prev;             // free entries at the start of the step
  double b, tau;
  Eigen::VectorXd gX;
  double best_f = INFINITY;
  Eigen::VectorXd best_x;

  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    for (std::size_t k = 0; k < free_idx.size(); ++k) X[free_idx[k]] = x[k];
    gX.setZero(X.size());
    double f = energy.evaluate(X, &gX) + b * [&] {
      Eigen::VectorXd gb = Eigen::VectorXd::Zero(X.size());
      const double e = unit_norm_energy(X, bslots, &gb);
      gX += b * gb;
      return e;
    }();
    const Eigen::VectorXd d = x - x_prev;
    f += tau * d.squaredNorm();
    g.resize(x.size());
    for (std::size_t k = 0; k < free_idx.size(); ++k) g[k] = gX[free_idx[k]];
    g += 2 * tau * d;
    if (std::isfinite(f) && f < best_f) { best_f = f; best_x = x; }
    return f;
  }
};

void renormalize(Eigen::VectorXd& X, const Constraints2D& C) {
  for (int t = 0; t < static_cast<int>(C.facets.size()); ++t) {
    for (int s = C.facets[t].count; s < 2; ++s) {
      auto x = X.segment<2>(4 * t + 2 * s);
      const double n = x.norm();
      if (n > 1e-300) x /= n; else x = Vec2(1, 0);
    }
  }
}

}  // namespace

MboResult2D optimize_mbo_2d(const FrameField2D& start, const SmoothnessEnergy2D& energy,
                            const std::vector<int>& bslots, const Constraints2D& C,
                            const MboOptions2D& opt) {
  if (!(opt.tau > 0)) throw UsageError("tau must be positive");
  const auto t0 = std::chrono::steady_clock::now();
  Eigen::VectorXd X = pack_field_2d(start);
  renormalize(X, C);
  std::vector<int> free_idx;
  for (int t = 0; t < static_cast<int>(C.facets.size()); ++t) {
    for (int s = C.facets[t].count; s < 2; ++s) {
      free_idx.push_back(4 * t + 2 * s);
      free_idx.push_back(4 * t + 2 * s + 1);
    }
  }
  MboResult2D R;
  double E = energy.evaluate(X, nullptr);
  if (!std::isfinite(E)) throw NumericalError("the initial field has a non-finite energy");
  R.initial_energy = E;
  const double E0 = E;
  double tau = opt.tau;
  int accepted_run = 0;
  DiffusionObjective obj{energy, bslots, free_idx, X, {}, opt.b, tau, {}, INFINITY, {}};
  LBFGSpp::LBFGSParam<double> param;
  param.epsilon = 1e-12;
  param.epsilon_rel = opt.inner_tolerance;
  param.max_iterations = opt.inner_max_iterations;
  param.past = 1;
  param.delta = 1e-12;
  LBFGSpp::LBFGSSolver<double> solver(param);
  std::vector<double> history{E};
  R.stop_reason = "iteration cap";
  if (free_idx.empty() || E <= 0) {
    R.stop_reason = free_idx.empty() ? "fully constrained" : "zero energy";
  } else {
    for (int it = 1; it <= opt.max_iterations; ++it) {
      Eigen::VectorXd x(free_idx.size());
      for (std::size_t k = 0; k < free_idx.size(); ++k) x[k] = X[free_idx[k]];
      Eigen::VectorXd Xnew;
      double Enew = E;
      int inner = 0;
      for (int attempt = 0; attempt < 30; ++attempt) {
        obj.X = X;
        obj.x_prev = x;
        obj.tau = tau;
        obj.best_f = INFINITY;
        Eigen::VectorXd y = x;
        double fy;
        try {
          inner = solver.minimize(obj, y, fy);
        } catch (const std::runtime_error&) {
          // Line search gave up near the minimum: keep the best point it evaluated.
        } catch (const std::logic_error&) {
        }
        if (obj.best_x.size() == 0) throw NumericalError("MBO diffusion step: the energy is not finite");
        Xnew = X;
        for (std::size_t k = 0; k < free_idx.size(); ++k) Xnew[free_idx[k]] = obj.best_x[k];
        renormalize(Xnew, C);
        Enew = energy.evaluate(Xnew, nullptr);
        if (!std::isfinite(Enew)) throw NumericalError("MBO iteration " + std::to_string(it) + ": the energy became non-finite");
        if (Enew <= E * (1 + 1e-12)) break;
        ++R.rejected_steps;
        tau *= 2;
        accepted_run = 0;
      }
      if (Enew > E * (1 + 1e-12)) { R.stop_reason = "no descent"; break; }
      X = Xnew;
      const double rel = E > 0 ? (E - Enew) / E : 0.0;
      E = Enew;
      history.push_back(E);
      R.iterations.push_back({it, E, tau, inner});
      if (opt.on_iteration) {
        opt.on_iteration(it, E, rel,
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      // Relax tau back toward its nominal value after a run of accepted steps.
      if (++accepted_run >= 5) { tau = std::max(opt.tau, 0.5 * tau); accepted_run = 0; }
      if (E <= opt.absolute_tolerance * E0) { R.stop_reason = "zero energy"; break; }
      const int n = static_cast<int>(history.size()) - 1;
      if (n >= opt.window) {
        const double mean_dec = (history[n - opt.window] - history[n]) / opt.window;
        if (mean_dec <= opt.tolerance * E + opt.absolute_tolerance * E0) { R.stop_reason = "converged"; break; }
      }
    }
  }
  R.field = unpack_field_2d(X);
  R.final_energy = E;
  return R;
}

}  // namespace skewframe
