// The PolyVector start (MATH.md sec. 8, first bullet): smoothest PolyVector
// coefficients (s1, s2) = (ub + vb, ub vb) under linear constraint conditions, one
// Hermitian sparse solve, then the roots of z^2 - s1 z + s2 per facet. On a curved
// surface the pair terms compare s1_i with e^{-2it} s1_j and s2_i with e^{-4it} s2_j
// (MATH.md sec. 9, t the pair's connection angle).
#include "skewframe/field/polyvector_init_2d.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/CholmodSupport>
#include <cmath>
#include <complex>

#include "skewframe/core/errors.h"
#include "skewframe/field/init_2d.h"
#include "skewframe/field/sparse_cholesky.h"

namespace skewframe {

namespace {

using Cx = std::complex<double>;

Cx to_cx(const Vec2& v) { return {v.x(), v.y()}; }
Vec2 to_vec(const Cx& z) { return {z.real(), z.imag()}; }

// Double angle of a direction as a unit complex number.
Cx dir_cx(const Vec2& d) { return to_cx(double_angle(d)); }

// One PolyVector coefficient of a facet as an affine function of the unknowns:
// coef * x[var] + offset (var < 0: the constant offset).
struct Affine {
  int var = -1;
  Cx coef = 0.0, offset = 0.0;
};

// Root tests of the fallback (see the header).
constexpr double kTinyRoot = 1e-3;
constexpr double kMinFrameAngleDeg = 10.0;

}  // namespace

PolyVectorStart2D polyvector_start_2d(int nf, const std::vector<FacetPair>& pairs, const Constraints2D& C,
                                      const std::vector<std::complex<double>>& curvature) {
  SKEWFRAME_CHECK(static_cast<int>(C.facets.size()) == nf);

  // Components, and which of them need a pinned facet: those where a constant shift
  // (d1, d2) of every facet's (s1, s2) meets all conditions. A two-direction facet
  // forbids it; one-direction facets ask d2 = d1 t for each fixed t, which leaves a
  // shift free only when every t is the same line.
  std::vector<int> parent(nf);
  for (int i = 0; i < nf; ++i) parent[i] = i;
  auto root = [&](int x) { while (parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
  for (const auto& p : pairs) parent[root(p.i)] = root(p.j);
  // On a curved surface the fixed lines of different facets are in different tangent
  // bases and cannot be compared, and a parallel shift exists only where the holonomy is
  // trivial: no facet is pinned there; a tiny diagonal shift keeps the system definite
  // (and picks the least-norm solution where a parallel shift is free). A component
  // without any constraint takes the cross field (the smoothest one, init_2d.h).
  bool transport = false;
  for (const auto& p : pairs) transport = transport || p.angle != 0;
  std::vector<char> determined(nf, 0);
  std::vector<int> first_single(nf, -1);  // per component root: a facet with one fixed direction
  for (int t = 0; t < nf; ++t) {
    const int r = root(t);
    const auto& c = C.facets[t];
    if (c.count == 2) determined[r] = 1;
    if (c.count != 1) continue;
    if (first_single[r] < 0) {
      first_single[r] = t;
    } else if (std::abs(dir_cx(c.dir[0]) - dir_cx(C.facets[first_single[r]].dir[0])) > 1e-6) {
      determined[r] = 1;
    }
  }
  std::vector<char> pinned(nf, 0), constrained(nf, 0);
  for (int t = 0; t < nf; ++t) constrained[root(t)] |= C.facets[t].count > 0;
  for (int t = 0; t < nf; ++t) {
    const int r = root(t);
    if (determined[r] || (transport && constrained[r])) continue;
    // The component's first single-constraint facet, else its first facet.
    const int f = first_single[r] >= 0 ? first_single[r] : t;
    pinned[f] = 1;
    determined[r] = 1;
  }

  // Unknowns and the affine maps s1_t, s2_t.
  std::vector<Affine> s1(nf), s2(nf);
  int n = 0;
  for (int t = 0; t < nf; ++t) {
    const auto& c = C.facets[t];
    if (pinned[t]) {
      // The cross containing the fixed line (or the x axis): roots t0 and -t0.
      const Cx t0 = c.count == 1 ? dir_cx(c.dir[0]) : Cx(1.0);
      s1[t].offset = 0.0;
      s2[t].offset = -t0 * t0;
    } else if (c.count == 2) {
      const Cx a = dir_cx(c.dir[0]), b = dir_cx(c.dir[1]);
      s1[t].offset = a + b;
      s2[t].offset = a * b;
    } else if (c.count == 1) {
      // t0^2 - s1 t0 + s2 = 0: s2 = t0 s1 - t0^2.
      const Cx t0 = dir_cx(c.dir[0]);
      s1[t] = {n, 1.0, 0.0};
      s2[t] = {n, t0, -t0 * t0};
      ++n;
    } else {
      s1[t] = {n++, 1.0, 0.0};
      s2[t] = {n++, 1.0, 0.0};
    }
  }

  // Normal equations of sum_pairs w |A x + d|^2 over both coefficients: H x = -A^H W d,
  // H = A^H W A Hermitian (positive definite with the pins above).
  std::vector<Cx> x(n, 0.0);
  if (n > 0) {
    std::vector<Eigen::Triplet<Cx>> trip;
    trip.reserve(pairs.size() * 8);
    Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(n);
    auto add_term = [&](const Affine& a, const Affine& b, double w) {
      // w |a - b|^2 with a = ca x_p + oa, b = cb x_q + ob.
      const Cx d = a.offset - b.offset;
      if (a.var >= 0) {
        trip.emplace_back(a.var, a.var, w * std::norm(a.coef));
        rhs[a.var] -= w * std::conj(a.coef) * d;
      }
      if (b.var >= 0) {
        trip.emplace_back(b.var, b.var, w * std::norm(b.coef));
        rhs[b.var] += w * std::conj(b.coef) * d;
      }
      if (a.var >= 0 && b.var >= 0) {
        trip.emplace_back(a.var, b.var, -w * std::conj(a.coef) * b.coef);
        trip.emplace_back(b.var, a.var, -w * std::conj(b.coef) * a.coef);
      }
    };
    // The neighbour's coefficient in i's tangent basis: times e^{-i k t}.
    auto turned = [](Affine a, double angle) {
      const Cx r = std::polar(1.0, -angle);
      a.coef *= r;
      a.offset *= r;
      return a;
    };
    for (const auto& p : pairs) {
      if (p.angle == 0) {
        add_term(s1[p.i], s1[p.j], p.w);
        add_term(s2[p.i], s2[p.j], p.w);
      } else {
        add_term(s1[p.i], turned(s1[p.j], 2 * p.angle), p.w);
        add_term(s2[p.i], turned(s2[p.j], 4 * p.angle), p.w);
      }
    }
    if (transport) {
      double diag = 0;
      for (const auto& p : pairs) diag += 2 * p.w;
      const double shift = 1e-12 * diag / std::max(1, n);
      for (int k = 0; k < n; ++k) trip.emplace_back(k, k, shift);
    }
    Eigen::SparseMatrix<Cx> H(n, n);
    H.setFromTriplets(trip.begin(), trip.end());
    // CHOLMOD (Hermitian): its simplicial LDL^T took the 36k plate's init 0.55 -> 0.39 s
    // against Eigen's SimplicialLDLT, the same start to 1e-14; its supernodal LL^T above
    // kSupernodalSwitch (large meshes: the 256k plate's factor 7.8 -> 3.1 s).
    Eigen::CholmodDecomposition<Eigen::SparseMatrix<Cx>> solver;
    configure_cholmod(solver, kSupernodalSwitch);
    solver.compute(H);
    if (solver.info() != Eigen::Success) throw NumericalError("PolyVector initialization: factorization failed");
    const Eigen::VectorXcd sol = solver.solve(rhs);
    if (!sol.allFinite()) throw NumericalError("PolyVector initialization: the solve produced NaN");
    for (int k = 0; k < n; ++k) x[k] = sol[k];
  }
  auto eval = [&](const Affine& a) { return a.var >= 0 ? a.coef * x[a.var] + a.offset : a.offset; };

  // Roots per facet; `fallback` marks facets whose roots are unusable.
  PolyVectorStart2D R;
  R.field.resize(nf);
  std::vector<char> fallback(nf, 0);
  for (int t = 0; t < nf; ++t) {
    const auto& c = C.facets[t];
    if (transport && !constrained[root(t)]) {
      fallback[t] = 1;
      continue;
    }
    const Cx p1 = eval(s1[t]), p2 = eval(s2[t]);
    Cx big, small;
    if (c.count == 2) {
      big = dir_cx(c.dir[0]);
      small = dir_cx(c.dir[1]);
    } else if (c.count == 1) {
      // One root is the fixed t0; the sum of the roots gives the other exactly.
      big = dir_cx(c.dir[0]);
      small = p1 - big;
    } else {
      // (s1 +- q) / 2, q^2 = s1^2 - 4 s2, the sign that avoids cancellation first.
      Cx q = std::sqrt(p1 * p1 - 4.0 * p2);
      if (std::real(std::conj(p1) * q) < 0) q = -q;
      big = 0.5 * (p1 + q);
      small = std::abs(big) > 0 ? p2 / big : Cx(0.0);
      if (std::abs(small) > std::abs(big)) std::swap(big, small);
    }
    const double rb = std::abs(big), rs = std::abs(small);
    if (!std::isfinite(rb) || !std::isfinite(rs)) throw NumericalError("PolyVector initialization: a root is not finite");
    if (!(rs >= kTinyRoot * std::max(1.0, rb))) {
      fallback[t] = 1;
      continue;
    }
    R.field.ub[t] = to_vec(big / rb);
    R.field.vb[t] = to_vec(small / rs);
    if (c.count != 2 && frame_acute_angle(R.field.ub[t], R.field.vb[t]) < deg2rad(kMinFrameAngleDeg)) fallback[t] = 1;
  }

  for (int t = 0; t < nf; ++t) R.fallback_facets += fallback[t];
  if (R.fallback_facets > 0) {
    const FrameField2D cross = smooth_cross_field_2d(nf, pairs, C, curvature);
    for (int t = 0; t < nf; ++t) {
      if (!fallback[t]) continue;
      R.field.ub[t] = cross.ub[t];
      R.field.vb[t] = cross.vb[t];
    }
  }
  apply_constraints_2d(R.field, C);
  return R;
}

}  // namespace skewframe
