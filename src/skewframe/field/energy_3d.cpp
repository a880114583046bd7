// Smoothness energy of 3D frame fields on the spherical-harmonic coefficients of
// Desobry et al. Eq. 9 with the geometric band weight (MATH.md sec. 3), and its
// analytic gradient through the harmonic polynomials' Jacobians.
#include "skewframe/field/energy_3d.h"

#include "skewframe/core/errors.h"
#include "skewframe/representation/sh_3d.h"

namespace skewframe {

Eigen::VectorXd pack_field_3d(const FrameField3D& f) {
  Eigen::VectorXd X(9 * f.size());
  for (int k = 0; k < f.size(); ++k) {
    for (int i = 0; i < 3; ++i) X.segment<3>(9 * k + 3 * i) = f.dirs[k][i];
  }
  return X;
}

FrameField3D unpack_field_3d(const Eigen::VectorXd& X) {
  FrameField3D f;
  f.dirs.resize(X.size() / 9);
  for (int k = 0; k < f.size(); ++k) {
    for (int i = 0; i < 3; ++i) f.dirs[k][i] = X.segment<3>(9 * k + 3 * i);
  }
  return f;
}

SmoothnessEnergy3D::SmoothnessEnergy3D(std::vector<TetPair> pairs, int num_facets, double lambda)
    : pairs_(std::move(pairs)), nf_(num_facets), lambda_(lambda) {}

namespace {
// One direction's band-2 and band-4 harmonic coefficients with their Jacobians.
struct DirectionSh {
  Vec5 v2;
  Vec9 v4;
  Mat53 J2;
  Mat93 J4;
};
DirectionSh direction_sh(const Vec3& d) {
  DirectionSh r;
  sh2_with_gradient(d, r.v2, r.J2);
  sh4_with_gradient(d, r.v4, r.J4);
  return r;
}

struct Coeffs {
  Vec5 c2 = Vec5::Zero();
  Vec9 c4 = Vec9::Zero();
};
Coeffs coeffs_at(const Eigen::VectorXd& X, int k) {
  Coeffs c;
  for (int i = 0; i < 3; ++i) {
    const Vec3 d = X.segment<3>(9 * k + 3 * i);
    c.c2 += sh2(d);
    c.c4 += sh4(d);
  }
  return c;
}
}  // namespace

double SmoothnessEnergy3D::evaluate(const Eigen::VectorXd& X, Eigen::VectorXd* grad) const {
  SKEWFRAME_CHECK(X.size() == 9 * nf_);
  const double w2 = kGeometricBand2Weight * lambda_;
  // Coefficients first; the Jacobians are evaluated again tet by tet when the gradient
  // is applied, so no per-tet Jacobian storage (about 1 KB per tet) is needed.
  std::vector<Coeffs> c(nf_);
  for (int k = 0; k < nf_; ++k) c[k] = coeffs_at(X, k);
  double E = 0;
  std::vector<Coeffs> g;
  if (grad) g.assign(nf_, Coeffs{});
  for (const auto& p : pairs_) {
    const Vec5 d2 = c[p.i].c2 - c[p.j].c2;
    const Vec9 d4 = c[p.i].c4 - c[p.j].c4;
    E += p.w * (w2 * d2.squaredNorm() + d4.squaredNorm());
    if (grad) {
      g[p.i].c2 += 2 * p.w * w2 * d2;
      g[p.j].c2 -= 2 * p.w * w2 * d2;
      g[p.i].c4 += 2 * p.w * d4;
      g[p.j].c4 -= 2 * p.w * d4;
    }
  }
  if (grad) {
    SKEWFRAME_CHECK(grad->size() == X.size());
    for (int k = 0; k < nf_; ++k) {
      for (int i = 0; i < 3; ++i) {
        const DirectionSh h = direction_sh(X.segment<3>(9 * k + 3 * i));
        grad->segment<3>(9 * k + 3 * i) += h.J2.transpose() * g[k].c2 + h.J4.transpose() * g[k].c4;
      }
    }
  }
  return E;
}

EnergyBands SmoothnessEnergy3D::bands(const Eigen::VectorXd& X) const {
  EnergyBands b;
  std::vector<Coeffs> c(nf_);
  for (int k = 0; k < nf_; ++k) c[k] = coeffs_at(X, k);
  for (const auto& p : pairs_) {
    b.band2 += p.w * kGeometricBand2Weight * (c[p.i].c2 - c[p.j].c2).squaredNorm();
    b.band4 += p.w * (c[p.i].c4 - c[p.j].c4).squaredNorm();
  }
  b.total = lambda_ * b.band2 + b.band4;
  return b;
}

std::vector<double> SmoothnessEnergy3D::facet_density(const Eigen::VectorXd& X) const {
  std::vector<Coeffs> c(nf_);
  for (int k = 0; k < nf_; ++k) c[k] = coeffs_at(X, k);
  std::vector<double> rho(nf_, 0.0);
  for (const auto& p : pairs_) {
    const double e = p.w * (kGeometricBand2Weight * lambda_ * (c[p.i].c2 - c[p.j].c2).squaredNorm() +
                            (c[p.i].c4 - c[p.j].c4).squaredNorm());
    rho[p.i] += 0.5 * e;
    rho[p.j] += 0.5 * e;
  }
  return rho;
}

SmoothnessModel SmoothnessEnergy3D::model() const {
  SmoothnessModel m;
  m.coeffs = 14;
  m.vars = 9;
  m.band_weight.setOnes(14);
  m.band_weight.head<5>().setConstant(kGeometricBand2Weight * lambda_);
  m.pairs.reserve(pairs_.size());
  for (const auto& p : pairs_) m.pairs.push_back({p.i, p.j, p.w});
  m.coefficients = [](const double* x, double* c, double* J) {
    Eigen::Map<Eigen::Matrix<double, 14, 1>> cv(c);
    cv.setZero();
    if (J) Eigen::Map<Eigen::Matrix<double, 14, 9>>{J}.setZero();
    for (int i = 0; i < 3; ++i) {
      const Vec3 d(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
      if (J) {
        const DirectionSh h = direction_sh(d);
        cv.head<5>() += h.v2;
        cv.tail<9>() += h.v4;
        Eigen::Map<Eigen::Matrix<double, 14, 9>> Jm(J);
        Jm.block<5, 3>(0, 3 * i) = h.J2;
        Jm.block<9, 3>(5, 3 * i) = h.J4;
      } else {
        cv.head<5>() += sh2(d);
        cv.tail<9>() += sh4(d);
      }
    }
  };
  return m;
}

std::vector<int> boundary_free_slots_3d(const TetTopology& topo, const Constraints3D& cons) {
  std::vector<char> bnd(topo.tet_faces.size(), 0);
  for (int f : topo.boundary_faces) bnd[topo.face_tets[f][0]] = 1;
  std::vector<int> slots;
  for (int k = 0; k < static_cast<int>(bnd.size()); ++k) {
    if (!bnd[k]) continue;
    for (int i = cons.facets[k].count; i < 3; ++i) slots.push_back(3 * k + i);
  }
  return slots;
}

}  // namespace skewframe
