// Riemannian L-BFGS on the unit directions of a frame field (see descend.h).
#include "skewframe/field/descend.h"

#include <Eigen/CholmodSupport>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <memory>

#include "skewframe/core/errors.h"
#include "skewframe/field/connection_laplacian.h"
#include "skewframe/field/descend_detail.h"
#include "skewframe/field/sparse_cholesky.h"

namespace skewframe {

namespace descend_detail {

void match_slots(const Eigen::VectorXd& X, int dim, int vars, int i, int j, double angle, int* perm, double* sign) {
  const int slots = vars / dim;
  const double* xi = X.data() + static_cast<std::size_t>(i) * vars;
  const double* xj = X.data() + static_cast<std::size_t>(j) * vars;
  // 2D: j's double-angle vectors turned by -2 angle into i's tangent basis.
  const double c = std::cos(-2 * angle), s = std::sin(-2 * angle);
  double dot[3][3];
  for (int a = 0; a < slots; ++a)
    for (int b = 0; b < slots; ++b) {
      const double* y = xj + b * dim;
      dot[a][b] = dim == 2 ? xi[a * 2] * (c * y[0] - s * y[1]) + xi[a * 2 + 1] * (s * y[0] + c * y[1])
                           : xi[a * 3] * y[0] + xi[a * 3 + 1] * y[1] + xi[a * 3 + 2] * y[2];
    }
  int q[3] = {0, 1, 2};
  double best = -1e300;
  do {
    double v = 0;
    for (int a = 0; a < slots; ++a) v += dim == 2 ? dot[a][q[a]] : std::abs(dot[a][q[a]]);
    if (v > best) {
      best = v;
      for (int a = 0; a < slots; ++a) perm[a] = q[a];
    }
  } while (std::next_permutation(q, q + slots));
  for (int a = 0; a < slots; ++a) sign[a] = dim == 2 || dot[a][perm[a]] >= 0 ? 1.0 : -1.0;
}

}  // namespace descend_detail

namespace {

// The initial inverse Hessian of the L-BFGS, a Sobolev metric (the preconditioned
// L-BFGS of e.g. Nocedal and Wright, Numerical Optimization, Sec. 7.2): the graph
// Laplacian of the facet pairs over the free slots, each slot coupled to the slot of
// the neighbour that holds the same direction (match_slots, at the descent's start;
// in 3D with the sign that agrees: sum w |x_ia - s x_jb|^2), fixed neighbours entering
// as Dirichlet terms, plus a small shift; applied to each ambient component. A frame's
// slots have no order and 3D directions no sign (the 3D start labels each tet's frame
// on its own), so coupling slots by label compared unrelated directions: on the
// 13k-tet twisted bar `--solver manifold` stalled after 1,787 iterations run where it
// now converges after 72, on the 13k notched block it ran 2,011 to the iteration cap
// where it now converges after 205 (docs/design-3d.md). E_s is a Dirichlet energy of the
// coefficients, so its Hessian is close to a multiple of this Laplacian and the
// iteration count no longer grows with the mesh's resolution. Factored once by CHOLMOD
// (SuiteSparse; its simplicial LDLT: on the 36k plate the descent took 2.9 s against
// 4.2 s with Eigen's SimplicialLDLT, and its supernodal LL^T, 6.1 s with Debian's
// reference BLAS).
class LaplacePreconditioner {
 public:
  LaplacePreconditioner(const MboProblem& P, const Eigen::VectorXd& X) : dim_(P.dim) {
    const Eigen::Index n = X.size();
    if (P.model.coeffs == 0 || P.model.pairs.empty()) return;
    if (ConnectionLaplacian2D::needed(P.model, P.dim)) {  // curved surfaces: with transport
      connection_ = std::make_unique<ConnectionLaplacian2D>(P.model, P.free_slots, X);
      ok_ = connection_->ok();
      return;
    }
    const int slots = P.model.vars / P.dim;
    const Eigen::Index nslots = n / P.dim;
    row_.assign(static_cast<std::size_t>(nslots), -1);
    for (int s : P.free_slots) { row_[s] = static_cast<int>(slot_.size()); slot_.push_back(s); }
    const int m = static_cast<int>(slot_.size());
    std::vector<Eigen::Triplet<double>> trip;
    Eigen::VectorXd diag = Eigen::VectorXd::Zero(m);
    for (const auto& p : P.model.pairs) {
      int perm[3] = {0, 1, 2};
      double sign[3] = {1, 1, 1};
      descend_detail::match_slots(X, P.dim, P.model.vars, p.i, p.j, 0.0, perm, sign);
      for (int a = 0; a < slots; ++a) {
        const int ri = row_[static_cast<std::size_t>(p.i) * slots + a], rj = row_[static_cast<std::size_t>(p.j) * slots + perm[a]];
        if (ri >= 0) diag[ri] += p.w;
        if (rj >= 0) diag[rj] += p.w;
        if (ri >= 0 && rj >= 0) { trip.emplace_back(ri, rj, -sign[a] * p.w); trip.emplace_back(rj, ri, -sign[a] * p.w); }
      }
    }
    const double shift = 1e-4 * (m > 0 ? diag.sum() / m : 1.0);
    for (int r = 0; r < m; ++r) trip.emplace_back(r, r, diag[r] + shift);
    M_.resize(m, m);
    M_.setFromTriplets(trip.begin(), trip.end());
    configure_cholmod(ldlt_, kSupernodalSwitchSlotLaplacian);
    ldlt_.compute(M_);
    ok_ = ldlt_.info() == Eigen::Success;
    rhs_.resize(m, dim_);
  }
  bool ok() const { return ok_; }
  // Whether quadratic_form() is available (not on curved surfaces).
  bool has_matrix() const { return !connection_ && ok_; }
  // v^T M v over the free slots, each ambient component on its own.
  double quadratic_form(const Eigen::VectorXd& v) const {
    Eigen::VectorXd w(static_cast<Eigen::Index>(slot_.size()));
    double sum = 0;
    for (int c = 0; c < dim_; ++c) {
      for (std::size_t r = 0; r < slot_.size(); ++r) w[static_cast<Eigen::Index>(r)] = v[dim_ * slot_[r] + c];
      sum += w.dot(M_ * w);
    }
    return sum;
  }
  // out = M^-1 v on the free slots (other entries 0).
  void apply(const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
    if (connection_) return connection_->apply(v, out);
    for (std::size_t r = 0; r < slot_.size(); ++r)
      for (int c = 0; c < dim_; ++c) rhs_(static_cast<Eigen::Index>(r), c) = v[dim_ * slot_[r] + c];
    const Eigen::MatrixXd sol = ldlt_.solve(rhs_);
    out.setZero(v.size());
    for (std::size_t r = 0; r < slot_.size(); ++r)
      for (int c = 0; c < dim_; ++c) out[dim_ * slot_[r] + c] = sol(static_cast<Eigen::Index>(r), c);
  }

 private:
  int dim_;
  bool ok_ = false;
  std::vector<int> row_, slot_;
  Eigen::SparseMatrix<double> M_;
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>> ldlt_;  // simplicial or supernodal (sparse_cholesky.h)
  mutable Eigen::MatrixXd rhs_;
  std::unique_ptr<ConnectionLaplacian2D> connection_;  // curved surfaces (connection_laplacian.h)
};

}  // namespace

namespace descend_detail {

Smoothness::Smoothness(const MboProblem& p) : P(p) {
  for (int s : P.free_slots)
    for (int c = 0; c < P.dim; ++c) free_idx.push_back(P.dim * s + c);
}

double Smoothness::operator()(const Eigen::VectorXd& X, Eigen::VectorXd* grad) {
  ++evaluations;
  if (P.model.coeffs > 0 && !kernel) {
    kernel = std::make_unique<GaussNewtonDiffusion>(P.model, static_cast<int>(X.size() / P.model.vars), P.dim,
                                                    P.free_slots, std::vector<int>{}, 0.0);
  }
  if (kernel) return kernel->smoothness(X, grad);
  if (!grad) return P.energy(X, nullptr);
  Eigen::VectorXd full = Eigen::VectorXd::Zero(X.size());
  const double E = P.energy(X, &full);
  grad->setZero(X.size());
  for (int k : free_idx) (*grad)[k] = full[k];
  return E;
}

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

int repair_degenerate(Eigen::VectorXd& X, const MboProblem& P, const Eigen::VectorXd& mask,
                      std::vector<char>& was_degenerate) {
  if (!P.degenerate) return 0;
  const int fv = P.dim * P.dim;
  const int nf = static_cast<int>(X.size() / fv);
  int repaired = 0;
  for (int t = 0; t < nf; ++t) {
    if (!P.degenerate(X.data() + static_cast<std::size_t>(t) * fv)) continue;
    int fixed = 0;  // leading fixed directions
    while (fixed < P.dim && mask[static_cast<Eigen::Index>(t) * fv + fixed * P.dim] == 0) ++fixed;
    if (fixed < P.dim && P.repair) {
      P.repair(X.data() + static_cast<std::size_t>(t) * fv, fixed);
      ++repaired;
    }
    was_degenerate[t] = P.degenerate(X.data() + static_cast<std::size_t>(t) * fv);
  }
  return repaired;
}

ActiveSet::ActiveSet(const MboProblem& p, Eigen::VectorXd& X, DescendResult& R) : P(p) {
  retract(X, P);
  const int nf = static_cast<int>(X.size() / (P.dim * P.dim));
  mask.setZero(X.size());
  for (int s : P.free_slots) mask.segment(P.dim * s, P.dim).setOnes();
  held.assign(nf, 0);
  was_degenerate.assign(nf, 0);
  R.repaired_facets = repair_degenerate(X, P, mask, was_degenerate);
}

double ActiveSet::gradient(Smoothness& S, const Eigen::VectorXd& X, Eigen::VectorXd& out) const {
  const double e = S(X, &out);
  out = out.cwiseProduct(mask);
  project_tangent(X, P, out);
  return e;
}

bool ActiveSet::newly_degenerate(const Eigen::VectorXd& X, int t) const {
  return !held[t] && !was_degenerate[t] && P.degenerate(X.data() + static_cast<std::size_t>(t) * P.dim * P.dim);
}

bool ActiveSet::makes_new_degenerate(const Eigen::VectorXd& X) const {
  if (!P.degenerate) return false;
  for (int t = 0; t < static_cast<int>(held.size()); ++t)
    if (newly_degenerate(X, t)) return true;
  return false;
}

bool ActiveSet::hold_new_degenerate(const Eigen::VectorXd& X, DescendResult& R) {
  if (!P.degenerate) return false;
  const int fv = P.dim * P.dim;
  bool any = false;
  for (int t = 0; t < static_cast<int>(held.size()); ++t) {
    if (!newly_degenerate(X, t)) continue;
    held[t] = 1;
    ++R.held_facets;
    mask.segment(static_cast<Eigen::Index>(t) * fv, fv).setZero();
    any = true;
  }
  return any;
}

const char* stationary(double E, double E_zero, double gn, double g_stop) {
  if (E <= E_zero) return "zero energy";
  if (gn <= g_stop || gn == 0) return "converged";
  return nullptr;
}

const char* record_iteration(DescendResult& R, double E, double gn, double seconds, const DescendOptions& opt,
                             double E_zero, double g_stop) {
  ++R.iterations;
  R.energies.push_back(E);
  R.seconds.push_back(seconds);
  R.gradient_norms.push_back(gn);
  if (opt.on_iteration) opt.on_iteration(R.iterations, E, gn, seconds);
  if (opt.should_stop && opt.should_stop()) return "interrupted";
  if (const char* why = stationary(E, E_zero, gn, g_stop)) return why;
  const int n = static_cast<int>(R.energies.size());
  if (n > opt.window && R.energies[n - 1 - opt.window] - E <= opt.energy_tolerance * opt.window * E) return "stalled";
  return nullptr;
}

}  // namespace descend_detail

using descend_detail::project_tangent;
using descend_detail::retract;
using descend_detail::Smoothness;

double projected_gradient_norm(const Eigen::VectorXd& X, const MboProblem& P) {
  Smoothness S(P);
  Eigen::VectorXd g;
  S(X, &g);
  project_tangent(X, P, g);
  return g.norm();
}

DescendResult descend(const Eigen::VectorXd& X0, const MboProblem& P, const DescendOptions& opt, double E_zero,
                      double g_ref) {
  if (opt.method == DescendMethod::GaussNewton && P.model.coeffs > 0) return descend_gauss_newton(X0, P, opt, E_zero, g_ref);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  Smoothness S(P);
  DescendResult R;
  R.X = X0;
  descend_detail::ActiveSet active(P, R.X, R);
  const Eigen::VectorXd& mask = active.mask;
  auto gradient = [&](const Eigen::VectorXd& X, Eigen::VectorXd& out) { return active.gradient(S, X, out); };
  Eigen::VectorXd g;
  double E = gradient(R.X, g);
  if (!std::isfinite(E) || !g.allFinite()) throw NumericalError("descent: the energy of the field is not finite");
  double gn = g.norm();
  R.initial_energy = R.final_energy = E;
  R.initial_gradient_norm = R.gradient_norm = gn;
  const double g_stop = opt.gradient_tolerance * std::max(g_ref, gn);
  if (const char* why = descend_detail::stationary(E, E_zero, gn, g_stop)) {
    R.stop_reason = why;
    return R;
  }
  // A trial step that makes a frame degenerate is first shortened (halved up to this
  // many times) before the frame is held: the first steps of a well-preconditioned
  // L-BFGS are long, and holding every frame that the full step would collapse froze
  // frames a shorter step leaves valid. With the matched preconditioner and no halving,
  // the 3D default's repair descent on n04o_transition_prism (139 tets) was rejected
  // (5 degenerate frames left) and i01o_m1 ended at E 7791.8 (7470.4 with the slots
  // coupled by label); with the halvings n04o ends at 115.66 with none, i01o at 7434.2.
  constexpr int kDegenerateBacktracks = 6;
  std::deque<Eigen::VectorXd> ss, ys;
  std::deque<double> rhos;
  const LaplacePreconditioner M(P, R.X);
  // The scale of the initial inverse Hessian gamma M^-1, from the newest pair: where M
  // is at hand (planar domains, 3D), gamma = s.M s / s.y, which takes one sparse
  // product; else (the connection Laplacian of curved surfaces) gamma = s.y / y.M^-1 y,
  // which takes a second solve with the factor per iteration. They are the two
  // Barzilai-Borwein scalings in the metric M. Measured on the 3D default (whose final
  // descent this is): the solves with the factor were most of the descent's time; with
  // the first scaling s17o_sphere's descent ran 79 iterations in 6.6 s against 85 in
  // 10.0 s, to the same energy, and the 14 CAD models and the four 3D bench meshes
  // ended at the same energies within 0.1% (docs/design-3d.md).
  Eigen::VectorXd My;      // M^-1 y of the newest pair (second scaling)
  double gamma = 0;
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
    if (M.ok()) {
      Eigen::VectorXd r;
      M.apply(q, r);
      r = r.cwiseProduct(mask);
      if (ss.empty()) {
        project_tangent(R.X, P, r);  // first step: unit length along the preconditioned gradient
        q = r / std::max(r.norm(), 1e-300);
      } else {
        q = gamma * r;
      }
    } else {
      q *= ss.empty() ? 1.0 / std::max(gn, 1e-300) : ss.back().dot(ys.back()) / ys.back().squaredNorm();
    }
    for (std::size_t i = 0; i < ss.size(); ++i) {
      const double beta = rhos[i] * ys[i].dot(q);
      q += (alpha[i] - beta) * ss[i];
    }
    q = q.cwiseProduct(mask);  // the preconditioner spreads into fixed and held entries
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
    bool accepted = false, newly_held = false;
    int degenerate_backtracks = 0;
    for (int ls = 0; ls < 30; ++ls) {
      Xt = R.X + a * p;
      retract(Xt, P);
      if (active.makes_new_degenerate(Xt)) {  // shortened first, then held
        if (degenerate_backtracks++ < kDegenerateBacktracks) {
          a *= 0.5;
          continue;
        }
        newly_held = active.hold_new_degenerate(Xt, R);
        break;
      }
      Et = S(Xt, nullptr);
      if (std::isfinite(Et) && Et <= E + 1e-4 * a * slope) { accepted = true; break; }
      const double a_q = std::isfinite(Et) ? -slope * a * a / (2 * (Et - E - slope * a)) : 0.1 * a;
      a = std::clamp(a_q, 0.1 * a, 0.5 * a);
    }
    if (newly_held) {  // the held facets leave the unknowns: restart from the same field
      E = gradient(R.X, g);
      gn = g.norm();
      ss.clear(); ys.clear(); rhos.clear();
      continue;
    }
    if (!accepted) {
      // Along the L-BFGS direction: retry once along the gradient with a fresh memory.
      if (ss.empty()) { R.stop_reason = "line search failed"; break; }
      ss.clear(); ys.clear(); rhos.clear();
      continue;
    }
    gradient(Xt, gt);
    if (!gt.allFinite()) throw NumericalError("descent: the energy gradient is not finite");
    // Curvature pair in the new tangent space (transport by projection).
    Eigen::VectorXd s = a * p;
    project_tangent(Xt, P, s);
    Eigen::VectorXd gprev = g;
    project_tangent(Xt, P, gprev);
    Eigen::VectorXd y = gt - gprev;
    const double sy = s.dot(y);
    if (sy > 1e-12 * s.norm() * y.norm()) {
      if (M.ok()) {
        if (M.has_matrix()) {
          gamma = M.quadratic_form(s) / sy;
        } else {
          M.apply(y, My);
          gamma = sy / y.dot(My);
        }
      }
      ss.push_back(std::move(s));
      ys.push_back(std::move(y));
      rhos.push_back(1.0 / sy);
      if (static_cast<int>(ss.size()) > opt.memory) { ss.pop_front(); ys.pop_front(); rhos.pop_front(); }
    }
    R.X.swap(Xt);
    g.swap(gt);
    E = Et;
    gn = g.norm();
    if (const char* why = descend_detail::record_iteration(R, E, gn, elapsed(), opt, E_zero, g_stop)) {
      R.stop_reason = why;
      break;
    }
  }
  R.final_energy = E;
  R.gradient_norm = gn;
  R.evaluations = S.evaluations;
  return R;
}

}  // namespace skewframe
