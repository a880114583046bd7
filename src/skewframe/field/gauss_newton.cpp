// Gauss-Newton diffusion steps for the MBO scheme of Desobry et al. (Eq. 6), matrix-free
// preconditioned conjugate gradients; see gauss_newton.h. Written by hand: the operator
// is a block graph Laplacian built from per-facet Jacobians that no sparse library
// forms without assembling it, and assembling it each step costs more than the solve.
#include "skewframe/field/gauss_newton.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "skewframe/core/errors.h"

namespace skewframe {

namespace {

// Loops over fewer items than this run on the calling thread alone: waking the team for
// a few microseconds of work costs more than it saves, and far more when the cores are
// busy with other processes (idle OpenMP threads spin). Results do not depend on it.
constexpr int kParallelMin = 20000;

// Sum of f(k) for k in [0, n), over 64 fixed chunks added in order: the result does not
// depend on the number of threads.
template <class F>
double chunked_sum(int n, F&& f) {
  constexpr int kChunks = 64;
  double part[kChunks] = {};
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (int c = 0; c < kChunks; ++c) {
    const int lo = static_cast<int>(static_cast<long long>(n) * c / kChunks);
    const int hi = static_cast<int>(static_cast<long long>(n) * (c + 1) / kChunks);
    double s = 0;
    for (int k = lo; k < hi; ++k) s += f(k);
    part[c] = s;
  }
  double s = 0;
  for (double p : part) s += p;
  return s;
}

double dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return chunked_sum(static_cast<int>(a.size()), [&](int k) { return a[k] * b[k]; });
}

}  // namespace

GaussNewtonDiffusion::GaussNewtonDiffusion(SmoothnessModel model, int num_facets, int dim,
                                           const std::vector<int>& free_slots,
                                           const std::vector<int>& boundary_slots, double b)
    : m_(std::move(model)), nf_(num_facets), dim_(dim), K_(m_.coeffs), V_(m_.vars), b_(b) {
  SKEWFRAME_CHECK(K_ > 0 && V_ > 0 && V_ % dim_ == 0 && m_.band_weight.size() == K_);
  free_.setZero(static_cast<Eigen::Index>(nf_) * V_);
  for (int s : free_slots) free_.segment(dim_ * s, dim_).setOnes();
  bnd_.assign(static_cast<std::size_t>(nf_) * (V_ / dim_), 0);
  for (int s : boundary_slots) bnd_[s] = 1;
  std::vector<int> count(nf_ + 1, 0);
  for (const auto& p : m_.pairs) { ++count[p.i + 1]; ++count[p.j + 1]; }
  for (int t = 0; t < nf_; ++t) count[t + 1] += count[t];
  nbr_start_ = count;
  nbr_.resize(2 * m_.pairs.size());
  wsum_.assign(nf_, 0.0);
  std::vector<int> fill(count.begin(), count.end() - 1);
  bool transport = false;
  for (const auto& p : m_.pairs) transport = transport || (p.angle != 0 && !m_.transport_orders.empty());
  for (const auto& p : m_.pairs) {
    nbr_[fill[p.i]++] = {p.i, p.j, p.w, p.angle};
    nbr_[fill[p.j]++] = {p.j, p.i, p.w, -p.angle};
    wsum_[p.i] += p.w;
    wsum_[p.j] += p.w;
  }
  if (transport) {
    SKEWFRAME_CHECK(2 * static_cast<int>(m_.transport_orders.size()) == K_);
    nbr_rot_.resize(nbr_.size() * K_);
    for (std::size_t e = 0; e < nbr_.size(); ++e)
      for (int q = 0; q < K_ / 2; ++q) {
        nbr_rot_[e * K_ + 2 * q] = std::cos(m_.transport_orders[q] * nbr_[e].angle);
        nbr_rot_[e * K_ + 2 * q + 1] = std::sin(m_.transport_orders[q] * nbr_[e].angle);
      }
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
      if (relaxed) S.Pinv_.resize(static_cast<std::size_t>(nf) * V * V);
      grad->setZero(X.size());
    }
#pragma omp parallel for schedule(static) if (nf >= kParallelMin)
    for (int t = 0; t < nf; ++t) {
      S.m_.coefficients(X.data() + static_cast<std::size_t>(t) * V, S.c_.data() + static_cast<std::size_t>(t) * K,
                        g ? S.J_.data() + static_cast<std::size_t>(t) * K * V : nullptr);
    }
    const VecK bw = S.m_.band_weight;
    auto cmap = [&](int t) { return Eigen::Map<const VecK>(S.c_.data() + static_cast<std::size_t>(t) * K); };
    // Per facet: half of its pair terms (each pair is seen from both sides), its E_b and
    // proximal terms; the gradient and the preconditioner block of its variables.
    return chunked_sum(nf, [&](int t) {
      const VecK ct = cmap(t);
      VecK r = VecK::Zero();
      double ft = 0;
      for (int e = S.nbr_start_[t]; e < S.nbr_start_[t + 1]; ++e) {
        const VecK d = ct - seen(S, e, cmap(S.nbr_[e].j));
        r += S.nbr_[e].w * d;
        ft += 0.5 * S.nbr_[e].w * d.dot(bw.cwiseProduct(d));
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
        MatVV D = (2 * S.wsum_[t]) * J.transpose() * bw.asDiagonal() * J;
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
        Eigen::Map<MatVV>(S.Pinv_.data() + static_cast<std::size_t>(t) * V * V) = D.llt().solve(MatVV::Identity());
      }
      return ft;
    });
  }

  static void apply(const GaussNewtonDiffusion& S, const Eigen::VectorXd& X, double tau, const Eigen::VectorXd& v,
                    Eigen::VectorXd& y) {
    const int nf = S.nf_, dim = S.dim_, slots = V / S.dim_;
#pragma omp parallel for schedule(static) if (nf >= kParallelMin)
    for (int t = 0; t < nf; ++t) {
      const Eigen::Map<const MatKV> J(S.J_.data() + static_cast<std::size_t>(t) * K * V);
      Eigen::Map<VecK>(S.u_.data() + static_cast<std::size_t>(t) * K) =
          J * v.segment<V>(static_cast<Eigen::Index>(t) * V).cwiseProduct(S.free_.segment<V>(static_cast<Eigen::Index>(t) * V));
    }
    const VecK bw = S.m_.band_weight;
    auto umap = [&](int t) { return Eigen::Map<const VecK>(S.u_.data() + static_cast<std::size_t>(t) * K); };
#pragma omp parallel for schedule(static) if (nf >= kParallelMin)
    for (int t = 0; t < nf; ++t) {
      const VecK ut = umap(t);
      VecK r = VecK::Zero();
      for (int e = S.nbr_start_[t]; e < S.nbr_start_[t + 1]; ++e) r += S.nbr_[e].w * (ut - seen(S, e, umap(S.nbr_[e].j)));
      const Eigen::Map<const MatKV> J(S.J_.data() + static_cast<std::size_t>(t) * K * V);
      const VecV vt = v.segment<V>(static_cast<Eigen::Index>(t) * V);
      const VecV fr = S.free_.segment<V>(static_cast<Eigen::Index>(t) * V);
      VecV yt = 2 * J.transpose() * bw.cwiseProduct(r) + 2 * tau * vt;
      const VecV x = X.segment<V>(static_cast<Eigen::Index>(t) * V);
      for (int s = 0; s < slots; ++s) {
        if (!S.bnd_[static_cast<std::size_t>(t) * slots + s]) continue;
        const auto xs = x.segment(dim * s, dim);
        yt.segment(dim * s, dim) += (8 * S.b_ * xs.dot(vt.segment(dim * s, dim))) * xs;
      }
      for (int a = 0; a < V; ++a) {
        if (fr[a] == 0) yt[a] = vt[a];  // fixed entries: identity rows (their step is 0)
      }
      y.segment<V>(static_cast<Eigen::Index>(t) * V) = yt;
    }
  }

  static void precondition(const GaussNewtonDiffusion& S, const Eigen::VectorXd& in, Eigen::VectorXd& out) {
    out.resize(in.size());
#pragma omp parallel for schedule(static) if (S.nf_ >= kParallelMin)
    for (int t = 0; t < S.nf_; ++t) {
      const Eigen::Map<const MatVV> P(S.Pinv_.data() + static_cast<std::size_t>(t) * V * V);
      out.segment<V>(static_cast<Eigen::Index>(t) * V) = P * in.segment<V>(static_cast<Eigen::Index>(t) * V);
    }
  }
};

double GaussNewtonDiffusion::evaluate(const Eigen::VectorXd& X, const Eigen::VectorXd& Xn, double tau,
                                      Eigen::VectorXd* grad) const {
  if (K_ == 4 && V_ == 4) return GnKernels<4, 4>::evaluate(*this, X, Xn, tau, grad);
  if (K_ == 14 && V_ == 9) return GnKernels<14, 9>::evaluate(*this, X, Xn, tau, grad);
  throw std::logic_error("Gauss-Newton: unsupported coefficient layout");
}

void GaussNewtonDiffusion::apply(const Eigen::VectorXd& X, double tau, const Eigen::VectorXd& v,
                                 Eigen::VectorXd& y) const {
  if (K_ == 4 && V_ == 4) return GnKernels<4, 4>::apply(*this, X, tau, v, y);
  return GnKernels<14, 9>::apply(*this, X, tau, v, y);
}

void GaussNewtonDiffusion::precondition(const Eigen::VectorXd& in, Eigen::VectorXd& out) const {
  if (K_ == 4 && V_ == 4) return GnKernels<4, 4>::precondition(*this, in, out);
  return GnKernels<14, 9>::precondition(*this, in, out);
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
  Eigen::VectorXd g, d, r, z, p, q;
  int cg_total = 0;
  for (int step = 0; step < opt.max_steps; ++step) {
    const double f = evaluate(X, Xn, tau, &g);
    if (!std::isfinite(f)) throw NumericalError("Gauss-Newton: the diffusion energy is not finite");
    const double gnorm2 = dot(g, g);
    if (gnorm2 == 0) break;
    // Preconditioned CG on H d = -g from d = 0.
    d.setZero(X.size());
    r = -g;
    precondition(r, z);
    p = z;
    double rz = dot(r, z);
    const double stop = opt.cg_tolerance * opt.cg_tolerance * gnorm2;
    q.resize(X.size());
    for (int it = 0; it < opt.cg_max_iterations; ++it) {
      apply(X, tau, p, q);
      const double pq = dot(p, q);
      if (!(pq > 0)) break;  // H is SPD; round-off only
      const double alpha = rz / pq;
      d += alpha * p;
      r -= alpha * q;
      ++cg_total;
      if (dot(r, r) <= stop) break;
      precondition(r, z);
      const double rz_new = dot(r, z);
      p = z + (rz_new / rz) * p;
      rz = rz_new;
    }
    d = d.cwiseProduct(free_);
    const double slope = dot(g, d);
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
    if (!accepted) break;
    X = std::move(Xt);
    if (a == 1 && -slope <= 1e-12 * (1 + std::abs(f))) break;
  }
  return cg_total;
}

}  // namespace skewframe
