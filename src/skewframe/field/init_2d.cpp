// Initial fields: smooth cross field by one sparse Laplace solve in the complex
// representation z = e^{4ia}, and random starts (Desobry et al. Sec. 2.3 and Fig. 13);
// the PolyVector start lives in polyvector_init_2d.cpp. On a curved surface the pair
// terms compare z_i with e^{-4it} z_j (MATH.md sec. 9), a complex Hermitian solve.
#include "skewframe/field/init_2d.h"

#include <algorithm>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/CholmodSupport>
#include <cmath>
#include <complex>
#include <random>

#include "skewframe/core/errors.h"
#include "skewframe/field/polyvector_init_2d.h"
#include "skewframe/field/sparse_cholesky.h"

namespace skewframe {

void apply_constraints_2d(FrameField2D& F, const Constraints2D& C) {
  for (int t = 0; t < F.size(); ++t) {
    const auto& c = C.facets[t];
    if (c.count == 0) continue;
    F.ub[t] = double_angle(c.dir[0]);
    if (c.count == 2) {
      F.vb[t] = double_angle(c.dir[1]);
    } else if (frame_acute_angle(F.ub[t], F.vb[t]) < deg2rad(10.0)) {
      F.vb[t] = -F.ub[t];
    }
  }
}

namespace {

// eps of the curvature-aligned candidate, relative to each facet's total pair weight.
constexpr double kCurvatureShift = 0.1;

// One sparse LDLT solve of the n x n system given by its triplets (real or complex), with
// the start's errors.
template <class Scalar, class Rhs>
Rhs solve_ldlt(int n, const std::vector<Eigen::Triplet<Scalar>>& trip, const Rhs& rhs) {
  Eigen::SparseMatrix<Scalar> A(n, n);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<Scalar>> solver;
  configure_cholmod(solver, kSupernodalSwitch);
  solver.compute(A);
  if (solver.info() != Eigen::Success) throw NumericalError("cross field initialization: factorization failed");
  Rhs x = solver.solve(rhs);
  if (!x.allFinite()) throw NumericalError("cross field initialization: the solve produced NaN");
  return x;
}

// The unit-norm minimizer of sum w |z_i - e^{-4it} z_j|^2 over the facets with fidx >= 0
// (whole components without constraints), per component: inverse iteration on the
// connection Laplacian with a small shift.
void free_component_cross_field(int nf, const std::vector<FacetPair>& pairs, const std::vector<int>& fidx,
                                int nfree, const std::vector<std::complex<double>>& curvature,
                                std::vector<std::complex<double>>& z) {
  using Cx = std::complex<double>;
  std::vector<Eigen::Triplet<Cx>> trip;
  double diag = 0;
  for (const auto& p : pairs) {
    const int a = fidx[p.i], b = fidx[p.j];
    if (a < 0 || b < 0) continue;
    const Cx r = std::polar(1.0, -4 * p.angle);
    trip.emplace_back(a, a, p.w);
    trip.emplace_back(b, b, p.w);
    trip.emplace_back(a, b, -p.w * r);
    trip.emplace_back(b, a, -p.w * std::conj(r));
    diag += 2 * p.w;
  }
  const double shift = 1e-6 * diag / nfree + 1e-300;
  for (int k = 0; k < nfree; ++k) trip.emplace_back(k, k, shift);
  Eigen::SparseMatrix<Cx> L(nfree, nfree);
  L.setFromTriplets(trip.begin(), trip.end());
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<Cx>> solver;
  configure_cholmod(solver, kSupernodalSwitch);
  solver.compute(L);
  if (solver.info() != Eigen::Success) throw NumericalError("cross field initialization: factorization failed");
  // Components among the free facets, to normalize each on its own.
  std::vector<int> parent(nfree);
  for (int k = 0; k < nfree; ++k) parent[k] = k;
  auto root = [&](int x) { while (parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
  for (const auto& p : pairs)
    if (fidx[p.i] >= 0 && fidx[p.j] >= 0) parent[root(fidx[p.i])] = root(fidx[p.j]);
  Eigen::VectorXcd x = Eigen::VectorXcd::Ones(nfree);
  std::vector<double> norm2(nfree);
  for (int it = 0; it < 40; ++it) {
    x = solver.solve(x);
    if (!x.allFinite()) throw NumericalError("cross field initialization: the solve produced NaN");
    std::fill(norm2.begin(), norm2.end(), 0.0);
    for (int k = 0; k < nfree; ++k) norm2[root(k)] += std::norm(x[k]);
    for (int k = 0; k < nfree; ++k) x[k] /= std::sqrt(norm2[root(k)]);
  }
  if (!curvature.empty()) {
    // The curvature-aligned candidate (Knoeppel et al. 2013, Sec. 6, "curvature
    // alignment"): (L + eps D) y = D q, D the facets' total pair weights, q the principal
    // cross (mesh/curvature.h). The eigenvector is the smoothest field of unit L2 norm;
    // once normalized per facet it can keep singularity pairs where its magnitude dips
    // (an OpenCASCADE torus of radii 2 and 0.7: E 764 with six pairs, against 265 for the
    // principal directions, which have none). Both are normalized and the one of lower
    // energy is kept, so a surface whose principal directions are noise (a sphere) keeps
    // the eigenvector.
    std::vector<double> d(nfree, 0.0);
    for (const auto& p : pairs) {
      const int a = fidx[p.i], b = fidx[p.j];
      if (a < 0 || b < 0) continue;
      d[a] += p.w;
      d[b] += p.w;
    }
    // The connection Laplacian without the inverse iteration's shift (its last nfree entries).
    std::vector<Eigen::Triplet<Cx>> trip2(trip.begin(), trip.end() - nfree);
    Eigen::VectorXcd rhs(nfree);
    double qmax = 0;
    for (int t = 0; t < nf; ++t) if (fidx[t] >= 0) qmax = std::max(qmax, std::abs(curvature[t]));
    for (int t = 0; t < nf; ++t) {
      const int k = fidx[t];
      if (k < 0) continue;
      trip2.emplace_back(k, k, kCurvatureShift * d[k]);
      rhs[k] = qmax > 0 ? d[k] * curvature[t] / qmax : 0.0;
    }
    if (qmax > 0) {
      const Eigen::VectorXcd y = solve_ldlt(nfree, trip2, rhs);
      // Unit-modulus energies of the two candidates, per component.
      auto unit = [](Cx c) { return std::abs(c) > 0 ? c / std::abs(c) : Cx(1.0); };
      std::vector<double> ex(nfree, 0.0), ey(nfree, 0.0);
      for (const auto& p : pairs) {
        const int a = fidx[p.i], b = fidx[p.j];
        if (a < 0 || b < 0) continue;
        const Cx r = std::polar(1.0, -4 * p.angle);
        ex[root(a)] += p.w * std::norm(unit(x[a]) - r * unit(x[b]));
        ey[root(a)] += p.w * std::norm(unit(y[a]) - r * unit(y[b]));
      }
      for (int k = 0; k < nfree; ++k) if (ey[root(k)] < ex[root(k)]) x[k] = y[k];
    }
  }
  for (int t = 0; t < nf; ++t) if (fidx[t] >= 0) z[t] = x[fidx[t]];
}

}  // namespace

FrameField2D smooth_cross_field_2d(int nf, const std::vector<FacetPair>& pairs, const Constraints2D& C,
                                   const std::vector<std::complex<double>>& curvature) {
  // Dirichlet data: z = e^{4ia} of the first fixed direction.
  std::vector<std::complex<double>> z(nf, 0.0);
  std::vector<char> fixed(nf, 0);
  for (int t = 0; t < nf; ++t) {
    if (C.facets[t].count > 0) {
      const Vec2 d = C.facets[t].dir[0];
      z[t] = std::pow(std::complex<double>(d.x(), d.y()) / std::abs(std::complex<double>(d.x(), d.y())), 4);
      fixed[t] = 1;
    }
  }
  // A component without any constraint is pinned at one facet (rotations are free).
  std::vector<int> parent(nf);
  for (int i = 0; i < nf; ++i) parent[i] = i;
  auto root = [&](int x) { while (parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
  for (const auto& p : pairs) parent[root(p.i)] = root(p.j);
  std::vector<char> has_fixed(nf, 0);
  for (int t = 0; t < nf; ++t) has_fixed[root(t)] |= fixed[t];
  bool transport = false;
  for (const auto& p : pairs) transport = transport || p.angle != 0;
  if (transport) {
    // Curved surfaces: a component without constraints takes the smoothest unit-norm
    // field, the eigenvector of the smallest eigenvalue of its connection Laplacian
    // (Knoeppel et al. 2013), by inverse iteration; its facets are then held.
    std::vector<int> fidx(nf, -1);
    int nfree = 0;
    for (int t = 0; t < nf; ++t) if (!has_fixed[root(t)]) fidx[t] = nfree++;
    if (nfree > 0) free_component_cross_field(nf, pairs, fidx, nfree, curvature, z);
    for (int t = 0; t < nf; ++t) if (fidx[t] >= 0) { has_fixed[root(t)] = 1; fixed[t] = 1; }
  }
  for (int t = 0; t < nf; ++t) {
    if (!has_fixed[root(t)]) { has_fixed[root(t)] = 1; fixed[t] = 1; z[t] = 1.0; }
  }
  std::vector<int> idx(nf, -1);
  int nfree = 0;
  for (int t = 0; t < nf; ++t) if (!fixed[t]) idx[t] = nfree++;
  if (nfree > 0 && transport) {
    // sum w |z_i - r z_j|^2, r = e^{-4it}: rows of z_a get w z_a - w r z_b, of z_b
    // w z_b - w conj(r) z_a.
    using Cx = std::complex<double>;
    std::vector<Eigen::Triplet<Cx>> trip;
    Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(nfree);
    for (const auto& p : pairs) {
      const int a = idx[p.i], b = idx[p.j];
      const Cx r = std::polar(1.0, -4 * p.angle);
      if (a >= 0) trip.emplace_back(a, a, p.w);
      if (b >= 0) trip.emplace_back(b, b, p.w);
      if (a >= 0 && b >= 0) {
        trip.emplace_back(a, b, -p.w * r);
        trip.emplace_back(b, a, -p.w * std::conj(r));
      } else if (a >= 0) {
        rhs[a] += p.w * r * z[p.j];
      } else if (b >= 0) {
        rhs[b] += p.w * std::conj(r) * z[p.i];
      }
    }
    const Eigen::VectorXcd sol = solve_ldlt(nfree, trip, rhs);
    for (int t = 0; t < nf; ++t) if (idx[t] >= 0) z[t] = sol[idx[t]];
  } else if (nfree > 0) {
    std::vector<Eigen::Triplet<double>> trip;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nfree, 2);
    for (const auto& p : pairs) {
      const int a = idx[p.i], b = idx[p.j];
      if (a >= 0) trip.emplace_back(a, a, p.w);
      if (b >= 0) trip.emplace_back(b, b, p.w);
      if (a >= 0 && b >= 0) {
        trip.emplace_back(a, b, -p.w);
        trip.emplace_back(b, a, -p.w);
      } else if (a >= 0) {
        rhs(a, 0) += p.w * z[p.j].real();
        rhs(a, 1) += p.w * z[p.j].imag();
      } else if (b >= 0) {
        rhs(b, 0) += p.w * z[p.i].real();
        rhs(b, 1) += p.w * z[p.i].imag();
      }
    }
    const Eigen::MatrixXd sol = solve_ldlt(nfree, trip, rhs);
    for (int t = 0; t < nf; ++t) if (idx[t] >= 0) z[t] = {sol(idx[t], 0), sol(idx[t], 1)};
  }
  FrameField2D F;
  F.resize(nf);
  for (int t = 0; t < nf; ++t) {
    const double a = std::abs(z[t]) > 0 ? std::arg(z[t]) / 4 : 0.0;
    F.ub[t] = double_angle_of(a);
    F.vb[t] = -F.ub[t];
  }
  return F;
}

FrameField2D init_field_2d(int nf, const std::vector<FacetPair>& pairs, const Constraints2D& C,
                           const InitOptions2D& opt, const std::vector<std::complex<double>>& curvature) {
  if (opt.kind == InitKind::PolyVector) {
    return polyvector_start_2d(nf, pairs, C, curvature).field;  // constraints already imposed
  }
  FrameField2D F;
  if (opt.kind == InitKind::Smooth) {
    F = smooth_cross_field_2d(nf, pairs, C, curvature);
  } else {
    F.resize(nf);
    std::mt19937_64 rng(opt.seed);
    std::uniform_real_distribution<double> angle(0.0, kPi);
    for (int t = 0; t < nf; ++t) {
      const double a = angle(rng);
      F.ub[t] = double_angle_of(a);
      F.vb[t] = opt.kind == InitKind::Random ? double_angle_of(angle(rng)) : -F.ub[t];
    }
  }
  apply_constraints_2d(F, C);
  return F;
}

}  // namespace skewframe
