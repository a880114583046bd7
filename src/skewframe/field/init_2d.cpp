// Initial fields: smooth cross field by one sparse Laplace solve in the complex
// representation z = e^{4ia}, and random starts (Desobry et al. Sec. 2.3 and Fig. 13);
// the PolyVector start lives in polyvector_init_2d.cpp.
#include "skewframe/field/init_2d.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <complex>
#include <random>

#include "skewframe/core/errors.h"
#include "skewframe/field/polyvector_init_2d.h"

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

FrameField2D smooth_cross_field_2d(int nf, const std::vector<FacetPair>& pairs, const Constraints2D& C) {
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
  for (int t = 0; t < nf; ++t) {
    if (!has_fixed[root(t)]) { has_fixed[root(t)] = 1; fixed[t] = 1; z[t] = 1.0; }
  }
  std::vector<int> idx(nf, -1);
  int nfree = 0;
  for (int t = 0; t < nf; ++t) if (!fixed[t]) idx[t] = nfree++;
  if (nfree > 0) {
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
    Eigen::SparseMatrix<double> L(nfree, nfree);
    L.setFromTriplets(trip.begin(), trip.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(L);
    if (solver.info() != Eigen::Success) throw NumericalError("cross field initialization: factorization failed");
    const Eigen::MatrixXd sol = solver.solve(rhs);
    if (!sol.allFinite()) throw NumericalError("cross field initialization: the solve produced NaN");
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
                           const InitOptions2D& opt) {
  if (opt.kind == InitKind::PolyVector) {
    return polyvector_start_2d(nf, pairs, C).field;  // constraints already imposed
  }
  FrameField2D F;
  if (opt.kind == InitKind::Smooth) {
    F = smooth_cross_field_2d(nf, pairs, C);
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
