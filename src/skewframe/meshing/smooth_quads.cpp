// Smart Laplacian smoothing of a quad mesh, planar or on a surface (see smooth_quads.h).
#include "skewframe/meshing/smooth_quads.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "skewframe/meshing/quad_quality.h"

namespace skewframe {

namespace {

// What a move changes of one vertex (a surface vertex's point, normal and host too).
struct VertexState {
  Vec2 vertex;
  Vec3 point = Vec3::Zero(), normal = Vec3::Zero();
  int host = -1;
};
VertexState snapshot(const QuadMesh2D& M, int v) {
  VertexState s{M.vertices[v]};
  if (M.is_surface()) {
    s.point = M.points[v];
    s.normal = M.normals[v];
    s.host = M.host[v];
  }
  return s;
}
void restore(QuadMesh2D& M, int v, const VertexState& s) {
  M.vertices[v] = s.vertex;
  if (M.is_surface()) {
    M.points[v] = s.point;
    M.normals[v] = s.normal;
    M.host[v] = s.host;
  }
}

// Where a vertex moves. PlaneSpace: in the plane of a planar mesh (M.vertices).
struct PlaneSpace {
  QuadMesh2D& M;
  using P = Vec2;
  void begin(int) {}
  P get(int v) const { return M.vertices[v]; }
  void set(int v, const P& p) { M.vertices[v] = p; }
  P dir(double ang) const { return P(std::cos(ang), std::sin(ang)); }
};

// On a curved surface: a point moved in the tangent plane of the vertex's normal is put
// back on the triangle mesh at its closest point, searched from the vertex's host
// triangle over edge-adjacent triangles (never across a feature or boundary edge); its
// host, normal and plane coordinates follow.
struct SurfaceSpace {
  QuadMesh2D& M;
  const TriMesh2D& domain;
  const TriTopology& topo;
  const std::vector<char>& barrier;  // per domain edge: feature or boundary
  using P = Vec3;
  Vec3 e1 = Vec3::UnitX(), e2 = Vec3::UnitY();
  void begin(int v) {
    const Vec3 n = M.normals[v];
    e1 = n.unitOrthogonal();
    e2 = n.cross(e1);
  }
  P get(int v) const { return M.points[v]; }
  P dir(double ang) const { return std::cos(ang) * e1 + std::sin(ang) * e2; }
  Vec3 closest_on_triangle(int t, const Vec3& p) const {
    const auto& f = domain.triangles[t];
    const Vec3 a = domain.point3d(f[0]), b = domain.point3d(f[1]), c = domain.point3d(f[2]);
    const Vec3 n = (b - a).cross(c - a);
    const double nn = n.squaredNorm();
    if (nn > 0) {
      const Vec3 q = p - n * (n.dot(p - a) / nn);
      const double u = n.dot((b - a).cross(q - a)), w = n.dot((c - b).cross(q - b)), x = n.dot((a - c).cross(q - c));
      if (u >= 0 && w >= 0 && x >= 0) return q;
    }
    auto on_segment = [&](const Vec3& s, const Vec3& e) {
      const Vec3 d = e - s;
      const double l = std::clamp((p - s).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
      return Vec3(s + l * d);
    };
    Vec3 best = on_segment(a, b);
    for (const Vec3& q : {on_segment(b, c), on_segment(c, a)})
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    return best;
  }
  void set(int v, const P& p) {
    const int h0 = M.host[v];
    // Triangles nearer than the move's length (and the host's neighbours) are searched.
    const double reach = 1.5 * (p - M.points[v]).norm() + 1e-12;
    std::vector<int> stack{h0}, seen{h0};
    int best_t = h0;
    Vec3 best_q = closest_on_triangle(h0, p);
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int e : topo.tri_edges[t]) {
        if (barrier[e]) continue;
        const int o = topo.edge_tris[e][0] == t ? topo.edge_tris[e][1] : topo.edge_tris[e][0];
        if (o < 0 || std::find(seen.begin(), seen.end(), o) != seen.end()) continue;
        seen.push_back(o);
        const Vec3 q = closest_on_triangle(o, p);
        if ((q - p).squaredNorm() < (best_q - p).squaredNorm()) { best_q = q; best_t = o; }
        if ((q - p).norm() <= reach || t == h0) stack.push_back(o);
      }
    }
    M.points[v] = best_q;
    M.host[v] = best_t;
    M.normals[v] = domain.normal(best_t);
    M.vertices[v] = domain.plane.to2d(best_q);
  }
};

// Smart Laplacian smoothing (smooth_quads.h) in either space; `fixed` vertices stay.
template <class Space>
int smart_smooth(QuadMesh2D& M, const SmoothOptions& opt, Space& space, std::vector<char> fixed) {
  using P = typename Space::P;
  const int nv = M.num_vertices();
  std::vector<std::vector<int>> vq(nv);
  std::vector<std::set<int>> nb(nv);
  std::map<std::pair<int, int>, int> edge_count;
  for (int q = 0; q < M.num_quads(); ++q)
    for (int i = 0; i < 4; ++i) {
      const int a = M.quads[q][i], b = M.quads[q][(i + 1) % 4];
      vq[a].push_back(q);
      nb[a].insert(b);
      nb[b].insert(a);
      ++edge_count[{std::min(a, b), std::max(a, b)}];
    }
  fixed.resize(nv, 0);
  for (const auto& [e, c] : edge_count) if (c == 1) fixed[e.first] = fixed[e.second] = 1;
  auto local_min = [&](int v) {
    double m = 1e300;
    for (int q : vq[v]) m = std::min(m, quad_scaled_jacobian(M, q));
    return m;
  };
  int moves = 0;
  for (int it = 0; it < opt.iterations; ++it) {
    int moved = 0;
    for (int v = 0; v < nv; ++v) {
      if (fixed[v] || nb[v].empty() || vq[v].empty()) continue;
      const double before = local_min(v);
      if (before >= opt.threshold) continue;
      space.begin(v);
      P c = P::Zero();
      for (int w : nb[v]) c += space.get(w);
      c /= static_cast<double>(nb[v].size());
      const P old = space.get(v);
      const VertexState saved = snapshot(M, v);
      // Laplacian step (full, then shorter); failing that, a pattern search: steps in
      // eight directions, halving the step length, while the smallest scaled Jacobian of
      // the vertex's quads rises (the optimization half of Freitag's combination).
      bool accepted = false;
      for (double t : {1.0, 0.5, 0.25}) {
        restore(M, v, saved);
        space.set(v, old + t * (c - old));
        if (local_min(v) > before + 1e-6) { accepted = true; break; }
      }
      if (!accepted) {
        restore(M, v, saved);
        double reach = 0;
        for (int w : nb[v]) reach += (space.get(w) - old).norm();
        double step = 0.25 * reach / static_cast<double>(nb[v].size());
        double best = before;
        VertexState best_state = saved;
        P best_pos = old;
        for (int k = 0; k < 6; ++k, step *= 0.5) {
          bool improved = true;
          while (improved) {
            improved = false;
            const P base = best_pos;
            for (int d = 0; d < 8; ++d) {
              const double ang = d * 0.25 * 3.14159265358979323846;
              restore(M, v, saved);
              space.set(v, base + step * space.dir(ang));
              const double q = local_min(v);
              if (q > best + 1e-6) { best = q; best_pos = base + step * space.dir(ang); best_state = snapshot(M, v); improved = true; }
            }
          }
        }
        restore(M, v, best_state);
        accepted = best > before + 1e-6;
      }
      if (accepted) ++moved;
    }
    moves += moved;
    if (moved == 0) break;
  }
  return moves;
}

}  // namespace

int smooth_quads_2d(QuadMesh2D& M, const SmoothOptions& opt) {
  PlaneSpace space{M};
  return smart_smooth(M, opt, space, {});
}

int smooth_quads_surface(QuadMesh2D& M, const TriMesh2D& domain, const TriTopology& topo,
                         const std::vector<int>& feature_edges, const SmoothOptions& opt) {
  std::vector<char> barrier(topo.edges.size(), 0);
  for (int e : topo.boundary_edges) barrier[e] = 1;
  for (int e : feature_edges) barrier[e] = 1;
  // Vertices on the boundary, on a feature curve (within 1e-9 of the largest coordinate
  // of a barrier edge around the host: the extraction puts them on the edge, to
  // round-off) or without a host stay where the extraction put them.
  double scale = 0;
  for (const Vec3& p : M.points) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double tol = 1e-9 * std::max(scale, 1e-300);
  std::vector<char> fixed(M.num_vertices(), 0);
  for (int v = 0; v < M.num_vertices(); ++v) {
    const int h = M.host[v];
    if (M.boundary_vertex[v] || h < 0) { fixed[v] = 1; continue; }
    for (int corner : domain.triangles[h])
      for (int t : topo.vertex_tris[corner])
        for (int e : topo.tri_edges[t]) {
          if (!barrier[e] || fixed[v]) continue;
          const Vec3 a = domain.point3d(topo.edges[e][0]), d = domain.point3d(topo.edges[e][1]) - a;
          const double l = std::clamp((M.points[v] - a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
          if ((a + l * d - M.points[v]).norm() <= tol) fixed[v] = 1;
        }
  }
  SurfaceSpace space{M, domain, topo, barrier};
  return smart_smooth(M, opt, space, fixed);
}

}  // namespace skewframe
