// Hex quality measures (see hex_quality.h).
#include "skewframe/meshing/hex_quality.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace skewframe {

namespace {

// Per corner: the three neighbouring corners in right-handed order.
const int kCornerNeighbours[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                     {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};

}  // namespace

double hex_scaled_jacobian(const HexMesh& m, int h) {
  const Hex& x = m.hexes[h];
  double sj = 1e300;
  for (int c = 0; c < 8; ++c) {
    Eigen::Matrix3d E;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = m.vertices[x[kCornerNeighbours[c][k]]] - m.vertices[x[c]];
      const double n = e.norm();
      if (!(n > 0)) return -1;  // a collapsed edge
      E.col(k) = e / n;
    }
    sj = std::min(sj, E.determinant());
  }
  return sj;
}

double hex_volume(const HexMesh& m, int h) {
  const Hex& x = m.hexes[h];
  static const int kSign[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                  {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  const double g = 1.0 / std::sqrt(3.0);
  double vol = 0;
  for (int a = 0; a < 8; ++a) {  // Gauss points (+-g, +-g, +-g), weight 1 each on [-1, 1]^3
    const double p[3] = {kSign[a][0] * g, kSign[a][1] * g, kSign[a][2] * g};
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (int c = 0; c < 8; ++c) {
      double dN[3];
      for (int d = 0; d < 3; ++d) {
        dN[d] = kSign[c][d] / 8.0;
        for (int e = 0; e < 3; ++e) if (e != d) dN[d] *= 1 + kSign[c][e] * p[e];
      }
      for (int d = 0; d < 3; ++d) J.col(d) += dN[d] * m.vertices[x[c]];
    }
    vol += J.determinant();
  }
  return vol;
}

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Closest point by regions (Ericson, Real-Time Collision Detection, Sec. 5.1.5).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double den = 1 / (va + vb + vc);
  return (p - (a + ab * (vb * den) + ac * (vc * den))).norm();
}

HexQuality3D hex_quality_3d(const HexMesh& M, const TetMesh& mesh, const TetTopology& topo) {
  HexQuality3D q;
  q.hexes = M.num_hexes();
  q.vertices = M.num_vertices();
  for (int k = 0; k < mesh.num_facets(); ++k) q.reference_volume += mesh.volume(k);
  q.sj_histogram.clear();
  std::vector<int> bins(20, 0);
  q.sj_min = q.hexes ? 1e300 : 0;
  double sum = 0;
  for (int h = 0; h < q.hexes; ++h) {
    const double s = hex_scaled_jacobian(M, h);
    q.sj_min = std::min(q.sj_min, s);
    sum += s;
    ++bins[std::clamp(static_cast<int>(std::floor((s + 1) / 0.1)), 0, 19)];
    q.volume += hex_volume(M, h);
    // corners with scaled Jacobian <= 0
    const Hex& x = M.hexes[h];
    for (int c = 0; c < 8; ++c) {
      Eigen::Matrix3d E;
      for (int k = 0; k < 3; ++k) E.col(k) = M.vertices[x[kCornerNeighbours[c][k]]] - M.vertices[x[c]];
      if (!(E.determinant() > 0)) ++q.non_positive_corners;
    }
  }
  q.sj_mean = q.hexes ? sum / q.hexes : 0;
  for (int b = 0; b < 20; ++b) q.sj_histogram.push_back({(b - 9) / 10.0, bins[b]});
  q.volume_error = q.reference_volume > 0 ? std::abs(q.volume - q.reference_volume) / q.reference_volume : 1;

  // Faces and edges.
  std::map<std::array<int, 4>, int> faces;
  for (const Hex& x : M.hexes)
    for (const auto& f : hex_faces()) {
      std::array<int, 4> s = {x[f[0]], x[f[1]], x[f[2]], x[f[3]]};
      std::sort(s.begin(), s.end());
      ++faces[s];
    }
  std::vector<char> bvert(M.num_vertices(), 0);
  std::map<std::pair<int, int>, int> edges;
  std::map<std::pair<int, int>, char> bedge;
  for (const auto& [f, n] : faces) {
    if (n > 2) ++q.non_manifold_faces;
  }
  for (const Hex& x : M.hexes) {
    for (const auto& f : hex_faces()) {
      std::array<int, 4> s = {x[f[0]], x[f[1]], x[f[2]], x[f[3]]};
      std::sort(s.begin(), s.end());
      if (faces[s] != 1) continue;
      for (int i = 0; i < 4; ++i) {
        const int a = x[f[i]], b = x[f[(i + 1) % 4]];
        bvert[a] = 1;
        bedge[{std::min(a, b), std::max(a, b)}] = 1;
      }
    }
    for (const auto& e : hex_edges()) ++edges[{std::min(x[e[0]], x[e[1]]), std::max(x[e[0]], x[e[1]])}];
  }
  for (const auto& [e, n] : edges) {
    if (bedge.count(e)) ++q.boundary_edge_valence[n];
    else if (n != 4) ++q.interior_irregular_edges[n];
  }
  // Boundary distance (brute force with a bounding-box test).
  const int nb = static_cast<int>(topo.boundary_tri.size());
  std::vector<std::pair<Vec3, Vec3>> box(nb);
  for (int j = 0; j < nb; ++j) {
    const Tri& t = topo.boundary_tri[j];
    box[j] = {mesh.vertices[t[0]].cwiseMin(mesh.vertices[t[1]]).cwiseMin(mesh.vertices[t[2]]),
              mesh.vertices[t[0]].cwiseMax(mesh.vertices[t[1]]).cwiseMax(mesh.vertices[t[2]])};
  }
  for (int v = 0; v < M.num_vertices(); ++v) {
    if (!bvert[v]) continue;
    ++q.boundary_vertices;
    const Vec3& p = M.vertices[v];
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < nb; ++j) {
      const Vec3 d = (box[j].first - p).cwiseMax(p - box[j].second).cwiseMax(Vec3::Zero());
      if (d.norm() >= best) continue;
      const Tri& t = topo.boundary_tri[j];
      best = std::min(best, point_triangle_distance(p, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]));
    }
    q.boundary_distance = std::max(q.boundary_distance, best);
  }
  return q;
}

}  // namespace skewframe
