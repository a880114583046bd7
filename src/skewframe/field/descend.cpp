// Riemannian L-BFGS on the unit directions of a frame field (see descend.h).
#include "skewframe/field/descend.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <memory>

#include "skewframe/core/errors.h"

namespace skewframe {

namespace {

// E_s and its Euclidean gradient (fixed entries zero) through the parallel kernel when
// the problem has a least-squares model, else through P.energy.
struct Smoothness {
  const MboProblem& P;
  std::vector<int> free_idx;
  std::unique_ptr<GaussNewtonDiffusion> kernel;
  int evaluations = 0;

  explicit Smoothness(const MboProblem& p) : P(p) {
    for (int s : P.free_slots)
      for (int c = 0; c < P.dim; ++c) free_idx.push_back(P.dim * s + c);
  }
  void bind(Eigen::Index n) {
    if (P.model.coeffs > 0 && !kernel) {
      kernel = std::make_unique<GaussNewtonDiffusion>(P.model, static_cast<int>(n / P.model.vars), P.dim,
                                                      P.free_slots, std::vector<int>{}, 0.0);
    }
  }
  double operator()(const Eigen::VectorXd& X, Eigen::VectorXd* grad) {
    ++evaluations;
    bind(X.size());
    if (kernel) return kernel->smoothness(X, grad);
    if (!grad) return P.energy(X, nullptr);
    Eigen::VectorXd full = Eigen::VectorXd::Zero(X.size());
    const double E = P.energy(X, &full);
    grad->setZero(X.size());
    for (int k : free_idx) (*grad)[k] = full[k];
    return E;
  }
};

// v minus, per free slot, its component along the slot's direction in X (X unit there).
void project_tangent(const Eigen::VectorXd& X, const MboProblem& P, Eigen::VectorXd& v) {
  for (int s : P.free_slots) {
    const auto x = X.segment(P.dim * s, P.dim);
    auto w = v.segment(P.dim * s, P.dim);
    w -= x.dot(w) * x;
  }
}

void retract(Eigen::VectorXd& X, const MboProblem& P) {
  for (int s : P.free_slots) {
    auto x = X.segment(P.dim * s, P.dim);
    const double n = x.norm();
    if (n > 1e-300) x /= n;
  }
}

}  // namespace

double projected_gradient_norm(const Eigen::VectorXd& X, const MboProblem& P) {
  Smoothness S(P);
  Eigen::VectorXd g;
  S(X, &g);
  project_tangent(X, P, g);
  return g.norm();
}

DescendResult descend(const Eigen::VectorXd& X0, const MboProblem& P, const DescendOptions& opt, double E_zero,
                      double g_ref) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  Smoothness S(P);
  DescendResult R;
  R.X = X0;
  retract(R.X, P);
  Eigen::VectorXd g;
  double E = S(R.X, &g);
  if (!std::isfinite(E) || !g.allFinite()) throw NumericalError("descent: the energy of the field is not finite");
  project_tangent(R.X, P, g);
  double gn = g.norm();
  R.initial_energy = R.final_energy = E;
  R.initial_gradient_norm = R.gradient_norm = gn;
  const double g_stop = opt.gradient_tolerance * std::max(g_ref, gn);
  const double e_zero = E_zero;
  auto stop_now = [&]() -> const char* {
    if (E <= e_zero) return "zero energy";
    if (gn <= g_stop || gn == 0) return "converged";
    return nullptr;
  };
  if (const char* why = stop_now()) {
    R.stop_reason = why;
    return R;
  }
  std::deque<Eigen::VectorXd> ss, ys;
  std::deque<double> rhos;
  Eigen::VectorXd p, Xt, gt, q;
  std::vector<double> alpha;
  R.stop_reason = "iteration cap";
  for (int k = 0; k < opt.max_iterations; ++k) {
    // Two-loop recursion: p = -H g.
    q = -g;
    alpha.assign(ss.size(), 0.0);
    for (int i = static_cast<int>(ss.size()) - 1; i >= 0; --i) {
      alpha[i] = rhos[i] * ss[i].dot(q);
      q -= alpha[i] * ys[i];
    }
    const double gamma = ss.empty() ? 1.0 / std::max(gn, 1e-300) : ss.back().dot(ys.back()) / ys.back().squaredNorm();
    q *= gamma;
    for (std::size_t i = 0; i < ss.size(); ++i) {
      const double beta = rhos[i] * ys[i].dot(q);
      q += (alpha[i] - beta) * ss[i];
    }
    project_tangent(R.X, P, q);
    p = std::move(q);
    double slope = g.dot(p);
    if (!(slope < 0)) {  // not a descent direction (round-off): restart from -g
      ss.clear(); ys.clear(); rhos.clear();
      p = -g / std::max(gn, 1e-300);
      slope = g.dot(p);
    }
    // Backtracking line search along the retraction; quadratic interpolation of the
    // step from the slope and the rejected value, kept within [0.1, 0.5] of the step.
    double a = 1, Et = E;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls) {
      Xt = R.X + a * p;
      retract(Xt, P);
      Et = S(Xt, nullptr);
      if (std::isfinite(Et) && Et <= E + 1e-4 * a * slope) { accepted = true; break; }
      const double a_q = std::isfinite(Et) ? -slope * a * a / (2 * (Et - E - slope * a)) : 0.1 * a;
      a = std::clamp(a_q, 0.1 * a, 0.5 * a);
    }
    if (!accepted) { R.stop_reason = "line search failed"; break; }
    S(Xt, &gt);
    if (!gt.allFinite()) throw NumericalError("descent: the energy gradient is not finite");
    project_tangent(Xt, P, gt);
    // Curvature pair in the new tangent space (transport by projection).
    Eigen::VectorXd s = a * p;
    project_tangent(Xt, P, s);
    Eigen::VectorXd gprev = g;
    project_tangent(Xt, P, gprev);
    Eigen::VectorXd y = gt - gprev;
    const double sy = s.dot(y);
    if (sy > 1e-12 * s.norm() * y.norm()) {
      ss.push_back(std::move(s));
      ys.push_back(std::move(y));
      rhos.push_back(1.0 / sy);
      if (static_cast<int>(ss.size()) > opt.memory) { ss.pop_front(); ys.pop_front(); rhos.pop_front(); }
    }
    R.X.swap(Xt);
    g.swap(gt);
    E = Et;
    gn = g.norm();
    ++R.iterations;
    R.energies.push_back(E);
    R.seconds.push_back(elapsed());
    R.gradient_norms.push_back(gn);
    if (opt.on_iteration) opt.on_iteration(R.iterations, E, gn, R.seconds.back());
    if (const char* why = stop_now()) { R.stop_reason = why; break; }
    const int n = static_cast<int>(R.energies.size());
    if (n > opt.window) {
      const double dec = R.energies[n - 1 - opt.window] - E;
      if (dec <= opt.energy_tolerance * opt.window * E) { R.stop_reason = "stalled"; break; }
    }
  }
  R.final_energy = E;
  R.gradient_norm = gn;
  R.evaluations = S.evaluations;
  return R;
}

}  // namespace skewframe
