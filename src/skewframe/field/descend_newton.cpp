// The Gauss-Newton descent of the field optimizer (descend.h, DescendMethod::GaussNewton):
// a Levenberg-Marquardt method on the manifold of unit directions, by default with the
// residuals' second-order term added (DescendOptions::exact_hessian: Newton steps in the
// Levenberg-Marquardt trust region; see add_second_order below).
//
// E_s (Desobry et al. Eq. 2; MATH.md sec. 4) is a sum of squares,
//   E_s = sum_(i,j) w_ij r_ij^T B r_ij,   r_ij = c_i - T_ij c_j,
// (T_ij the transport of a curved surface, the identity on planes and in 3D), and each
// facet's coefficients c_t depend on its directions only. In tangent coordinates (one
// angle per free 2D direction, two per free 3D direction: x_s(d) = normalize(x_s +
// U_s d), U_s an orthonormal basis of the tangent space at x_s) the linearized residual
// is r_ij + J_i U_i d_i - T_ij J_j U_j d_j, so one step solves
//   (H + mu D) d = -g,   H = 2 sum w A^T B A   (the Gauss-Newton matrix), D = diag(H),
// with g the Riemannian gradient in the same coordinates (Nocedal and Wright, Numerical
// Optimization, Sec. 10.3; on manifolds Absil, Mahony and Sepulchre, Optimization
// Algorithms on Matrix Manifolds, Sec. 8.4). H is sparse with the facet graph's pattern,
// fixed for the whole descent, so CHOLMOD analyses it once and refactors its values per
// step. mu follows the gain ratio (Nielsen's update: Madsen, Nielsen and Tingleff,
// "Methods for non-linear least squares problems", 2004, Sec. 3.2). Unlike the L-BFGS,
// every step sees the coupling of the two or three directions of a facet and the slow
// modes (a singularity drifting across the mesh) at their true curvature, so the
// iteration count does not grow with the mesh.
//
// Degenerate frames are handled as in the L-BFGS (descend.h): a step that would make a
// frame degenerate is not taken, the facet is held from then on (its rows become the
// identity with a zero right-hand side: the pattern stays fixed).
// Written by hand: Debian ships no Riemannian least-squares solver; the factorization
// is CHOLMOD's.
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "skewframe/core/errors.h"
#include "skewframe/field/descend.h"
#include "skewframe/field/descend_detail.h"
#include "skewframe/field/sparse_cholesky.h"

namespace skewframe {

namespace {

constexpr int kMaxJacobian = 16 * 9;  // K x V of one facet: 2D 4 x 4, 3D 14 x 9

// An orthonormal basis of the tangent space of the unit sphere (or circle) at x:
// dim - 1 columns of length dim, written to U (row-major: column k at U + k * dim).
void tangent_basis(const double* x, int dim, double* U) {
  if (dim == 2) {
    U[0] = -x[1];
    U[1] = x[0];
    return;
  }
  // 3D: the axis least aligned with x, made orthogonal to it, then x cross that.
  int k = 0;
  for (int c = 1; c < 3; ++c)
    if (std::abs(x[c]) < std::abs(x[k])) k = c;
  double e[3] = {0, 0, 0};
  e[k] = 1;
  double a[3] = {e[0] - x[k] * x[0], e[1] - x[k] * x[1], e[2] - x[k] * x[2]};
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  for (double& v : a) v /= n;
  U[0] = a[0], U[1] = a[1], U[2] = a[2];
  U[3] = x[1] * a[2] - x[2] * a[1];
  U[4] = x[2] * a[0] - x[0] * a[2];
  U[5] = x[0] * a[1] - x[1] * a[0];
}

}  // namespace

DescendResult descend_gauss_newton(const Eigen::VectorXd& X0, const MboProblem& P, const DescendOptions& opt,
                                   double E_zero, double g_ref) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  SKEWFRAME_CHECK(P.model.coeffs > 0);
  const int dim = P.dim, K = P.model.coeffs, V = P.model.vars, slots = V / dim, td = dim - 1;
  const int fv = dim * dim;
  SKEWFRAME_CHECK(V == fv && K * V <= kMaxJacobian);
  descend_detail::Smoothness S(P);
  DescendResult R;
  R.X = X0;
  descend_detail::ActiveSet active(P, R.X, R);
  const std::vector<char>& held = active.held;
  const int nf = static_cast<int>(R.X.size() / fv);

  // Unknowns: td per free slot, in slot order (facets in P.factor_order when given).
  const int nslots = nf * slots;
  std::vector<int> col(nslots, -1);
  int n = 0;
  if (P.factor_order.empty()) {
    for (int s : P.free_slots) { col[s] = n; n += td; }
  } else {
    SKEWFRAME_CHECK(static_cast<int>(P.factor_order.size()) == nf);
    std::vector<char> is_free(nslots, 0);
    for (int s : P.free_slots) is_free[s] = 1;
    for (int t : P.factor_order)
      for (int a = 0; a < slots; ++a)
        if (is_free[t * slots + a]) { col[t * slots + a] = n; n += td; }
  }

  // The fixed pattern of H: per facet its free slots' block, per pair the cross block.
  std::vector<Eigen::Triplet<double>> trip;
  auto facet_cols = [&](int t, std::vector<int>& out) {
    out.clear();
    for (int a = 0; a < slots; ++a) {
      const int c = col[t * slots + a];
      if (c >= 0)
        for (int k = 0; k < td; ++k) out.push_back(c + k);
    }
  };
  std::vector<int> ci, cj;
  for (int t = 0; t < nf; ++t) {
    facet_cols(t, ci);
    for (int r : ci)
      for (int c : ci)
        if (c <= r) trip.emplace_back(r, c, 0.0);
  }
  for (const auto& p : P.model.pairs) {
    facet_cols(p.i, ci);
    facet_cols(p.j, cj);
    for (int r : ci)
      for (int c : cj) trip.emplace_back(std::max(r, c), std::min(r, c), 0.0);
  }
  Eigen::SparseMatrix<double> H(n, n);
  H.setFromTriplets(trip.begin(), trip.end());
  trip.clear();
  trip.shrink_to_fit();
  H.makeCompressed();
  // Lower-triangle position of (r, c) in H's values.
  auto pos = [&](int r, int c) {
    if (r < c) std::swap(r, c);
    const int* begin = H.innerIndexPtr() + H.outerIndexPtr()[c];
    const int* end = H.innerIndexPtr() + H.outerIndexPtr()[c + 1];
    return static_cast<int>(std::lower_bound(begin, end, r) - H.innerIndexPtr());
  };
  // Value positions of every facet block and pair block, in the order they are filled.
  std::vector<int> facet_pos, pair_pos;
  std::vector<int> facet_pos_start(nf + 1, 0);
  for (int t = 0; t < nf; ++t) {
    facet_cols(t, ci);
    for (int r : ci)
      for (int c : ci)
        if (c <= r) facet_pos.push_back(pos(r, c));
    facet_pos_start[t + 1] = static_cast<int>(facet_pos.size());
  }
  std::vector<int> pair_pos_start(P.model.pairs.size() + 1, 0);
  for (std::size_t e = 0; e < P.model.pairs.size(); ++e) {
    facet_cols(P.model.pairs[e].i, ci);
    facet_cols(P.model.pairs[e].j, cj);
    for (int r : ci)
      for (int c : cj) pair_pos.push_back(pos(r, c));
    pair_pos_start[e + 1] = static_cast<int>(pair_pos.size());
  }

  const bool transport = !P.model.transport_orders.empty();
  Eigen::VectorXd bw = P.model.band_weight;
  // Per facet: c (K), and the tangent Jacobian JU (K x slots*td, column-major; the
  // columns of fixed or held slots are zero).
  const int tc = slots * td;
  std::vector<double> c(static_cast<std::size_t>(nf) * K), JU(static_cast<std::size_t>(nf) * K * tc);
  std::vector<double> U(static_cast<std::size_t>(nslots) * dim * td, 0.0);
  auto linearize = [&](const Eigen::VectorXd& X) {
#pragma omp parallel for schedule(static)
    for (int t = 0; t < nf; ++t) {
      double J[kMaxJacobian];
      P.model.coefficients(X.data() + static_cast<std::size_t>(t) * fv, c.data() + static_cast<std::size_t>(t) * K, J);
      double* ju = JU.data() + static_cast<std::size_t>(t) * K * tc;
      std::fill(ju, ju + K * tc, 0.0);
      for (int a = 0; a < slots; ++a) {
        const int s = t * slots + a;
        if (col[s] < 0 || held[t]) continue;
        double* u = U.data() + static_cast<std::size_t>(s) * dim * td;
        tangent_basis(X.data() + static_cast<std::size_t>(dim) * s, dim, u);
        for (int k = 0; k < td; ++k)
          for (int r = 0; r < K; ++r) {
            double v = 0;
            for (int d = 0; d < dim; ++d) v += J[(a * dim + d) * K + r] * u[k * dim + d];
            ju[(a * td + k) * K + r] = v;
          }
      }
    }
  };
  // T_ij applied to the columns of a K x m matrix (curved surfaces), in place.
  auto turn = [&](double angle, double* M, int m) {
    for (int q = 0; q < K / 2; ++q) {
      const double cs = std::cos(P.model.transport_orders[q] * angle), sn = std::sin(P.model.transport_orders[q] * angle);
      for (int k = 0; k < m; ++k) {
        double* v = M + static_cast<std::size_t>(k) * K;
        const double re = v[2 * q] * cs + v[2 * q + 1] * sn, im = v[2 * q + 1] * cs - v[2 * q] * sn;
        v[2 * q] = re;
        v[2 * q + 1] = im;
      }
    }
  };
  // H's values from the current linearization (the held facets' rows: identity).
  auto assemble = [&]() {
    double* val = H.valuePtr();
    std::fill(val, val + H.nonZeros(), 0.0);
    std::vector<double> Jj(static_cast<std::size_t>(K) * tc);
    for (std::size_t e = 0; e < P.model.pairs.size(); ++e) {
      const auto& p = P.model.pairs[e];
      const double* Ji = JU.data() + static_cast<std::size_t>(p.i) * K * tc;
      std::copy_n(JU.data() + static_cast<std::size_t>(p.j) * K * tc, K * tc, Jj.data());
      if (transport && p.angle != 0) turn(p.angle, Jj.data(), tc);
      // Diagonal blocks: 2 w J^T B J for each side; cross block -2 w Ji^T B Jj.
      for (int side = 0; side < 2; ++side) {
        const int t = side == 0 ? p.i : p.j;
        const double* A = side == 0 ? Ji : Jj.data();
        int q = facet_pos_start[t];
        for (int a = 0; a < tc; ++a) {
          if (col[t * slots + a / td] < 0) continue;
          for (int b = 0; b < tc; ++b) {
            if (col[t * slots + b / td] < 0 || b > a) continue;
            double v = 0;
            for (int r = 0; r < K; ++r) v += A[a * K + r] * bw[r] * A[b * K + r];
            val[facet_pos[q++]] += 2 * p.w * v;
          }
        }
      }
      int q = pair_pos_start[e];
      for (int a = 0; a < tc; ++a) {
        if (col[p.i * slots + a / td] < 0) continue;
        for (int b = 0; b < tc; ++b) {
          if (col[p.j * slots + b / td] < 0) continue;
          double v = 0;
          for (int r = 0; r < K; ++r) v += Ji[a * K + r] * bw[r] * Jj[b * K + r];
          val[pair_pos[q++]] -= 2 * p.w * v;
        }
      }
    }
    // Held facets: their columns of JU are zero, so their rows are too; a unit
    // diagonal decouples them.
    for (int t = 0; t < nf; ++t) {
      if (!held[t]) continue;
      facet_cols(t, ci);
      for (int r : ci) val[pos(r, r)] = 1.0;
    }
  };

  // The residuals' second-order term (opt.exact_hessian), added to H after assemble():
  // the Hessian of E_s(c(gamma(d))) along the retraction curves gamma_s(d) =
  // normalize(x_s + U_s d) is the Gauss-Newton matrix plus, per free slot s of facet t,
  //   S_kl = sum_r G_t[r] d^2 c_t,r(gamma_s(d)) / dd_k dd_l,   G_t = dE_s / dc_t.
  // A facet's coefficients are a sum of one term per direction (Eq. 1: sum_i <u_i,
  // s>^4; in 2D the ub and vb parts), so no term couples two slots. The normalization
  // is a second-order retraction, so at a critical point this is the Riemannian Hessian
  // (Absil, Mahony and Sepulchre, Sec. 5.5); with it each step is a Newton step in the
  // Levenberg-Marquardt trust region, which converges quadratically where Gauss-Newton
  // alone (E_s keeps a non-zero residual at its minima) converges linearly. S_kl comes
  // from central differences of c along the curve (step kSecondOrderStep in the tangent
  // coordinates: truncation and rounding both near 1e-7 of |G| |c|).
  constexpr double kSecondOrderStep = 5e-4;
  std::vector<double> G(static_cast<std::size_t>(nf) * K), Hdiag_gn(n);
  std::vector<double> S2(static_cast<std::size_t>(nslots) * td * td, 0.0);
  auto add_second_order = [&](const Eigen::VectorXd& X) {
    std::fill(G.begin(), G.end(), 0.0);
    std::vector<double> Tc(K), Br(K);
    for (const auto& p : P.model.pairs) {
      std::copy_n(c.data() + static_cast<std::size_t>(p.j) * K, K, Tc.data());
      if (transport && p.angle != 0) turn(p.angle, Tc.data(), 1);
      for (int r = 0; r < K; ++r) Br[r] = 2 * p.w * bw[r] * (c[static_cast<std::size_t>(p.i) * K + r] - Tc[r]);
      for (int r = 0; r < K; ++r) G[static_cast<std::size_t>(p.i) * K + r] += Br[r];
      if (transport && p.angle != 0) turn(-p.angle, Br.data(), 1);  // T^T
      for (int r = 0; r < K; ++r) G[static_cast<std::size_t>(p.j) * K + r] -= Br[r];
    }
#pragma omp parallel for schedule(static)
    for (int t = 0; t < nf; ++t) {
      if (held[t]) continue;
      double xt[9], ct[16];
      const double* xf = X.data() + static_cast<std::size_t>(t) * fv;
      std::copy_n(xf, fv, xt);
      const double* gt_ = G.data() + static_cast<std::size_t>(t) * K;
      double phi0 = 0;
      for (int r = 0; r < K; ++r) phi0 += gt_[r] * c[static_cast<std::size_t>(t) * K + r];
      for (int a = 0; a < slots; ++a) {
        const int s = t * slots + a;
        if (col[s] < 0) continue;
        const double* u = U.data() + static_cast<std::size_t>(s) * dim * td;
        const double* x = xf + a * dim;
        auto phi = [&](double d0, double d1) {
          double nn = 0;
          for (int q = 0; q < dim; ++q) {
            xt[a * dim + q] = x[q] + d0 * u[q] + (td > 1 ? d1 * u[dim + q] : 0.0);
            nn += xt[a * dim + q] * xt[a * dim + q];
          }
          nn = std::sqrt(nn);
          for (int q = 0; q < dim; ++q) xt[a * dim + q] /= nn;
          P.model.coefficients(xt, ct, nullptr);
          double v = 0;
          for (int r = 0; r < K; ++r) v += gt_[r] * ct[r];
          return v;
        };
        const double h = kSecondOrderStep;
        double* out = S2.data() + static_cast<std::size_t>(s) * td * td;
        out[0] = (phi(h, 0) + phi(-h, 0) - 2 * phi0) / (h * h);
        if (td > 1) {
          out[3] = (phi(0, h) + phi(0, -h) - 2 * phi0) / (h * h);
          out[1] = out[2] = (phi(h, h) - phi(h, -h) - phi(-h, h) + phi(-h, -h)) / (4 * h * h);
        }
        std::copy_n(x, dim, xt + a * dim);
      }
    }
    double* val = H.valuePtr();
    for (int s : P.free_slots) {
      if (held[s / slots]) continue;
      const double* blk = S2.data() + static_cast<std::size_t>(s) * td * td;
      for (int k = 0; k < td; ++k)
        for (int l = 0; l <= k; ++l) val[pos(col[s] + k, col[s] + l)] += blk[k * td + l];
    }
  };

  // The Riemannian gradient in tangent coordinates, from the ambient one.
  auto tangent_gradient = [&](const Eigen::VectorXd& gX, Eigen::VectorXd& gt) {
    gt.setZero(n);
    for (int s : P.free_slots) {
      if (held[s / slots]) continue;
      const double* u = U.data() + static_cast<std::size_t>(s) * dim * td;
      for (int k = 0; k < td; ++k) {
        double v = 0;
        for (int d = 0; d < dim; ++d) v += gX[dim * s + d] * u[k * dim + d];
        gt[col[s] + k] = v;
      }
    }
  };
  auto gradient = [&](const Eigen::VectorXd& X, Eigen::VectorXd& out) { return active.gradient(S, X, out); };

  Eigen::VectorXd g;
  double E = gradient(R.X, g);
  if (!std::isfinite(E) || !g.allFinite()) throw NumericalError("descent: the energy of the field is not finite");
  double gn = g.norm();
  R.initial_energy = R.final_energy = E;
  R.initial_gradient_norm = R.gradient_norm = gn;
  const double g_stop = (opt.exact_hessian ? opt.newton_gradient_tolerance : opt.gradient_tolerance) * std::max(g_ref, gn);
  if (const char* why = descend_detail::stationary(E, E_zero, gn, g_stop)) {
    R.stop_reason = why;
    R.evaluations = S.evaluations;
    return R;
  }
  if (n == 0) {
    R.stop_reason = "fully constrained";
    return R;
  }

  // The factorization is a preconditioner: it is refreshed only when the conjugate
  // gradients on the current system need more than kMaxPcg iterations, so most steps
  // cost a few triangular solves instead of a factorization (on the 36k plate: one
  // factorization 140 ms, one solve 5 ms).
  constexpr int kMaxPcg = 8;
  constexpr double kPcgTolerance = 1e-3;
  DefiniteCholesky ldlt(kSupernodalSwitch);
  ldlt.analyzePattern(H);
  bool factored = false, refactor = true;
  Eigen::SparseMatrix<double> A = H;  // H + mu D, same pattern
  std::vector<int> diag_pos(n);
  for (int r = 0; r < n; ++r) diag_pos[r] = pos(r, r);
  double mu = 1e-3, nu = 2;
  Eigen::VectorXd gt, d, Hd, Xt, rr, zz, pp, Ap;
  R.stop_reason = "iteration cap";
  bool relinearize = true;
  // Gauss-Newton steps while they still gain much (their model is definite, so each costs
  // about one CG solve on a stale factorization), Newton steps from the first step that
  // lowers E by less than kNewtonFrom of it: the linear tail.
  constexpr double kNewtonFrom = 1e-4;
  bool newton = false;
  // A step not taken (its model predicted badly, or A was indefinite): the trust region
  // shrinks, mu growing to at least `floor`; false once mu is past any use.
  auto shrink_trust_region = [&](double floor) {
    refactor = true;  // the factorization of the old A preconditions the new one badly
    mu = std::max(mu * nu, floor);
    nu *= 2;
    return mu <= 1e12;
  };
  for (int k = 0; k < opt.max_iterations;) {
    if (relinearize) {
      linearize(R.X);
      assemble();
      for (int r = 0; r < n; ++r) Hdiag_gn[r] = H.valuePtr()[diag_pos[r]];
      if (newton) add_second_order(R.X);
      tangent_gradient(g, gt);
      relinearize = false;
    }
    // A = H + mu D, D the Gauss-Newton diagonal (+ a tiny shift: H is only semi-definite
    // where a facet has no pair).
    double mean_diag = 0;
    for (int r = 0; r < n; ++r) mean_diag += Hdiag_gn[r];
    mean_diag /= n;
    std::copy_n(H.valuePtr(), H.nonZeros(), A.valuePtr());
    for (int r = 0; r < n; ++r) A.valuePtr()[diag_pos[r]] += mu * Hdiag_gn[r] + 1e-9 * mean_diag;
    auto factor = [&]() {
      ldlt.factorize(A);
      // With the second-order term A can be indefinite: such a factorization is no
      // trust-region step (it may head for a saddle), so mu grows until A is definite.
      factored = ldlt.info() == Eigen::Success && (!newton || ldlt.positive_definite());
      refactor = false;
      ++R.factorizations;
    };
    if (refactor || !factored) factor();
    if (!factored) {
      mu = std::max(mu * 10, 1e-2);
      refactor = true;
      if (mu > 1e12) { R.stop_reason = "line search failed"; break; }
      continue;
    }
    // A d = -g by conjugate gradients preconditioned with the last factorization.
    d.setZero(n);
    rr = -gt;
    const double r0 = rr.norm();
    int it_cg = 0;
    bool indefinite = false;  // the second-order term left A indefinite: mu must grow
    for (int pass = 0; pass < 2; ++pass) {
      zz = ldlt.solve(rr);
      pp = zz;
      double rz = rr.dot(zz);
      if (!(rz > 0)) { indefinite = true; break; }
      for (it_cg = 0; it_cg < kMaxPcg && rr.norm() > kPcgTolerance * r0; ++it_cg) {
        Ap = A.selfadjointView<Eigen::Lower>() * pp;
        const double pAp = pp.dot(Ap);
        if (!(pAp > 0)) { indefinite = true; break; }
        const double alpha = rz / pAp;
        d += alpha * pp;
        rr -= alpha * Ap;
        zz = ldlt.solve(rr);
        const double rz1 = rr.dot(zz);
        if (!(rz1 > 0) && rr.norm() > kPcgTolerance * r0) { indefinite = true; break; }
        pp = zz + (rz1 / rz) * pp;
        rz = rz1;
      }
      R.cg_iterations += it_cg;
      if (indefinite) break;
      if (rr.norm() <= kPcgTolerance * r0 || pass == 1) break;
      factor();  // the stale factorization no longer preconditions well: refresh it
      if (!factored) break;
      d.setZero(n);
      rr = -gt;
    }
    if (!factored) { refactor = true; continue; }
    if (indefinite) {
      if (!shrink_trust_region(1e-3)) { R.stop_reason = "line search failed"; break; }
      continue;
    }
    // Predicted decrease of the Gauss-Newton model: -(g.d + d.H d / 2).
    Hd = H.selfadjointView<Eigen::Lower>() * d;
    const double pred = -(gt.dot(d) + 0.5 * d.dot(Hd));
    // Trial point: every free slot moved along its tangent and normalized.
    Xt = R.X;
    for (int s : P.free_slots) {
      if (held[s / slots]) continue;
      const double* u = U.data() + static_cast<std::size_t>(s) * dim * td;
      auto x = Xt.segment(dim * s, dim);
      for (int kk = 0; kk < td; ++kk)
        for (int c2 = 0; c2 < dim; ++c2) x[c2] += d[col[s] + kk] * u[kk * dim + c2];
      x.normalize();
    }
    if (active.hold_new_degenerate(Xt, R)) {  // the held facets leave the unknowns: again from the same field
      E = gradient(R.X, g);
      gn = g.norm();
      relinearize = refactor = true;
      continue;
    }
    const double Et = S(Xt, nullptr);
    const double rho = pred > 0 && std::isfinite(Et) ? (E - Et) / pred : -1;
    if (!(rho > 0) || !std::isfinite(Et)) {
      if (!shrink_trust_region(0)) { R.stop_reason = "line search failed"; break; }
      continue;
    }
    mu *= std::max(1.0 / 3, 1 - std::pow(2 * rho - 1, 3));
    mu = std::max(mu, 1e-12);
    nu = 2;
    R.X.swap(Xt);
    const double E_before = E;
    E = gradient(R.X, g);
    gn = g.norm();
    relinearize = true;
    if (opt.exact_hessian && !newton && E_before - E <= kNewtonFrom * E) {
      newton = true;
      refactor = true;
    }
    ++k;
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
