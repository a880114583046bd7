// Quad mesh quality measures (see quad_quality.h).
#include "skewframe/meshing/quad_quality.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace skewframe {

namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

template <class V>
double segment_distance(const V& p, const V& a, const V& b) {
  const V d = b - a;
  const double l2 = d.squaredNorm();
  const double s = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + s * d - p).norm();
}

// Uniform bucket grid over the triangles' bounding boxes for point location.
class TriLocator {
 public:
  explicit TriLocator(const TriMesh2D& m) : m_(m) {
    lo_ = hi_ = m.vertices.empty() ? Vec2(0, 0) : m.vertices[0];
    for (const auto& p : m.vertices) { lo_ = lo_.cwiseMin(p); hi_ = hi_.cwiseMax(p); }
    n_ = std::max(1, static_cast<int>(std::sqrt(double(m.num_facets()) / 2)));
    cell_ = (hi_ - lo_) / n_;
    cell_ = cell_.cwiseMax(Vec2(1e-300, 1e-300));
    buckets_.assign(n_ * n_, {});
    for (int t = 0; t < m.num_facets(); ++t) {
      Vec2 a = m.vertices[m.triangles[t][0]], b = a;
      for (int k = 1; k < 3; ++k) { a = a.cwiseMin(m.vertices[m.triangles[t][k]]); b = b.cwiseMax(m.vertices[m.triangles[t][k]]); }
      const auto [i0, j0] = index(a);
      const auto [i1, j1] = index(b);
      for (int i = i0; i <= i1; ++i) for (int j = j0; j <= j1; ++j) buckets_[i * n_ + j].push_back(t);
    }
  }
  // The triangle containing p (or the nearest by barycentric violation), -1 if none near.
  int locate(const Vec2& p) const {
    const auto [i, j] = index(p);
    int best = -1;
    double bv = 1e300;
    for (int t : buckets_[i * n_ + j]) {
      const auto& f = m_.triangles[t];
      const Vec2 &a = m_.vertices[f[0]], &b = m_.vertices[f[1]], &c = m_.vertices[f[2]];
      const double A = cross2(b - a, c - a);
      const double l0 = cross2(b - p, c - p) / A, l1 = cross2(c - p, a - p) / A, l2 = 1 - l0 - l1;
      const double viol = std::max({0.0, -l0, -l1, -l2});
      if (viol < bv) { bv = viol; best = t; }
    }
    return best;
  }

 private:
  std::pair<int, int> index(const Vec2& p) const {
    const int i = std::clamp(static_cast<int>((p.x() - lo_.x()) / cell_.x()), 0, n_ - 1);
    const int j = std::clamp(static_cast<int>((p.y() - lo_.y()) / cell_.y()), 0, n_ - 1);
    return {i, j};
  }
  const TriMesh2D& m_;
  Vec2 lo_, hi_, cell_;
  int n_ = 1;
  std::vector<std::vector<int>> buckets_;
};

}  // namespace

double scaled_jacobian(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const Vec2 v[4] = {a, b, c, d};
  double sj = 1e300;
  for (int i = 0; i < 4; ++i) {
    const Vec2 en = v[(i + 1) % 4] - v[i], ep = v[(i + 3) % 4] - v[i];
    const double l = en.norm() * ep.norm();
    sj = std::min(sj, l > 0 ? cross2(en, ep) / l : -1.0);
  }
  return sj;
}

double scaled_jacobian(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& n) {
  const Vec3 u = n.normalized();
  const Vec3 v[4] = {a, b, c, d};
  double sj = 1e300;
  for (int i = 0; i < 4; ++i) {
    const Vec3 en = v[(i + 1) % 4] - v[i], ep = v[(i + 3) % 4] - v[i];
    const double l = en.norm() * ep.norm();
    sj = std::min(sj, l > 0 ? en.cross(ep).dot(u) / l : -1.0);
  }
  return sj;
}

Vec3 quad_normal(const QuadMesh2D& Q, int i) {
  const auto& q = Q.quads[i];
  if (!Q.is_surface()) return Q.plane.normal;
  const Vec3 &a = Q.points[q[0]], &b = Q.points[q[1]], &c = Q.points[q[2]], &d = Q.points[q[3]];
  const Vec3 n = Q.normals[q[0]] + Q.normals[q[1]] + Q.normals[q[2]] + Q.normals[q[3]];
  Vec3 w = (c - a).cross(d - b);
  if (!(w.norm() > 0)) return n.normalized();
  w.normalize();
  return w.dot(n) >= 0 ? w : Vec3(-w);
}

double quad_scaled_jacobian(const QuadMesh2D& Q, int i) {
  const auto& q = Q.quads[i];
  if (!Q.is_surface()) return scaled_jacobian(Q.vertices[q[0]], Q.vertices[q[1]], Q.vertices[q[2]], Q.vertices[q[3]]);
  return scaled_jacobian(Q.points[q[0]], Q.points[q[1]], Q.points[q[2]], Q.points[q[3]], quad_normal(Q, i));
}

QuadQuality2D measure_quads_2d(const QuadMesh2D& Q, const TriMesh2D& domain,
                               const TriTopology& topo, const std::vector<int>& corners,
                               const FrameField2D* field) {
  QuadQuality2D R;
  R.quads = Q.num_quads();
  const int nv = Q.num_vertices();
  // Edges and their quad counts.
  std::unordered_map<long long, int> edge_count;
  for (const auto& q : Q.quads)
    for (int i = 0; i < 4; ++i) {
      const int a = q[i], b = q[(i + 1) % 4];
      ++edge_count[(long long)std::min(a, b) * nv + std::max(a, b)];
    }
  std::vector<int> valence(nv, 0);
  std::vector<char> boundary(nv, 0), used(nv, 0);
  for (const auto& q : Q.quads) for (int v : q) used[v] = 1;
  for (const auto& [k, c] : edge_count) {
    const int a = static_cast<int>(k / nv), b = static_cast<int>(k % nv);
    ++valence[a];
    ++valence[b];
    if (c == 1) boundary[a] = boundary[b] = 1;
  }
  // Corners of the domain and which quad vertices sit on them.
  const double tol = 1e-6 * std::max(domain.bbox_diagonal(), 1e-300);
  std::vector<char> is_corner(nv, 0);
  R.corners = static_cast<int>(corners.size());
  const bool surface = Q.is_surface();
  for (int c : corners) {
    bool kept = false;
    for (int v = 0; v < nv; ++v) {
      const double d = surface ? (Q.points[v] - domain.points[c]).norm() : (Q.vertices[v] - domain.vertices[c]).norm();
      if (used[v] && d < tol) { kept = true; is_corner[v] = 1; }
    }
    R.corners_kept += kept;
  }
  for (int v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    ++R.vertices;
    if (boundary[v]) {
      ++R.boundary_vertices;
      if (!is_corner[v] && valence[v] != 3) { ++R.boundary_irregular[valence[v]]; ++R.irregular_boundary; }
      double dmin = 1e300;
      for (int e : topo.boundary_edges)
        dmin = std::min(dmin, surface ? segment_distance(Q.points[v], domain.points[topo.edges[e][0]], domain.points[topo.edges[e][1]])
                                      : segment_distance(Q.vertices[v], domain.vertices[topo.edges[e][0]], domain.vertices[topo.edges[e][1]]));
      R.boundary_distance = std::max(R.boundary_distance, dmin);
    } else if (valence[v] != 4) {
      ++R.interior_irregular[valence[v]];
      ++R.irregular_interior;
    }
  }
  // Scaled Jacobian and area.
  R.sj_bins = {0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  R.sj_histogram.assign(R.sj_bins.size(), 0);
  R.sj_min = R.quads ? 1e300 : 0;
  double sum = 0;
  for (int i = 0; i < Q.num_quads(); ++i) {
    const auto& q = Q.quads[i];
    const double sj = quad_scaled_jacobian(Q, i);
    R.sj_min = std::min(R.sj_min, sj);
    sum += sj;
    if (sj <= 0) ++R.inverted;
    int bin = sj <= 0 ? 0 : std::min(10, static_cast<int>(std::ceil(sj * 10 - 1e-12)));
    ++R.sj_histogram[std::max(bin, 0)];
    if (surface) {
      const Vec3 &a = Q.points[q[0]], &b = Q.points[q[1]], &c = Q.points[q[2]], &d = Q.points[q[3]];
      const Vec3 va = 0.5 * (c - a).cross(d - b);  // the vector area of a (skew) quad
      const Vec3 n = Q.normals[q[0]] + Q.normals[q[1]] + Q.normals[q[2]] + Q.normals[q[3]];
      R.area += va.dot(n) >= 0 ? va.norm() : -va.norm();
    } else {
      const Vec2 &a = Q.vertices[q[0]], &b = Q.vertices[q[1]], &c = Q.vertices[q[2]], &d = Q.vertices[q[3]];
      R.area += 0.5 * (cross2(a, b) + cross2(b, c) + cross2(c, d) + cross2(d, a));
    }
  }
  R.sj_mean = R.quads ? sum / R.quads : 0;
  // Alignment with the field.
  if (field && surface) {
    double s = 0, mx = 0;
    int n = 0;
    for (const auto& [k, c] : edge_count) {
      const int a = static_cast<int>(k / nv), b = static_cast<int>(k % nv);
      const Vec3 m = 0.5 * (Q.points[a] + Q.points[b]);
      int t = Q.host[a];
      if (Q.host[b] >= 0 && (t < 0 || (domain.centroid3d(Q.host[b]) - m).norm() < (domain.centroid3d(t) - m).norm())) t = Q.host[b];
      const Vec2 d = t >= 0 ? domain.local(t, Q.points[b] - Q.points[a]) : Vec2(0, 0);
      if (t < 0 || d.norm() == 0) continue;
      const double ang = std::atan2(d.y(), d.x());
      double dev = 1e300;
      for (const Vec2& xb : {field->ub[t], field->vb[t]}) {
        double x = std::abs(ang - line_angle(xb));
        x = std::fmod(x, kPi);
        if (x > kPi / 2) x = kPi - x;
        dev = std::min(dev, x);
      }
      s += rad2deg(dev);
      mx = std::max(mx, rad2deg(dev));
      ++n;
    }
    R.angle_dev_mean_deg = n ? s / n : 0;
    R.angle_dev_max_deg = mx;
  } else if (field) {
    TriLocator loc(domain);
    double s = 0, mx = 0;
    int n = 0;
    for (const auto& [k, c] : edge_count) {
      const int a = static_cast<int>(k / nv), b = static_cast<int>(k % nv);
      const Vec2 d = Q.vertices[b] - Q.vertices[a];
      const int t = loc.locate(0.5 * (Q.vertices[a] + Q.vertices[b]));
      if (t < 0 || d.norm() == 0) continue;
      const double ang = std::atan2(d.y(), d.x());
      double dev = 1e300;
      for (const Vec2& xb : {field->ub[t], field->vb[t]}) {
        double x = std::abs(ang - line_angle(xb));
        x = std::fmod(x, kPi);
        if (x > kPi / 2) x = kPi - x;
        dev = std::min(dev, x);
      }
      s += rad2deg(dev);
      mx = std::max(mx, rad2deg(dev));
      ++n;
    }
    R.angle_dev_mean_deg = n ? s / n : 0;
    R.angle_dev_max_deg = mx;
  }
  return R;
}

}  // namespace skewframe
