// Triangle mesh construction: validation, plane fitting and orientation of planar
// domains; consistent orientation and tangent bases of curved surfaces (MATH.md sec. 9).
#include "skewframe/mesh/tri_mesh.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <sstream>
#include <unordered_map>

#include "skewframe/core/errors.h"

namespace skewframe {

double TriMesh2D::area(int t) const {
  const auto& f = triangles[t];
  if (is_surface()) return 0.5 * (points[f[1]] - points[f[0]]).cross(points[f[2]] - points[f[0]]).norm();
  const Vec2 a = vertices[f[1]] - vertices[f[0]], b = vertices[f[2]] - vertices[f[0]];
  return 0.5 * (a.x() * b.y() - a.y() * b.x());
}

Vec2 TriMesh2D::centroid(int t) const {
  const auto& f = triangles[t];
  return (vertices[f[0]] + vertices[f[1]] + vertices[f[2]]) / 3.0;
}

Vec3 TriMesh2D::centroid3d(int t) const {
  const auto& f = triangles[t];
  if (!is_surface()) return plane.to3d(centroid(t));
  return (points[f[0]] + points[f[1]] + points[f[2]]) / 3.0;
}

double TriMesh2D::corner_angle(int t, int k) const {
  const auto& f = triangles[t];
  const int v = f[k], p = f[(k + 1) % 3], q = f[(k + 2) % 3];
  if (!is_surface()) {
    const Vec2 a = vertices[p] - vertices[v], b = vertices[q] - vertices[v];
    return std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b));
  }
  const Vec3 a = points[p] - points[v], b = points[q] - points[v];
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double TriMesh2D::connection_angle(int i, int j, int a, int b) const {
  if (!is_surface()) return 0;
  const Vec2 ei = tangent(i, a, b), ej = tangent(j, a, b);
  double t = std::atan2(ej.y(), ej.x()) - std::atan2(ei.y(), ei.x());
  if (t > kPi) t -= 2 * kPi;
  if (t <= -kPi) t += 2 * kPi;
  // The pairs of the bases' spanning tree (finish_surface) turn by round-off only.
  if (std::abs(t) < 1e-12) t = 0;
  return t;
}

double TriMesh2D::total_area() const {
  double s = 0;
  for (int t = 0; t < num_facets(); ++t) s += area(t);
  return s;
}

double TriMesh2D::bbox_diagonal() const {
  if (vertices.empty()) return 0;
  if (is_surface()) {
    Vec3 lo = points[0], hi = points[0];
    for (const auto& p : points) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
    return (hi - lo).norm();
  }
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

namespace {

// The checks and the vertex renumbering shared by planar domains and surfaces: the mesh
// with source, triangles (new ids) and raw_vertex set, and the referenced points.
struct Validated {
  TriMesh2D mesh;
  std::vector<Vec3> pts;
  std::vector<int> newid;
  double diag = 0;
};

Validated validate(const RawMesh& raw) {
  if (raw.triangles.empty()) {
    std::ostringstream os;
    os << "no triangles to work on (" << raw.tets.size() << " tetrahedra, " << raw.lines.size()
       << " lines, " << raw.ignored_elements << " other elements)";
    fail(raw, os.str());
  }
  const int np = static_cast<int>(raw.points.size());
  Validated V;
  V.newid.assign(np, -1);
  TriMesh2D& m = V.mesh;
  m.source = raw.source;
  std::vector<Vec3>& pts = V.pts;
  for (std::size_t t = 0; t < raw.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = raw.triangles[t][k];
      if (v < 0 || v >= np) {
        fail(raw, "triangle " + std::to_string(t) + ": vertex index " + std::to_string(v) +
                      " out of range (" + std::to_string(np) + " points)");
      }
      if (V.newid[v] < 0) {
        const Vec3& p = raw.points[v];
        if (!p.allFinite()) fail(raw, "point " + std::to_string(v) + " has a non-finite coordinate");
        V.newid[v] = static_cast<int>(pts.size());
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
  Vec3 lo = pts[0], hi = pts[0];
  for (const auto& p : pts) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  V.diag = (hi - lo).norm();
  if (!(V.diag > 0)) fail(raw, "all points coincide");
  m.triangles.reserve(raw.triangles.size());
  for (const auto& f : raw.triangles) m.triangles.push_back({V.newid[f[0]], V.newid[f[1]], V.newid[f[2]]});
  return V;
}

// Largest distance of a point from the plane.
double plane_deviation(const std::vector<Vec3>& pts, const PlaneFrame& pf) {
  double worst = 0;
  for (const auto& p : pts) worst = std::max(worst, std::abs((p - pf.origin).dot(pf.normal)));
  return worst;
}

// Corner and line hints of the file in the mesh's vertex ids.
void carry_hints(const RawMesh& raw, const std::vector<int>& newid, TriMesh2D& m) {
  const int np = static_cast<int>(raw.points.size());
  for (int v : raw.corners) {
    if (v >= 0 && v < np && newid[v] >= 0) m.corner_hints.push_back(newid[v]);
  }
  for (const auto& l : raw.lines) {
    if (l[0] >= 0 && l[0] < np && l[1] >= 0 && l[1] < np && newid[l[0]] >= 0 && newid[l[1]] >= 0) {
      m.line_hints.push_back({newid[l[0]], newid[l[1]]});
    }
  }
  if (raw.triangle_tags.size() == raw.triangles.size() && m.triangles.size() == raw.triangles.size())
    m.triangle_tags = raw.triangle_tags;
}

TriMesh2D finish_planar(const RawMesh& raw, Validated V) {
  TriMesh2D& m = V.mesh;
  m.vertices.reserve(V.pts.size());
  for (const auto& p : V.pts) m.vertices.push_back(m.plane.to2d(p));
  const double min_area = 1e-14 * V.diag * V.diag;
  for (int t = 0; t < m.num_facets(); ++t) {
    double a = m.area(t);
    if (a < 0) { std::swap(m.triangles[t][1], m.triangles[t][2]); a = -a; }
    if (!(a > min_area)) fail(raw, "triangle " + std::to_string(t) + " has zero area");
  }
  carry_hints(raw, V.newid, m);
  return std::move(m);
}

// A vertex as the input numbers it, for messages.
std::string raw_point(const TriMesh2D& m, int v) { return std::to_string(m.raw_vertex[v]); }

// The triangles on each edge of a surface: up to two, and how many (throws on an edge
// of three or more). Keyed by the undirected edge, so it stays valid when triangles are
// turned over.
struct EdgeUses {
  int nv = 0;
  std::unordered_map<long long, std::array<int, 3>> by_edge;  // {first, second or -1, count}
  long long key(int a, int b) const { return (long long)std::min(a, b) * nv + std::max(a, b); }
  const std::array<int, 3>& at(int a, int b) const { return by_edge.at(key(a, b)); }
};

EdgeUses edge_uses(const RawMesh& raw, const TriMesh2D& m) {
  const int nf = m.num_facets();
  EdgeUses E;
  E.nv = m.num_vertices();
  E.by_edge.reserve(std::size_t(nf) * 2);
  for (int t = 0; t < nf; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      auto [it, inserted] = E.by_edge.try_emplace(E.key(a, b), std::array<int, 3>{t, -1, 1});
      if (inserted) continue;
      auto& u = it->second;
      if (u[2] == 2) {
        fail(raw, "non-manifold edge between points " + raw_point(m, std::min(a, b)) + " and " +
                      raw_point(m, std::max(a, b)) + " (triangles " + std::to_string(u[0]) + ", " +
                      std::to_string(u[1]) + " and " + std::to_string(t) + " share it); only manifold surfaces are supported");
      }
      u[1] = t;
      u[2] = 2;
    }
  }
  return E;
}

// Breadth-first over the facets from s through the edges: side(t, a, b, o) is called for
// every side a -> b of every facet t reached, o the other triangle on that edge (-1 on a
// boundary edge); o is entered (once) when side returns true.
template <class Side>
void breadth_first(const TriMesh2D& m, const EdgeUses& E, int s, Side side) {
  std::queue<int> q;
  q.push(s);
  while (!q.empty()) {
    const int t = q.front();
    q.pop();
    for (int k = 0; k < 3; ++k) {
      const int a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      const auto& u = E.at(a, b);
      const int o = u[2] < 2 ? -1 : u[0] == t ? u[1] : u[0];
      if (side(t, a, b, o)) q.push(o);
    }
  }
}

// Orients the triangles of a surface consistently (breadth-first over shared edges, per
// component), outward on closed components (positive enclosed volume). Throws on
// non-orientable components.
void orient_surface(const RawMesh& raw, TriMesh2D& m, const EdgeUses& E) {
  const int nf = m.num_facets();
  // Does triangle t run the directed edge a -> b?
  auto runs = [&](int t, int a, int b) {
    const auto& f = m.triangles[t];
    for (int k = 0; k < 3; ++k)
      if (f[k] == a && f[(k + 1) % 3] == b) return true;
    return false;
  };
  std::vector<int> comp(nf, -1);
  int ncomp = 0;
  for (int s = 0; s < nf; ++s) {
    if (comp[s] >= 0) continue;
    std::vector<int> members{s};
    comp[s] = ncomp;
    bool closed = true;
    breadth_first(m, E, s, [&](int t, int a, int b, int n) {
      if (n < 0) { closed = false; return false; }
      // Consistent: the neighbour runs the shared edge b -> a.
      const bool consistent = !runs(n, a, b);
      if (comp[n] < 0) {
        comp[n] = ncomp;
        if (!consistent) std::swap(m.triangles[n][1], m.triangles[n][2]);
        members.push_back(n);
        return true;
      }
      if (!consistent) {
        fail(raw, "the surface is not orientable (a Moebius strip or the like: triangles " +
                      std::to_string(t) + " and " + std::to_string(n) + " cannot be oriented alike)");
      }
      return false;
    });
    if (closed) {
      double vol = 0;
      for (int t : members) {
        const auto& f = m.triangles[t];
        vol += m.points[f[0]].dot(m.points[f[1]].cross(m.points[f[2]]));
      }
      if (vol < 0)
        for (int t : members) std::swap(m.triangles[t][1], m.triangles[t][2]);
    }
    ++ncomp;
  }
}

TriMesh2D finish_surface(const RawMesh& raw, Validated V) {
  TriMesh2D& m = V.mesh;
  m.points = V.pts;
  m.vertices.reserve(V.pts.size());
  for (const auto& p : V.pts) m.vertices.push_back(m.plane.to2d(p));
  const EdgeUses E = edge_uses(raw, m);
  orient_surface(raw, m, E);
  const double min_area = 1e-14 * V.diag * V.diag;
  const int nf = m.num_facets();
  m.basis.resize(nf);
  for (int t = 0; t < nf; ++t) {
    const auto& f = m.triangles[t];
    const Vec3 a = m.points[f[1]] - m.points[f[0]], b = m.points[f[2]] - m.points[f[0]];
    const Vec3 c = a.cross(b);
    if (!(0.5 * c.norm() > min_area)) fail(raw, "triangle " + std::to_string(t) + " has zero area");
    TangentBasis& B = m.basis[t];
    B.n = c.normalized();
    B.e1 = a.normalized();
    B.e2 = B.n.cross(B.e1);
  }
  // The gauge (MATH.md sec. 9): the first facet of each component keeps e1 along its
  // first edge; every other facet takes its breadth-first parent's e1 transported
  // across their shared edge (the edge has the same angle in both bases). The pairs
  // of that spanning tree then have connection angle 0 (TriMesh2D::connection_angle),
  // so the solvers transport coefficients across the other pairs only. Those turn by
  // the holonomy of the cycle each closes (the angle defects it encloses): by round-off
  // alone on a developable surface such as a plate bent along straight rulings, which
  // then has no turning pair at all. Any gauge gives the same fields; this one saves
  // work.
  std::vector<char> seen(nf, 0);
  for (int s = 0; s < nf; ++s) {
    if (seen[s]) continue;
    seen[s] = 1;
    breadth_first(m, E, s, [&](int t, int a, int b, int o) {
      if (o < 0 || seen[o]) return false;
      seen[o] = 1;
      // d at angle alpha in t's basis; o's e1 is d turned by -alpha about o's normal.
      const Vec3 d = (m.points[b] - m.points[a]).normalized();
      const double alpha = std::atan2(d.dot(m.basis[t].e2), d.dot(m.basis[t].e1));
      TangentBasis& B = m.basis[o];
      const Vec3 w = B.n.cross(d);
      B.e1 = (std::cos(alpha) * d - std::sin(alpha) * w).normalized();
      B.e2 = B.n.cross(B.e1);
      return true;
    });
  }
  carry_hints(raw, V.newid, m);
  return std::move(m);
}

}  // namespace

TriMesh2D planar_tri_mesh(const RawMesh& raw, const PlanarMeshOptions& opt) {
  Validated V = validate(raw);
  V.mesh.plane = fit_plane(V.pts);
  const double worst = plane_deviation(V.pts, V.mesh.plane);
  if (worst > opt.planarity_tolerance * V.diag) {
    std::ostringstream os;
    // Every edge shared by exactly two triangles: a closed surface, no boundary at all.
    std::map<std::pair<int, int>, int> uses;
    for (const auto& f : raw.triangles)
      for (int k = 0; k < 3; ++k) ++uses[std::minmax(f[k], f[(k + 1) % 3])];
    bool closed = true;
    for (const auto& [e, n] : uses) closed = closed && n == 2;
    os << (closed ? "the triangles form a closed surface with no boundary, not a planar domain"
                  : "the triangles are not in one plane")
       << " (a vertex lies " << worst << " from the best-fit plane, bounding box diagonal " << V.diag
       << "); a planar domain is needed here";
    fail(raw, os.str());
  }
  return finish_planar(raw, std::move(V));
}

TriMesh2D build_tri_mesh(const RawMesh& raw, const PlanarMeshOptions& opt) {
  Validated V = validate(raw);
  V.mesh.plane = fit_plane(V.pts);
  if (plane_deviation(V.pts, V.mesh.plane) <= opt.planarity_tolerance * V.diag) return finish_planar(raw, std::move(V));
  return finish_surface(raw, std::move(V));
}

}  // namespace skewframe
