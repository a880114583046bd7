// Smoothness (Desobry et al. Eq. 2) and unit-norm boundary energy (Eq. 6) of 2D frame
// fields, with analytic gradients through the coefficient Jacobians of Eqs. 4, 5, 7, 8;
// on curved surfaces with the coefficients transported across each pair (MATH.md sec. 9).
#include "skewframe/field/energy_2d.h"

#include <cmath>

#include "skewframe/core/errors.h"

namespace skewframe {


std::vector<FacetPair> facet_pairs_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                      PairWeighting weighting) {
  std::vector<FacetPair> pairs;
  pairs.reserve(topo.pairs.size());
  for (int e : topo.pairs) {
    const int i = topo.edge_tris[e][0], j = topo.edge_tris[e][1];
    const int a = topo.edges[e][0], b = topo.edges[e][1];
    double w = 1.0;
    if (weighting == PairWeighting::Geometric) {
      const double len = mesh.is_surface() ? (mesh.points[a] - mesh.points[b]).norm() : (mesh.vertices[a] - mesh.vertices[b]).norm();
      const double dist = mesh.is_surface() ? (mesh.centroid3d(i) - mesh.centroid3d(j)).norm() : (mesh.centroid(i) - mesh.centroid(j)).norm();
      SKEWFRAME_CHECK(dist > 0);
      w = len / dist;
    }
    pairs.push_back({i, j, w, mesh.connection_angle(i, j, a, b)});
  }
  return pairs;
}

Eigen::VectorXd pack_field_2d(const FrameField2D& f) {
  Eigen::VectorXd X(4 * f.size());
  for (int t = 0; t < f.size(); ++t) X.segment<4>(4 * t) << f.ub[t], f.vb[t];
  return X;
}

FrameField2D unpack_field_2d(const Eigen::VectorXd& X) {
  FrameField2D f;
  const int n = static_cast<int>(X.size() / 4);
  f.ub.resize(n);
  f.vb.resize(n);
  for (int t = 0; t < n; ++t) {
    f.ub[t] = X.segment<2>(4 * t);
    f.vb[t] = X.segment<2>(4 * t + 2);
  }
  return f;
}

SmoothnessEnergy2D::SmoothnessEnergy2D(std::vector<FacetPair> pairs, int num_facets,
                                       double lambda, FourierOptions fourier)
    : pairs_(std::move(pairs)), nf_(num_facets), lambda_(lambda), fourier_(fourier) {
  bool transport = false;
  for (const auto& p : pairs_) transport = transport || p.angle != 0;
  if (!transport) return;
  rot_.reserve(pairs_.size());
  for (const auto& p : pairs_) rot_.push_back(band_rotation_2d(p.angle));
}

namespace {
inline Vec4 coeffs_at(const Eigen::VectorXd& X, int t, const FourierOptions& o) {
  return frame_coefficients_2d(X.segment<2>(4 * t), X.segment<2>(4 * t + 2), o);
}
}  // namespace

double SmoothnessEnergy2D::evaluate(const Eigen::VectorXd& X, Eigen::VectorXd* grad) const {
  SKEWFRAME_CHECK(X.size() == 4 * nf_);
  std::vector<Vec4> c(nf_);
  for (int t = 0; t < nf_; ++t) c[t] = coeffs_at(X, t, fourier_);
  const Vec4 band(lambda_, lambda_, 1, 1);
  double E = 0;
  std::vector<Vec4> gc;
  if (grad) gc.assign(nf_, Vec4::Zero());
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto& p = pairs_[k];
    const Vec4 d = c[p.i] - seen(c, k);
    const Vec4 wd = p.w * band.cwiseProduct(d);
    E += wd.dot(d);
    if (grad) {
      gc[p.i] += 2 * wd;
      gc[p.j] -= rot_.empty() ? Vec4(2 * wd) : transport_coefficients_back_2d(2 * wd, rot_[k]);
    }
  }
  if (grad) {
    SKEWFRAME_CHECK(grad->size() == X.size());
    for (int t = 0; t < nf_; ++t) {
      const Mat4 J = frame_coefficients_jacobian_2d(X.segment<2>(4 * t), X.segment<2>(4 * t + 2), fourier_);
      grad->segment<4>(4 * t) += J.transpose() * gc[t];
    }
  }
  return E;
}

EnergyBands SmoothnessEnergy2D::bands(const Eigen::VectorXd& X) const {
  EnergyBands b;
  std::vector<Vec4> c(nf_);
  for (int t = 0; t < nf_; ++t) c[t] = coeffs_at(X, t, fourier_);
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto& p = pairs_[k];
    const Vec4 d = c[p.i] - seen(c, k);
    b.band2 += p.w * d.head<2>().squaredNorm();
    b.band4 += p.w * d.tail<2>().squaredNorm();
  }
  b.total = lambda_ * b.band2 + b.band4;
  return b;
}

std::vector<double> SmoothnessEnergy2D::facet_density(const Eigen::VectorXd& X) const {
  std::vector<double> rho(nf_, 0.0);
  std::vector<Vec4> c(nf_);
  for (int t = 0; t < nf_; ++t) c[t] = coeffs_at(X, t, fourier_);
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto& p = pairs_[k];
    const double e = p.w * band_distance2(c[p.i], seen(c, k), lambda_);
    rho[p.i] += 0.5 * e;
    rho[p.j] += 0.5 * e;
  }
  return rho;
}

SmoothnessModel SmoothnessEnergy2D::model() const {
  SmoothnessModel m;
  m.coeffs = 4;
  m.vars = 4;
  m.band_weight = Vec4(lambda_, lambda_, 1, 1);
  m.pairs.reserve(pairs_.size());
  for (const auto& p : pairs_) m.pairs.push_back({p.i, p.j, p.w, p.angle});
  m.transport_orders = {2, 4};  // (c2_x, c2_y) turns by 2 t, (c4_x, c4_y) by 4 t
  const FourierOptions o = fourier_;
  m.coefficients = [o](const double* x, double* c, double* J) {
    const Vec2 ub(x[0], x[1]), vb(x[2], x[3]);
    Eigen::Map<Vec4>{c} = frame_coefficients_2d(ub, vb, o);
    if (J) Eigen::Map<Mat4>{J} = frame_coefficients_jacobian_2d(ub, vb, o);
  };
  return m;
}

std::vector<int> boundary_free_slots_2d(const TriTopology& topo, const Constraints2D& cons) {
  std::vector<char> bnd(topo.tri_edges.size(), 0);
  for (int e : topo.boundary_edges) bnd[topo.edge_tris[e][0]] = 1;
  std::vector<int> slots;
  for (int t = 0; t < static_cast<int>(bnd.size()); ++t) {
    if (!bnd[t]) continue;
    const int fixed = cons.facets[t].count;
    if (fixed < 1) slots.push_back(2 * t);
    if (fixed < 2) slots.push_back(2 * t + 1);
  }
  return slots;
}

double unit_norm_energy(const Eigen::VectorXd& X, const std::vector<int>& slots,
                        Eigen::VectorXd* grad, double weight, int dim) {
  double E = 0;
  for (int s : slots) {
    const auto x = X.segment(dim * s, dim);
    const double r = x.squaredNorm() - 1;
    E += r * r;
    if (grad) grad->segment(dim * s, dim) += weight * ((4 * r) * x);
  }
  return weight * E;
}

}  // namespace skewframe
