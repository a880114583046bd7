// Gauss-Newton diffusion steps for the MBO scheme of Desobry et al. (Eq. 6), matrix-free
// preconditioned conjugate gradients; see gauss_newton.h. Written by hand: the operator
// is a block graph Laplacian built from per-facet Jacobians that no sparse library
// forms without assembling it, and assembling it each step costs more than the solve.
#include "skewframe/field/gauss_newton.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "skewframe/core/chunked_sum.h"
#include "skewframe/core/errors.h"

namespace skewframe {

namespace {

// The per-facet loops run on the OpenMP team only when the problem holds at least
// this many Jacobian entries (facets x K x V): below it the fork-join costs more than
// the second core gives. 3D (126 per tet), the optimize phase of whole runs with these
// loops on one core / on two: the bracket at 913 tets 0.214 / 0.183 s, at 2.6k 0.79 /
// 0.68 s, the 5k twisted bar 1.12 / 0.98 s, the 13k notched block 9.54 / 7.84 s. 2D (16
// per facet), the same measure: 1.6k triangles 0.084 / 0.073 s, the 5.9k demo plate
// 0.304 / 0.223 s, the 10k plate 0.517 / 0.360 s, its bend 0.801 / 0.516 s, the 36k
// plate 2.38 / 1.76 s, the 100k plate 10.3 / 7.5 s. (The threshold was 2.5M entries,
// 156k triangles, from a micro-benchmark of one Gauss-Newton step,
// BM_GaussNewtonStep2D, where two threads were slower at 35k.) 2D stays serial under
// about 3k triangles, where the gain is a few ms and two runs sharing the two cores
// (the test suite) would make the threads wait for each other. Results do not depend
// on it (the same energies and iteration counts in every run above; field.txt of the
// 36k plate is byte-identical serial and on two threads).
constexpr long long kParallelWork2D = 50000;
constexpr long long kParallelWork3D = 100000;

// Loops and sums run over the fixed blocks of core/chunked_sum.h, statically scheduled:
// results do not depend on the number of threads. The conjugate-gradient passes use
// the same blocks of facets: every pass gives a thread the same facets, so each
// thread's slice of every vector stays in its own core's cache (serial vector updates
// between parallel kernels moved the data between cores and made two threads slower
// than one).

// The inverse of a small SPD matrix from its Cholesky factor L, in plain loops:
// A^-1 = L^-T L^-1. Written by hand because Eigen's LLT::solve against a matrix and its
// products at 9 x 9 take the generic blocked paths (GEMM and TRSM with packing), which
// cost more than the arithmetic: with them the block-Jacobi setup was about 10% of a 3D
// run (perf, the 13k notched block).
template <int N>
Eigen::Matrix<double, N, N> spd_inverse(const Eigen::Matrix<double, N, N>& A) {
  Eigen::Matrix<double, N, N> L = Eigen::Matrix<double, N, N>::Zero(), W = Eigen::Matrix<double, N, N>::Zero();
  for (int j = 0; j < N; ++j) {
    double s = A(j, j);
    for (int k = 0; k < j; ++k) s -= L(j, k) * L(j, k);
    L(j, j) = std::sqrt(s);
    for (int i = j + 1; i < N; ++i) {
      double v = A(i, j);
      for (int k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v / L(j, j);
    }
  }
  for (int j = 0; j < N; ++j) {  // W = L^-1, lower triangular, column by column
    W(j, j) = 1 / L(j, j);
    for (int i = j + 1; i < N; ++i) {
      double v = 0;
      for (int k = j; k < i; ++k) v -= L(i, k) * W(k, j);
      W(i, j) = v / L(i, i);
    }
  }
  return W.transpose().lazyProduct(W);
}

double dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b, bool parallel) {
  return chunked_sum(static_cast<int>(a.size()), parallel, [&](int k) { return a[k] * b[k]; });
}

}  // namespace

GaussNewtonDiffusion::GaussNewtonDiffusion(SmoothnessModel model, int num_facets, int dim,
                                           const std::vector<int>& free_slots,
                                           const std::vector<int>& boundary_slots, double b,
                                           ParallelLoops loops)
    : m_(std::move(model)), nf_(num_facets), dim_(dim), K_(m_.coeffs), V_(m_.vars), b_(b),
      parallel_(loops == ParallelLoops::Always ||
                (loops == ParallelLoops::Auto &&
                 static_cast<long long>(nf_) * K_ * V_ >= (V_ > 4 ? kParallelWork3D : kParallelWork2D))) {
  SKEWFRAME_CHECK(K_ > 0 && V_ > 0 && V_ % dim_ == 0 && m_.band_weight.size() == K_);
  free_.setZero(static_cast<Eigen::Index>(nf_) * V_);
  for (int s : free_slots) free_.segment(dim_ * s, dim_).setOnes();
  bnd_.assign(static_cast<std::size_t>(nf_) * (V_ / dim_), 0);
  for (int s : boundary_slots) bnd_[s] = 1;
  std::vector<int> count(nf_ + 1, 0);
  for (const auto& p : m_.pairs) { ++count[p.i + 1]; ++count[p.j + 1]; }
  for (int t = 0; t < nf_; ++t) count[t + 1] += count[t];
  nbr_start_ = count;
  const std::size_t entries = 2 * m_.pairs.size();
  nbr_j_.resize(entries);
  nbr_w_.resize(entries);
  std::vector<double> angle(entries);  // the entry's connection angle seen from its facet
  wsum_.assign(nf_, 0.0);
  std::vector<int> fill(count.begin(), count.end() - 1);
  bool transport = false;
  for (const auto& p : m_.pairs) transport = transport || (p.angle != 0 && !m_.transport_orders.empty());
  for (const auto& p : m_.pairs) {
    const int a = fill[p.i]++, b = fill[p.j]++;
    nbr_j_[a] = p.j;
    nbr_w_[a] = p.w;
    angle[a] = p.angle;
    nbr_j_[b] = p.i;
    nbr_w_[b] = p.w;
    angle[b] = -p.angle;
    wsum_[p.i] += p.w;
    wsum_[p.j] += p.w;
  }
  nbr_turn_start_.assign(nbr_start_.begin() + 1, nbr_start_.end());
  if (transport) {
    SKEWFRAME_CHECK(2 * static_cast<int>(m_.transport_orders.size()) == K_);
    // Per facet, the entries that turn (angle != 0) after those that do not, so the
    // kernels transport only those (a surface's bases are chosen so that most pairs do
    // not turn: TriMesh2D, finish_surface).
    std::vector<std::tuple<int, double, double>> turning;  // (neighbour, weight, angle), reused
    for (int t = 0; t < nf_; ++t) {
      int w = nbr_start_[t];
      turning.clear();
      for (int e = nbr_start_[t]; e < nbr_start_[t + 1]; ++e) {
        if (angle[e] != 0) {
          turning.emplace_back(nbr_j_[e], nbr_w_[e], angle[e]);
          continue;
        }
        nbr_j_[w] = nbr_j_[e];
        nbr_w_[w] = nbr_w_[e];
        angle[w++] = 0;
      }
      nbr_turn_start_[t] = w;
      for (const auto& [j, pw, a] : turning) {
        nbr_j_[w] = j;
        nbr_w_[w] = pw;
        angle[w++] = a;
      }
    }
    nbr_rot_.resize(entries * K_);
    for (std::size_t e = 0; e < entries; ++e)
      for (int q = 0; q < K_ / 2; ++q) {
        nbr_rot_[e * K_ + 2 * q] = std::cos(m_.transport_orders[q] * angle[e]);
        nbr_rot_[e * K_ + 2 * q + 1] = std::sin(m_.transport_orders[q] * angle[e]);
      }
  }
  plain_.assign(nf_, 1);
  const int slots = V_ / dim_;
  for (int t = 0; t < nf_; ++t) {
    for (int a = 0; a < V_; ++a) plain_[t] &= free_[static_cast<Eigen::Index>(t) * V_ + a] != 0;
    for (int s = 0; s < slots; ++s) plain_[t] &= !bnd_[static_cast<std::size_t>(t) * slots + s];
  }
  c_.resize(static_cast<std::size_t>(nf_) * K_);
  u_.resize(static_cast<std::size_t>(nf_) * K_);
}

// The per-facet kernels with fixed sizes (2D: K = V = 4; 3D: K = 14, V = 9).
template <int K, int V>
struct GnKernels {
  using VecK = Eigen::Matrix<double, K, 1>;
  using VecV = Eigen::Matrix<double, V, 1>;
  using MatKV = Eigen::Matrix<double, K, V>;
  using MatVV = Eigen::Matrix<double, V, V>;

  // Neighbour entry e's coefficients c in its facet's tangent basis (curved surfaces:
  // each pair turned by e^{-i k t}; unchanged when nothing is transported).
  template <class C>
  static VecK seen(const GaussNewtonDiffusion& S, int e, const C& c) {
    if (S.nbr_rot_.empty()) return c;
    const double* r = S.nbr_rot_.data() + static_cast<std::size_t>(e) * K;
    VecK out;
    for (int q = 0; q < K / 2; ++q) {
      out[2 * q] = c[2 * q] * r[2 * q] + c[2 * q + 1] * r[2 * q + 1];
      out[2 * q + 1] = c[2 * q + 1] * r[2 * q] - c[2 * q] * r[2 * q + 1];
    }
    return out;
  }

  // relaxed: the diffusion objective (E_s + b E_b + tau |x - xn|^2, with the
  // preconditioner blocks); otherwise E_s alone (Xn and tau unused).
  static double evaluate(const GaussNewtonDiffusion& S, const Eigen::VectorXd& X, const Eigen::VectorXd& Xn,
                         double tau, Eigen::VectorXd* grad, bool relaxed = true) {
    const int nf = S.nf_, dim = S.dim_, slots = V / S.dim_;
    const bool g = grad != nullptr;
    if (g) {
      S.J_.resize(static_cast<std::size_t>(nf) * K * V);
      if (relaxed) {
        S.Pf_.resize(static_cast<std::size_t>(nf) * V * V);
        S.Jf_.resize(static_cast<std::size_t>(nf) * K * V);
      }
      grad->setZero(X.size());
    }
#pragma omp parallel for schedule(static) if (S.parallel_)
    for (int t = 0; t < nf; ++t) {
      S.m_.coefficients(X.data() + static_cast<std::size_t>(t) * V, S.c_.data() + static_cast<std::size_t>(t) * K,
                        g ? S.J_.data() + static_cast<std::size_t>(t) * K * V : nullptr);
    }
    const VecK bw = S.m_.band_weight;
    auto cmap = [&](int t) { return Eigen::Map<const VecK>(S.c_.data() + static_cast<std::size_t>(t) * K); };
    // Per facet: half of its pair terms (each pair is seen from both sides), its E_b and
    // proximal terms; the gradient and the preconditioner block of its variables.
    return chunked_sum(nf, S.parallel_, [&](int t) {
      const VecK ct = cmap(t);
      VecK r = VecK::Zero();
      double ft = 0;
      const int e0 = S.nbr_start_[t], et = S.nbr_turn_start_[t], e1 = S.nbr_start_[t + 1];
      for (int e = e0; e < et; ++e) {
        const VecK d = ct - cmap(S.nbr_j_[e]);
        r += S.nbr_w_[e] * d;
        ft += 0.5 * S.nbr_w_[e] * d.dot(bw.cwiseProduct(d));
      }
      for (int e = et; e < e1; ++e) {
        const VecK d = ct - seen(S, e, cmap(S.nbr_j_[e]));
        r += S.nbr_w_[e] * d;
        ft += 0.5 * S.nbr_w_[e] * d.dot(bw.cwiseProduct(d));
      }
      const VecV fr = S.free_.segment<V>(static_cast<Eigen::Index>(t) * V);
      if (!relaxed) {
        if (g) {
          const Eigen::Map<const MatKV> J(S.J_.data() + static_cast<std::size_t>(t) * K * V);
          grad->segment<V>(static_cast<Eigen::Index>(t) * V) = (2 * J.transpose() * bw.cwiseProduct(r)).cwiseProduct(fr);
        }
        return ft;
      }
      const VecV x = X.segment<V>(static_cast<Eigen::Index>(t) * V);
      const VecV xn = Xn.segment<V>(static_cast<Eigen::Index>(t) * V);
      ft += tau * (x - xn).cwiseProduct(fr).squaredNorm();
      for (int s = 0; s < slots; ++s) {
        if (!S.bnd_[static_cast<std::size_t>(t) * slots + s]) continue;
        const double rb = x.segment(dim * s, dim).squaredNorm() - 1;
        ft += S.b_ * rb * rb;
      }
      if (g) {
        const Eigen::Map<const MatKV> J(S.J_.data() + static_cast<std::size_t>(t) * K * V);
        VecV gt = 2 * J.transpose() * bw.cwiseProduct(r) + 2 * tau * (x - xn);
        const MatKV BJ = bw.asDiagonal() * J;
        MatVV D = (2 * S.wsum_[t]) * J.transpose().lazyProduct(BJ);
        D.diagonal().array() += 2 * tau;
        for (int s = 0; s < slots; ++s) {
          if (!S.bnd_[static_cast<std::size_t>(t) * slots + s]) continue;
          const auto xs = x.segment(dim * s, dim);
          const double rb = xs.squaredNorm() - 1;
          gt.segment(dim * s, dim) += 4 * S.b_ * rb * xs;
          D.block(dim * s, dim * s, dim, dim) += 8 * S.b_ * xs * xs.transpose();
        }
        for (int a = 0; a < V; ++a) {
          if (fr[a] != 0) continue;
          gt[a] = 0;
          D.row(a).setZero();
          D.col(a).setZero();
          D(a, a) = 1;
        }
        grad->segment<V>(static_cast<Eigen::Index>(t) * V) = gt;
        // D is SPD (the 2 tau shift); 4 x 4: Eigen's closed-form inverse, else
        // spd_inverse (the LLT's solve against the identity takes the generic
        // triangular-solve path).
        MatVV Dinv;
        if constexpr (V == 4) Dinv = D.inverse();
        else Dinv = spd_inverse(D);
        Eigen::Map<Eigen::Matrix<float, V, V>>(S.Pf_.data() + static_cast<std::size_t>(t) * V * V) =
            Dinv.template cast<float>();
        Eigen::Map<Eigen::Matrix<float, K, V>>(S.Jf_.data() + static_cast<std::size_t>(t) * K * V) =
            Eigen::Map<const MatKV>(S.J_.data() + static_cast<std::size_t>(t) * K * V).template cast<float>();
      }
      return ft;
    });
  }

  // Preconditioned CG on H d = -g from d = 0, or from c d0 when d0 (the warm start) is
  // given (H at the linearization of the last evaluate with gradient), in three fused
  // passes per iteration over the facet blocks:
  //   1. p = z + beta p and u = J p (the coefficient change of every facet);
  //   2. q = H p and the partial sums of p.q;
  //   3. d += alpha p, r -= alpha q, z = P r and the partial sums of r.r and r.z.
  // H and the block-Jacobi P are applied from float copies of the Jacobians and of the
  // preconditioner blocks (half the memory traffic; the step is an inexact Newton step
  // stopped at cg_tolerance, far above float round-off). Returns the iterations done.
  static int cg(const GaussNewtonDiffusion& S, const Eigen::VectorXd& X, double tau, const Eigen::VectorXd& g,
                const GaussNewtonOptions& opt, Eigen::VectorXd& d, const Eigen::VectorXd* d0) {
    using MatKVf = Eigen::Matrix<float, K, V>;
    using MatVVf = Eigen::Matrix<float, V, V>;
    const int nf = S.nf_, dim = S.dim_, slots = V / S.dim_;
    const std::size_t n = static_cast<std::size_t>(nf) * V;
    d.setZero(static_cast<Eigen::Index>(n));
    S.r_.resize(n);
    S.z_.resize(n);
    S.p_.resize(n);
    S.q_.resize(n);
    double* const r = S.r_.data();
    double* const z = S.z_.data();
    double* const p = S.p_.data();
    double* const q = S.q_.data();
    const double* const fr = S.free_.data();
    const VecK bw = S.m_.band_weight;
    const bool par = S.parallel_;
    const int* const nj = S.nbr_j_.data();
    const double* const nw = S.nbr_w_.data();
    double part_a[kChunks], part_b[kChunks];
    auto Jf = [&](int t) { return Eigen::Map<const MatKVf>(S.Jf_.data() + static_cast<std::size_t>(t) * K * V); };
    auto Pf = [&](int t) { return Eigen::Map<const MatVVf>(S.Pf_.data() + static_cast<std::size_t>(t) * V * V); };
    auto vec = [](double* a, int t) { return Eigen::Map<VecV>(a + static_cast<std::size_t>(t) * V); };
    auto umap = [&](int t) { return Eigen::Map<VecK>(S.u_.data() + static_cast<std::size_t>(t) * K); };
    auto sum_parts = [](const double* parts) {
      double s = 0;
      for (int c = 0; c < kChunks; ++c) s += parts[c];
      return s;
    };
    // u = J p of facet t (its free entries).
    auto j_times = [&](int t, const VecV& pt) {
      if (S.plain_[t]) umap(t) = Jf(t).template cast<double>() * pt;
      else umap(t) = Jf(t).template cast<double>() * pt.cwiseProduct(Eigen::Map<const VecV>(fr + static_cast<std::size_t>(t) * V));
    };
    // (H p)_t from u = J p (every facet's) and p_t.
    auto h_times = [&](int t, const VecV& pt) -> VecV {
      const VecK ut = umap(t);
      VecK rr = VecK::Zero();
      const int e0 = S.nbr_start_[t], et = S.nbr_turn_start_[t], e1 = S.nbr_start_[t + 1];
      for (int e = e0; e < et; ++e) rr += nw[e] * (ut - umap(nj[e]));
      for (int e = et; e < e1; ++e) rr += nw[e] * (ut - seen(S, e, umap(nj[e])));
      VecV qt = 2 * Jf(t).template cast<double>().transpose() * bw.cwiseProduct(rr) + 2 * tau * pt;
      if (!S.plain_[t]) {
        const Eigen::Map<const VecV> frt(fr + static_cast<std::size_t>(t) * V);
        const VecV x = X.segment<V>(static_cast<Eigen::Index>(t) * V);
        for (int s = 0; s < slots; ++s) {
          if (!S.bnd_[static_cast<std::size_t>(t) * slots + s]) continue;
          const auto xs = x.segment(dim * s, dim);
          qt.segment(dim * s, dim) += (8 * S.b_ * xs.dot(pt.segment(dim * s, dim))) * xs;
        }
        for (int a = 0; a < V; ++a) {
          if (frt[a] == 0) qt[a] = pt[a];  // fixed entries: identity rows (their step is 0)
        }
      }
      return qt;
    };
    // The warm start (GaussNewtonOptions::warm_start): d = c d0, c minimizing the
    // quadratic model along d0 (c = -g.d0 / d0.H d0), so the model is never higher than
    // at d = 0; the residual is then r = -g - c H d0. Without it (or where d0 is no
    // descent direction of the model) d = 0 and r = -g.
    double c0 = 0;
    if (d0 && d0->size() == static_cast<Eigen::Index>(n)) {
#pragma omp parallel for schedule(static) if (par)
      for (int c = 0; c < kChunks; ++c) {
        for (int t = chunk_begin(nf, c); t < chunk_begin(nf, c + 1); ++t) {
          const VecV pt = d0->segment<V>(static_cast<Eigen::Index>(t) * V);  // 0 on fixed entries (solve)
          vec(p, t) = pt;
          j_times(t, pt);
        }
      }
#pragma omp parallel for schedule(static) if (par)
      for (int c = 0; c < kChunks; ++c) {
        double pq = 0, gp = 0;
        for (int t = chunk_begin(nf, c); t < chunk_begin(nf, c + 1); ++t) {
          const VecV pt = vec(p, t);
          const VecV qt = h_times(t, pt);
          vec(q, t) = qt;
          pq += pt.dot(qt);
          gp += g.segment<V>(static_cast<Eigen::Index>(t) * V).dot(pt);
        }
        part_a[c] = pq;
        part_b[c] = gp;
      }
      const double pq = sum_parts(part_a), gp = sum_parts(part_b);
      if (pq > 0 && gp < 0) c0 = -gp / pq;
    }
    // r = -g - c0 H d0, d = c0 d0, z = P r, r.z, r.r and g.g.
    double part_c[kChunks];
#pragma omp parallel for schedule(static) if (par)
    for (int c = 0; c < kChunks; ++c) {
      double rz = 0, gg = 0, rr = 0;
      for (int t = chunk_begin(nf, c); t < chunk_begin(nf, c + 1); ++t) {
        VecV rt = -g.segment<V>(static_cast<Eigen::Index>(t) * V);
        gg += rt.squaredNorm();
        if (c0 != 0) {
          rt -= c0 * vec(q, t);
          d.segment<V>(static_cast<Eigen::Index>(t) * V) = c0 * vec(p, t);
          rr += rt.squaredNorm();
        }
        vec(r, t) = rt;
        const VecV zt = Pf(t).template cast<double>() * rt;
        vec(z, t) = zt;
        rz += rt.dot(zt);
      }
      part_a[c] = rz;
      part_b[c] = gg;
      part_c[c] = rr;
    }
    double rz = sum_parts(part_a);
    const double stop = opt.cg_tolerance * opt.cg_tolerance * sum_parts(part_b);
    if (c0 != 0 && sum_parts(part_c) <= stop) return 0;  // the warm start already meets the tolerance
    double beta = 0;
    int it = 0;
    while (it < opt.cg_max_iterations) {
      // Pass 1: p = z + beta p, u = J p on the free entries.
#pragma omp parallel for schedule(static) if (par)
      for (int c = 0; c < kChunks; ++c) {
        for (int t = chunk_begin(nf, c); t < chunk_begin(nf, c + 1); ++t) {
          VecV pt = vec(z, t);
          if (it > 0) pt += beta * vec(p, t);
          vec(p, t) = pt;
          j_times(t, pt);
        }
      }
      // Pass 2: q = H p, p.q.
#pragma omp parallel for schedule(static) if (par)
      for (int c = 0; c < kChunks; ++c) {
        double pq = 0;
        for (int t = chunk_begin(nf, c); t < chunk_begin(nf, c + 1); ++t) {
          const VecV pt = vec(p, t);
          const VecV qt = h_times(t, pt);
          vec(q, t) = qt;
          pq += pt.dot(qt);
        }
        part_a[c] = pq;
      }
      const double pq = sum_parts(part_a);
      if (!(pq > 0)) break;  // H is SPD; round-off only
      const double alpha = rz / pq;
      // Pass 3: d += alpha p, r -= alpha q, z = P r, r.r and r.z.
#pragma omp parallel for schedule(static) if (par)
      for (int c = 0; c < kChunks; ++c) {
        double rr = 0, rzc = 0;
        for (int t = chunk_begin(nf, c); t < chunk_begin(nf, c + 1); ++t) {
          d.segment<V>(static_cast<Eigen::Index>(t) * V) += alpha * vec(p, t);
          const VecV rt = vec(r, t) - alpha * vec(q, t);
          vec(r, t) = rt;
          const VecV zt = Pf(t).template cast<double>() * rt;
          vec(z, t) = zt;
          rr += rt.squaredNorm();
          rzc += rt.dot(zt);
        }
        part_a[c] = rr;
        part_b[c] = rzc;
      }
      ++it;
      if (sum_parts(part_a) <= stop) break;
      const double rz_new = sum_parts(part_b);
      beta = rz_new / rz;
      rz = rz_new;
    }
    return it;
  }

};

double GaussNewtonDiffusion::evaluate(const Eigen::VectorXd& X, const Eigen::VectorXd& Xn, double tau,
                                      Eigen::VectorXd* grad) const {
  if (K_ == 4 && V_ == 4) return GnKernels<4, 4>::evaluate(*this, X, Xn, tau, grad);
  if (K_ == 14 && V_ == 9) return GnKernels<14, 9>::evaluate(*this, X, Xn, tau, grad);
  throw std::logic_error("Gauss-Newton: unsupported coefficient layout");
}

int GaussNewtonDiffusion::cg(const Eigen::VectorXd& X, double tau, const Eigen::VectorXd& g,
                             const GaussNewtonOptions& opt, Eigen::VectorXd& d) const {
  const Eigen::VectorXd* d0 = opt.warm_start && d_prev_.size() == g.size() ? &d_prev_ : nullptr;
  if (K_ == 4 && V_ == 4) return GnKernels<4, 4>::cg(*this, X, tau, g, opt, d, d0);
  return GnKernels<14, 9>::cg(*this, X, tau, g, opt, d, d0);
}

double GaussNewtonDiffusion::smoothness(const Eigen::VectorXd& X, Eigen::VectorXd* grad) const {
  if (K_ == 4 && V_ == 4) return GnKernels<4, 4>::evaluate(*this, X, X, 0, grad, false);
  if (K_ == 14 && V_ == 9) return GnKernels<14, 9>::evaluate(*this, X, X, 0, grad, false);
  throw std::logic_error("Gauss-Newton: unsupported coefficient layout");
}

double GaussNewtonDiffusion::objective(const Eigen::VectorXd& X, const Eigen::VectorXd& Xn, double tau) const {
  return evaluate(X, Xn, tau, nullptr);
}

int GaussNewtonDiffusion::solve(Eigen::VectorXd& X, double tau, const GaussNewtonOptions& opt) const {
  SKEWFRAME_CHECK(X.size() == static_cast<Eigen::Index>(nf_) * V_);
  const Eigen::VectorXd Xn = X;
  Eigen::VectorXd g, d;
  int cg_total = 0;
  for (int step = 0; step < opt.max_steps; ++step) {
    const double f = evaluate(X, Xn, tau, &g);
    if (!std::isfinite(f)) throw NumericalError("Gauss-Newton: the diffusion energy is not finite");
    if (dot(g, g, parallel_) == 0) break;
    cg_total += cg(X, tau, g, opt, d);
    d = d.cwiseProduct(free_);
    const double slope = dot(g, d, parallel_);
    if (!(slope < 0)) break;
    // Backtracking line search on the true diffusion objective.
    double a = 1;
    bool accepted = false, all_nonfinite = true;
    Eigen::VectorXd Xt;
    for (int ls = 0; ls < 12; ++ls, a *= 0.5) {
      Xt = X + a * d;
      const double ft = evaluate(Xt, Xn, tau, nullptr);
      all_nonfinite = all_nonfinite && !std::isfinite(ft);
      if (std::isfinite(ft) && ft <= f + 1e-4 * a * slope) { accepted = true; break; }
    }
    if (all_nonfinite) throw NumericalError("Gauss-Newton: the diffusion energy is not finite near the current field");
    if (!accepted) { d_prev_.resize(0); break; }
    if (opt.warm_start) d_prev_ = a * d;
    X = std::move(Xt);
    if (a == 1 && -slope <= 1e-12 * (1 + std::abs(f))) break;
  }
  return cg_total;
}

}  // namespace skewframe
