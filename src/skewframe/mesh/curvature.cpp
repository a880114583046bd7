// Rusinkiewicz 2004, Sec. 3 (see curvature.h): per-facet second fundamental form from
// the vertex normals' differences along the three edges.
#include "skewframe/mesh/curvature.h"

#include <Eigen/Dense>

namespace skewframe {

std::vector<std::complex<double>> principal_cross_4(const TriMesh2D& mesh) {
  const int nf = mesh.num_facets();
  std::vector<std::complex<double>> q(nf, 0.0);
  if (!mesh.is_surface()) return q;
  // Vertex normals: facet normals weighted by area (the cross product's length).
  std::vector<Vec3> vn(mesh.points.size(), Vec3::Zero());
  for (int t = 0; t < nf; ++t) {
    const auto& f = mesh.triangles[t];
    const Vec3 c = (mesh.points[f[1]] - mesh.points[f[0]]).cross(mesh.points[f[2]] - mesh.points[f[0]]);
    for (int k = 0; k < 3; ++k) vn[f[k]] += c;
  }
  for (auto& n : vn) {
    const double l = n.norm();
    if (l > 0) n /= l;
  }
  for (int t = 0; t < nf; ++t) {
    const auto& f = mesh.triangles[t];
    // Unknowns (a, b, c); per edge e = p_j - p_i, dn = n_j - n_i, both in the tangent
    // basis: a e1 + b e2 = dn1, b e1 + c e2 = dn2.
    Eigen::Matrix<double, 6, 3> A;
    Eigen::Matrix<double, 6, 1> r;
    for (int k = 0; k < 3; ++k) {
      const int i = f[k], j = f[(k + 1) % 3];
      const Vec2 e = mesh.local(t, mesh.points[j] - mesh.points[i]);
      const Vec2 dn = mesh.local(t, vn[j] - vn[i]);
      A.row(2 * k) << e.x(), e.y(), 0;
      A.row(2 * k + 1) << 0, e.x(), e.y();
      r(2 * k) = dn.x();
      r(2 * k + 1) = dn.y();
    }
    const Eigen::Vector3d s = (A.transpose() * A).ldlt().solve(A.transpose() * r);
    if (!s.allFinite()) continue;
    const std::complex<double> w(s(0) - s(2), 2 * s(1));
    q[t] = w * w;
  }
  return q;
}

}  // namespace skewframe
