// Planar triangle mesh construction: validation, plane fitting and orientation.
#include "skewframe/mesh/tri_mesh.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "skewframe/core/errors.h"

namespace skewframe {

double TriMesh2D::area(int t) const {
  const auto& f = triangles[t];
  const Vec2 a = vertices[f[1]] - vertices[f[0]], b = vertices[f[2]] - vertices[f[0]];
  return 0.5 * (a.x() * b.y() - a.y() * b.x());
}

Vec2 TriMesh2D::centroid(int t) const {
  const auto& f = triangles[t];
  return (vertices[f[0]] + vertices[f[1]] + vertices[f[2]]) / 3.0;
}

double TriMesh2D::total_area() const {
  double s = 0;
  for (int t = 0; t < num_facets(); ++t) s += area(t);
  return s;
}

double TriMesh2D::bbox_diagonal() const {
  if (vertices.empty()) return 0;
  Vec2 lo = vertices[0], hi = vertices[0];
  for (const auto& p : vertices) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  return (hi - lo).norm();
}

namespace {

[[noreturn]] void fail(const RawMesh& raw, const std::string& what) {
  throw InputError(raw.source + ": " + what);
}

// Plane through the points: exact z = const when the input is flat in z (so that 2D
// coordinates equal the input's x, y), else the least-squares plane.
PlaneFrame fit_plane(const std::vector<Vec3>& pts) {
  PlaneFrame pf;
  Vec3 lo = pts[0], hi = pts[0], mean = Vec3::Zero();
  for (const auto& p : pts) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); mean += p; }
  mean /= double(pts.size());
  const double diag = (hi - lo).norm();
  if (hi.z() - lo.z() <= 1e-12 * std::max(diag, 1e-300)) {
    pf.origin = Vec3(0, 0, pts[0].z());
    return pf;
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Vec3 n = es.eigenvectors().col(0).normalized();
  // Deterministic sign: largest component positive.
  int k;
  n.cwiseAbs().maxCoeff(&k);
  if (n[k] < 0) n = -n;
  Vec3 e1 = Vec3::UnitX() - n * n.x();
  if (e1.norm() < 0.3) e1 = Vec3::UnitY() - n * n.y();
  e1.normalize();
  pf.origin = mean;
  pf.normal = n;
  pf.e1 = e1;
  pf.e2 = n.cross(e1);
  return pf;
}

}  // namespace

namespace detail {

void check_coordinate_range(const std::string& source, const std::vector<Vec3>& pts,
                            const std::vector<int>& raw_ids) {
  constexpr double kMax = 1e100, kMinExtent = 1e-100;
  Vec3 lo = pts[0], hi = pts[0];
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].cwiseAbs().maxCoeff() > kMax) {
      std::ostringstream os;
      os << source << ": point " << raw_ids[i] << " has a coordinate beyond 1e100 in magnitude ("
         << pts[i].cwiseAbs().maxCoeff() << "); rescale the mesh";
      throw InputError(os.str());
    }
    lo = lo.cwiseMin(pts[i]);
    hi = hi.cwiseMax(pts[i]);
  }
  const double extent = (hi - lo).cwiseAbs().maxCoeff();
  if (extent > 0 && extent < kMinExtent) {
    std::ostringstream os;
    os << source << ": the mesh is " << extent << " across, below the supported 1e-100; rescale the mesh";
    throw InputError(os.str());
  }
}

void check_duplicate_points(const std::string& source, const std::vector<Vec3>& pts,
                            const std::vector<int>& raw_ids) {
  std::vector<int> order(pts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  auto less = [&](int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (pts[a][k] != pts[b][k]) return pts[a][k] < pts[b][k];
    return raw_ids[a] < raw_ids[b];
  };
  std::sort(order.begin(), order.end(), less);
  for (std::size_t i = 1; i < order.size(); ++i) {
    const int a = order[i - 1], b = order[i];
    if (pts[a] == pts[b]) {
      std::ostringstream os;
      os << source << ": duplicate vertices: points " << raw_ids[a] << " and " << raw_ids[b]
         << " are both at (" << pts[a].x() << ", " << pts[a].y() << ", " << pts[a].z()
         << "); merge them (a slit needs a gap)";
      throw InputError(os.str());
    }
  }
}

}  // namespace detail

TriMesh2D planar_tri_mesh(const RawMesh& raw, const PlanarMeshOptions& opt) {
  if (raw.triangles.empty()) {
    std::ostringstream os;
    os << "no triangles to work on (" << raw.tets.size() << " tetrahedra, " << raw.lines.size()
       << " lines, " << raw.ignored_elements << " other elements)";
    fail(raw, os.str());
  }
  const int np = static_cast<int>(raw.points.size());
  std::vector<int> newid(np, -1);
  TriMesh2D m;
  m.source = raw.source;
  std::vector<Vec3> pts;
  for (std::size_t t = 0; t < raw.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = raw.triangles[t][k];
      if (v < 0 || v >= np) {
        fail(raw, "triangle " + std::to_string(t) + ": vertex index " + std::to_string(v) +
                      " out of range (" + std::to_string(np) + " points)");
      }
      if (newid[v] < 0) {
        const Vec3& p = raw.points[v];
        if (!p.allFinite()) fail(raw, "point " + std::to_string(v) + " has a non-finite coordinate");
        newid[v] = static_cast<int>(pts.size());
        pts.push_back(p);
        m.raw_vertex.push_back(v);
      }
    }
    const auto& f = raw.triangles[t];
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) {
      fail(raw, "triangle " + std::to_string(t) + " repeats a vertex");
    }
  }
  detail::check_coordinate_range(raw.source, pts, m.raw_vertex);
  detail::check_duplicate_points(raw.source, pts, m.raw_vertex);
  m.plane = fit_plane(pts);
  Vec3 lo = pts[0], hi = pts[0];
  for (const auto& p : pts) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  const double diag = (hi - lo).norm();
  if (!(diag > 0)) fail(raw, "all points coincide");
  double worst = 0;
  for (const auto& p : pts) worst = std::max(worst, std::abs((p - m.plane.origin).dot(m.plane.normal)));
  if (worst > opt.planarity_tolerance * diag) {
    std::ostringstream os;
    // Every edge shared by exactly two triangles: a closed surface, no boundary at all.
    std::map<std::pair<int, int>, int> uses;
    for (const auto& f : raw.triangles)
      for (int k = 0; k < 3; ++k) ++uses[std::minmax(f[k], f[(k + 1) % 3])];
    bool closed = true;
    for (const auto& [e, n] : uses) closed = closed && n == 2;
    os << (closed ? "the triangles form a closed surface with no boundary, not a planar domain"
                  : "the triangles are not in one plane")
       << " (a vertex lies " << worst << " from the best-fit plane, bounding box diagonal " << diag
       << "); only planar 2D domains are supported (curved surfaces are not)";
    fail(raw, os.str());
  }
  m.vertices.reserve(pts.size());
  for (const auto& p : pts) m.vertices.push_back(m.plane.to2d(p));
  m.triangles.reserve(raw.triangles.size());
  for (const auto& f : raw.triangles) m.triangles.push_back({newid[f[0]], newid[f[1]], newid[f[2]]});
  const double min_area = 1e-14 * diag * diag;
  for (int t = 0; t < m.num_facets(); ++t) {
    double a = m.area(t);
    if (a < 0) { std::swap(m.triangles[t][1], m.triangles[t][2]); a = -a; }
    if (!(a > min_area)) fail(raw, "triangle " + std::to_string(t) + " has zero area");
  }
  for (int v : raw.corners) {
    if (v >= 0 && v < np && newid[v] >= 0) m.corner_hints.push_back(newid[v]);
  }
  for (const auto& l : raw.lines) {
    if (l[0] >= 0 && l[0] < np && l[1] >= 0 && l[1] < np && newid[l[0]] >= 0 && newid[l[1]] >= 0) {
      m.line_hints.push_back({newid[l[0]], newid[l[1]]});
    }
  }
  return m;
}

}  // namespace skewframe
