// The 3D PolyVector start (see polyvector_init_3d.h for the formulation and its sources).
#include "skewframe/field/polyvector_init_3d.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "skewframe/core/chunked_sum.h"
#include "skewframe/core/errors.h"

namespace skewframe {

namespace {

constexpr int kN = 28;               // degree-6 monomials in (x, y, z)
constexpr double kCgTolerance = 1e-7;  // relative residual of the normal equations
constexpr int kFitIterations = 60;
constexpr int kFitEarlyIterations = 8;  // then a fit still 2x over the tolerance stops
constexpr double kFitTolerance = 0.15;  // fit residual relative to |f| (Bombieri norm)
const double kDegenerate = deg2rad(kDegenerateFrameDeg);
constexpr int kRetryPasses = 8;  // neighbour-started fits
constexpr int kParallelTets = 2000;  // below this the loops stay on one thread

using Poly6 = Eigen::Matrix<double, kN, 1>;

// Monomials x^a y^b z^c of degree d, in the order a = d..0, b = d-a..0.
struct Monomials {
  std::array<std::vector<std::array<int, 3>>, 7> exps;
  std::array<std::array<std::array<int, 7>, 7>, 7> index{};  // [d][a][b]
  Monomials() {
    for (int d = 0; d <= 6; ++d)
      for (int a = d; a >= 0; --a)
        for (int b = d - a; b >= 0; --b) {
          index[d][a][b] = static_cast<int>(exps[d].size());
          exps[d].push_back({a, b, d - a - b});
        }
  }
  int size(int d) const { return static_cast<int>(exps[d].size()); }
};
const Monomials& monomials() {
  static const Monomials M;
  return M;
}

double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }
double double_factorial(int n) { return n <= 1 ? 1.0 : n * double_factorial(n - 2); }

// Product of a degree-dp and a degree-dq polynomial (coefficient vectors).
Eigen::VectorXd multiply(const Eigen::VectorXd& p, int dp, const Eigen::VectorXd& q, int dq) {
  const Monomials& M = monomials();
  Eigen::VectorXd r = Eigen::VectorXd::Zero(M.size(dp + dq));
  for (int i = 0; i < M.size(dp); ++i) {
    if (p[i] == 0) continue;
    const auto& ei = M.exps[dp][i];
    for (int j = 0; j < M.size(dq); ++j) {
      const auto& ej = M.exps[dq][j];
      r[M.index[dp + dq][ei[0] + ej[0]][ei[1] + ej[1]]] += p[i] * q[j];
    }
  }
  return r;
}

using Poly2 = Eigen::Matrix<double, 6, 1>;
using Poly4 = Eigen::Matrix<double, 15, 1>;

// Index triples (i, j, r) of a product of monomials: degree 2 x 2 -> 4 and 2 x 4 -> 6.
struct ProductTable {
  std::vector<std::array<int, 3>> t22, t24;
  ProductTable() {
    const Monomials& M = monomials();
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        const auto &a = M.exps[2][i], &b = M.exps[2][j];
        t22.push_back({i, j, M.index[4][a[0] + b[0]][a[1] + b[1]]});
      }
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 15; ++j) {
        const auto &a = M.exps[2][i], &b = M.exps[4][j];
        t24.push_back({i, j, M.index[6][a[0] + b[0]][a[1] + b[1]]});
      }
  }
};
const ProductTable& products() {
  static const ProductTable T;
  return T;
}
Poly4 mul22(const Poly2& p, const Poly2& q) {
  Poly4 r = Poly4::Zero();
  for (const auto& e : products().t22) r[e[2]] += p[e[0]] * q[e[1]];
  return r;
}
Poly6 mul24(const Poly2& p, const Poly4& q) {
  Poly6 r = Poly6::Zero();
  for (const auto& e : products().t24) r[e[2]] += p[e[0]] * q[e[1]];
  return r;
}

// <u, s>^2 as a degree-2 polynomial.
Poly2 square_of_linear(const Vec3& u) {
  const Monomials& M = monomials();
  Poly2 q;
  for (int i = 0; i < M.size(2); ++i) {
    const auto& e = M.exps[2][i];
    const double multinomial = 2.0 / (factorial(e[0]) * factorial(e[1]) * factorial(e[2]));
    q[i] = multinomial * std::pow(u[0], e[0]) * std::pow(u[1], e[1]) * std::pow(u[2], e[2]);
  }
  return q;
}

// d/du_j <u, s>^2 = 2 <u, s> s_j as a degree-2 polynomial.
Poly2 square_of_linear_derivative(const Vec3& u, int j) {
  const Monomials& M = monomials();
  Poly2 q = Poly2::Zero();
  for (int i = 0; i < 3; ++i) {
    std::array<int, 3> e{0, 0, 0};
    e[i] += 1;
    e[j] += 1;
    q[M.index[2][e[0]][e[1]]] += 2 * u[i];
  }
  return q;
}

// Bombieri-Weyl scaling of degree-6 coefficients (the norm of the scaled vector is the
// rotation-invariant norm) and the sphere mean of each monomial.
struct Scales {
  Poly6 sw, mean;
  Scales() {
    const Monomials& M = monomials();
    for (int i = 0; i < kN; ++i) {
      const auto& e = M.exps[6][i];
      sw[i] = std::sqrt(factorial(e[0]) * factorial(e[1]) * factorial(e[2]) / factorial(6));
      const bool even = e[0] % 2 == 0 && e[1] % 2 == 0 && e[2] % 2 == 0;
      mean[i] = even ? double_factorial(e[0] - 1) * double_factorial(e[1] - 1) * double_factorial(e[2] - 1) /
                           double_factorial(7)
                     : 0.0;
    }
  }
};
const Scales& scales() {
  static const Scales S;
  return S;
}

// f of the (unnormalized) lines u, v, w, in Bombieri-scaled coefficients.
Poly6 frame_poly(const std::array<Vec3, 3>& d) {
  return scales().sw.cwiseProduct(mul24(square_of_linear(d[2]), mul22(square_of_linear(d[0]), square_of_linear(d[1]))));
}

// Sphere mean of a Bombieri-scaled polynomial.
double sphere_mean(const Poly6& f) { return scales().mean.cwiseQuotient(scales().sw).dot(f); }

// The affine set of one tet, {a + x : x in range(P)}.
struct TetSpace {
  Poly6 a;
  Eigen::Matrix<double, kN, Eigen::Dynamic> Q;  // orthonormal basis of the linear subspace (count 1, 2)
  Poly6 p;                                       // unit: the sphere-mean direction within it
};

// Projects x onto the direction space of tet k (count 0: the complement of the mean
// direction; 1, 2: the subspace minus its mean direction; 3: nothing).
void project(const TetSpace& T, int count, const Poly6& mhat, Poly6& x) {
  if (count == 0) {
    x -= mhat * mhat.dot(x);
  } else if (count == 3) {
    x.setZero();
  } else {
    const double along = T.p.dot(x);
    const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 15, 1> c = T.Q.transpose() * x;
    x.noalias() = T.Q * c;
    x -= T.p * along;
  }
}

struct FitResult {
  std::array<Vec3, 3> dirs;
  double relative_residual;
};

// Levenberg-Marquardt on the lines (fixed ones: only their length), from `start`.
FitResult fit_frame(const Poly6& f, const std::array<Vec3, 3>& start, int count) {
  std::array<Vec3, 3> d = start;
  // Scale the start to f's sphere mean.
  const double m0 = sphere_mean(frame_poly(d));
  const double s0 = std::pow(std::max(sphere_mean(f), 1e-12) / m0, 1.0 / 6.0);
  for (auto& v : d) v *= s0;
  const int np = count + 3 * (3 - count);
  using Params = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 9, 1>;
  auto unpack = [&](const Params& th, std::array<Vec3, 3>& out) {
    int o = 0;
    for (int i = 0; i < 3; ++i) {
      if (i < count) {
        out[i] = th[o++] * start[i];
      } else {
        out[i] = th.segment<3>(o);
        o += 3;
      }
    }
  };
  Params th(np);
  {
    int o = 0;
    for (int i = 0; i < 3; ++i) {
      if (i < count) {
        th[o++] = s0;
      } else {
        th.segment<3>(o) = d[i];
        o += 3;
      }
    }
  }
  const Scales& S = scales();
  auto residual = [&](const std::array<Vec3, 3>& dd) { return Poly6(frame_poly(dd) - f); };
  Poly6 r = residual(d);
  double cost = r.squaredNorm();
  double mu = 1e-3;
  for (int it = 0; it < kFitIterations; ++it) {
    // Hopeless fits stop early: f is far from every product of three lines.
    if (it >= kFitEarlyIterations && std::sqrt(cost) > 2 * kFitTolerance * f.norm()) break;
    Eigen::Matrix<double, kN, Eigen::Dynamic, 0, kN, 9> J(kN, np);
    const std::array<Poly2, 3> q = {square_of_linear(d[0]), square_of_linear(d[1]), square_of_linear(d[2])};
    int o = 0;
    for (int i = 0; i < 3; ++i) {
      const Poly4 others = mul22(q[(i + 1) % 3], q[(i + 2) % 3]);
      if (i < count) {
        // d/dalpha (alpha^2 q_n) = 2 alpha q_n = 2 q_{alpha n} / alpha.
        const Poly2 dq = 2.0 / th[o] * q[i];
        J.col(o++) = S.sw.cwiseProduct(mul24(dq, others));
      } else {
        for (int j = 0; j < 3; ++j) J.col(o++) = S.sw.cwiseProduct(mul24(square_of_linear_derivative(d[i], j), others));
      }
    }
    using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 9, 9>;
    using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 9, 1>;
    const Small JtJ = J.transpose() * J;
    const SmallVec g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Small A = JtJ;
      A.diagonal() += mu * (JtJ.diagonal().array() + 1e-12).matrix();
      const SmallVec step = A.ldlt().solve(-g);
      const SmallVec th2 = th + step;
      std::array<Vec3, 3> d2;
      unpack(th2, d2);
      const Poly6 r2 = residual(d2);
      const double c2 = r2.squaredNorm();
      if (std::isfinite(c2) && c2 < cost) {
        const double rel = (cost - c2) / std::max(cost, 1e-300);
        th = th2;
        d = d2;
        r = r2;
        cost = c2;
        mu = std::max(mu / 3, 1e-9);
        improved = true;
        if (rel < 1e-10) it = kFitIterations;
      } else {
        mu *= 4;
      }
    }
    if (!improved) break;
  }
  FitResult R;
  for (int i = 0; i < 3; ++i) {
    const double n = d[i].norm();
    R.dirs[i] = n > 0 ? Vec3(d[i] / n) : start[i];
  }
  R.relative_residual = std::sqrt(cost) / std::max(f.norm(), 1e-300);
  return R;
}

}  // namespace

PolyVectorStart3D polyvector_start_3d(int nk, const std::vector<TetPair>& pairs, const Constraints3D& C,
                                      const FrameField3D& orthogonal) {
  SKEWFRAME_CHECK(static_cast<int>(C.facets.size()) == nk && orthogonal.size() == nk);
  const Scales& S = scales();
  const Poly6 mtil = S.mean.cwiseQuotient(S.sw);  // sphere mean as a functional on scaled coefficients
  const Poly6 mhat = mtil.normalized();
  const Poly6 a_free = mtil / mtil.squaredNorm();

  // Every per-tet loop runs on the OpenMP team (each tet's work is its own; sums are
  // taken over core/chunked_sum.h's fixed blocks), so the start does not depend on the
  // number of threads.
  const bool par = nk >= kParallelTets;
  std::vector<TetSpace> space(nk);
  std::vector<int> count(nk);
#pragma omp parallel for schedule(dynamic, 256) if (par)
  for (int k = 0; k < nk; ++k) {
    const FacetConstraint3D& fc = C.facets[k];
    count[k] = fc.count;
    TetSpace& T = space[k];
    if (fc.count == 0) {
      T.a = a_free;
    } else if (fc.count == 3) {
      const Poly6 f = frame_poly(fc.dir);
      T.a = f / sphere_mean(f);
    } else {
      // f = <n1, s>^2 [<n2, s>^2] g: the columns are the images of g's monomials.
      Eigen::VectorXd q = square_of_linear(fc.dir[0]);
      int dq = 2;
      if (fc.count == 2) {
        q = multiply(q, 2, square_of_linear(fc.dir[1]), 2);
        dq = 4;
      }
      const int dg = 6 - dq, ng = monomials().size(dg);
      Eigen::Matrix<double, kN, Eigen::Dynamic> Mq(kN, ng);
      for (int i = 0; i < ng; ++i) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(ng);
        e[i] = 1;
        Mq.col(i) = S.sw.cwiseProduct(Poly6(multiply(q, dq, e, dg)));
      }
      Eigen::HouseholderQR<Eigen::MatrixXd> qr(Mq);
      T.Q = qr.householderQ() * Eigen::MatrixXd::Identity(kN, ng);
      const Poly6 p = T.Q * (T.Q.transpose() * mtil);
      T.a = p / p.squaredNorm();
      T.p = p.normalized();
    }
  }

  // Preconditioned CG on P L x = -P L a, x_k in the direction space of tet k. The
  // neighbours of each tet in the order of `pairs` (a gather per tet, in parallel).
  std::vector<double> W(nk, 0.0);
  std::vector<int> nb_start(nk + 1, 0);
  for (const auto& e : pairs) { W[e.i] += e.w; W[e.j] += e.w; ++nb_start[e.i + 1]; ++nb_start[e.j + 1]; }
  for (int k = 0; k < nk; ++k) nb_start[k + 1] += nb_start[k];
  std::vector<std::pair<int, double>> nb(nb_start[nk]);
  {
    std::vector<int> fill(nb_start.begin(), nb_start.end() - 1);
    for (const auto& e : pairs) {
      nb[fill[e.i]++] = {e.j, e.w};
      nb[fill[e.j]++] = {e.i, e.w};
    }
  }
  auto apply_L = [&](const std::vector<Poly6>& x, std::vector<Poly6>& out) {
#pragma omp parallel for schedule(static) if (par)
    for (int k = 0; k < nk; ++k) {
      Poly6 o = W[k] * x[k];
      for (int q = nb_start[k]; q < nb_start[k + 1]; ++q) o -= nb[q].second * x[nb[q].first];
      project(space[k], count[k], mhat, o);
      out[k] = o;
    }
  };
  std::vector<Poly6> x(nk), r(nk), z(nk), p(nk), Ap(nk);
  for (int k = 0; k < nk; ++k) x[k] = space[k].a;  // L a first; x is the solve's unknown after
  apply_L(x, r);
  for (int k = 0; k < nk; ++k) x[k].setZero();
  for (int k = 0; k < nk; ++k) r[k] = -r[k];
  auto dot = [&](const std::vector<Poly6>& u, const std::vector<Poly6>& v) {
    return chunked_sum(nk, par, [&](int k) { return u[k].dot(v[k]); });
  };
  auto precondition = [&]() {
#pragma omp parallel for schedule(static) if (par)
    for (int k = 0; k < nk; ++k) z[k] = W[k] > 0 ? Poly6(r[k] / W[k]) : Poly6::Zero();
  };
  const double r0 = std::sqrt(dot(r, r));
  PolyVectorStart3D out;
  if (r0 > 0) {
    precondition();
    p = z;
    double rz = dot(r, z);
    const int max_it = std::max(1000, 4 * nk);
    int it = 0;
    double rn = r0;
    for (; it < max_it && rn > kCgTolerance * r0; ++it) {
      apply_L(p, Ap);
      const double pAp = dot(p, Ap);
      if (!(pAp > 0)) break;
      const double alpha = rz / pAp;
#pragma omp parallel for schedule(static) if (par)
      for (int k = 0; k < nk; ++k) {
        x[k] += alpha * p[k];
        r[k] -= alpha * Ap[k];
      }
      rn = std::sqrt(dot(r, r));
      precondition();
      const double rz2 = dot(r, z);
      const double beta = rz2 / rz;
      rz = rz2;
#pragma omp parallel for schedule(static) if (par)
      for (int k = 0; k < nk; ++k) p[k] = z[k] + beta * p[k];
    }
    out.cg_iterations = it;
    out.cg_relative_residual = rn / r0;
  }

  // Fits: first from the orthogonal start; then, in passes, a tet whose fit failed tries
  // the fitted frames of its neighbours as starts (a Jacobi sweep: independent of the
  // numbering of the tets).
  // f = a + x, in place (the CG vectors are released first).
  std::vector<Poly6>().swap(r);
  std::vector<Poly6>().swap(z);
  std::vector<Poly6>().swap(p);
  std::vector<Poly6>().swap(Ap);
  std::vector<Poly6>& f = x;
  bool finite = true;
  for (int k = 0; k < nk; ++k) {
    f[k] += space[k].a;
    finite = finite && f[k].allFinite();
  }
  if (!finite) throw NumericalError("3D PolyVector start: the solve produced NaN");
  auto start_from = [&](int k, const std::array<Vec3, 3>& d) {
    std::array<Vec3, 3> s = d;
    for (int i = 0; i < count[k]; ++i) s[i] = C.facets[k].dir[i];
    if (count[k] > 0) {
      // The free directions of d: the ones least aligned with the fixed ones.
      std::array<int, 3> order{0, 1, 2};
      std::array<double, 3> align{};
      for (int i = 0; i < 3; ++i)
        for (int c = 0; c < count[k]; ++c) align[i] = std::max(align[i], std::abs(d[i].normalized().dot(C.facets[k].dir[c])));
      std::stable_sort(order.begin(), order.end(), [&](int p1, int p2) { return align[p1] < align[p2]; });
      for (int i = count[k]; i < 3; ++i) s[i] = d[order[i - count[k]]];
    }
    return s;
  };
  std::vector<char> ok(nk, 0);
  out.field.dirs.resize(nk);
#pragma omp parallel for schedule(dynamic, 64) if (par)
  for (int k = 0; k < nk; ++k) {
    out.field.dirs[k] = orthogonal.dirs[k];
    if (count[k] == 3) {
      ok[k] = 1;
      continue;
    }
    const FitResult fit = fit_frame(f[k], start_from(k, orthogonal.dirs[k]), count[k]);
    if (fit.relative_residual <= kFitTolerance && !degenerate_frame_3d(fit.dirs, kDegenerate)) {
      out.field.dirs[k] = fit.dirs;
      ok[k] = 1;
    }
  }
  std::vector<std::vector<int>> nbr(nk);
  for (const auto& e : pairs) { nbr[e.i].push_back(e.j); nbr[e.j].push_back(e.i); }
  for (int pass = 0; pass < kRetryPasses; ++pass) {
    std::vector<char> found_now(nk, 0);
    std::vector<std::array<Vec3, 3>> dirs_now(nk);
#pragma omp parallel for schedule(dynamic, 64) if (par)
    for (int k = 0; k < nk; ++k) {
      if (ok[k]) continue;
      double best = kFitTolerance;
      std::array<Vec3, 3> best_dirs{};
      bool found = false;
      for (int j : nbr[k]) {
        if (!ok[j]) continue;
        const FitResult fit = fit_frame(f[k], start_from(k, out.field.dirs[j]), count[k]);
        if (fit.relative_residual <= best && !degenerate_frame_3d(fit.dirs, kDegenerate)) {
          best = fit.relative_residual;
          best_dirs = fit.dirs;
          found = true;
        }
      }
      if (found) {
        found_now[k] = 1;
        dirs_now[k] = best_dirs;
      }
    }
    bool any = false;
    for (int k = 0; k < nk; ++k) {
      if (!found_now[k]) continue;
      out.field.dirs[k] = dirs_now[k];
      ok[k] = 1;
      any = true;
    }
    if (!any) break;
  }
  for (int k = 0; k < nk; ++k) out.fallback_facets += ok[k] ? 0 : 1;
  apply_constraints_3d(out.field, C);
  return out;
}

}  // namespace skewframe
