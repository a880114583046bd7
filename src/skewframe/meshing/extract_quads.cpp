// Quad extraction from an integer-grid map (see extract_quads.h).
#include "skewframe/meshing/extract_quads.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <unordered_map>

#include "skewframe/core/errors.h"
#include "skewframe/meshing/quad_quality.h"

namespace skewframe {

namespace {

// Parametric values within kIntTol of an integer are integers (the map snaps its vertex
// values with the same tolerance); nodes closer than 10 kIntTol H are one.
constexpr double kIntTol = 1e-6;
bool is_int(double x) { return std::abs(x - std::round(x)) < kIntTol; }

// Nodes merged by position in 3D (a hash grid of cell 4 tol; z = 0 on a planar domain).
// Each keeps the surface normal and a triangle under it.
class NodeSet {
 public:
  explicit NodeSet(double tol) : tol_(tol) {}
  // `rank`: how exact p is (2: a mesh vertex, 1: on a boundary edge, 0: interpolated
  // inside); a merged node keeps the most exact position.
  int add(const Vec3& p, bool integral, bool boundary, int rank, const Vec3& n, int tri) {
    const long long cx = (long long)std::floor(p.x() / (4 * tol_)), cy = (long long)std::floor(p.y() / (4 * tol_)),
                    cz = (long long)std::floor(p.z() / (4 * tol_));
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = grid_.find(key(cx + dx, cy + dy, cz + dz));
          if (it == grid_.end()) continue;
          for (int id : it->second) {
            if ((pos[id] - p).norm() < tol_) {
              integral_[id] |= integral;
              if (rank > rank_[id]) { pos[id] = p; rank_[id] = rank; normal[id] = n; }
              boundary_[id] |= boundary;
              return id;
            }
          }
        }
    const int id = static_cast<int>(pos.size());
    pos.push_back(p);
    integral_.push_back(integral);
    boundary_.push_back(boundary);
    rank_.push_back(rank);
    normal.push_back(n);
    host.push_back(tri);
    grid_[key(cx, cy, cz)].push_back(id);
    return id;
  }
  // A node added by hand (no merge), with the normal and host of node `like`.
  int add_unmerged(const Vec3& p, int like) {
    pos.push_back(p);
    integral_.push_back(0);
    boundary_.push_back(0);
    rank_.push_back(0);
    normal.push_back(normal[like]);
    host.push_back(host[like]);
    return static_cast<int>(pos.size()) - 1;
  }
  std::vector<Vec3> pos, normal;
  std::vector<char> integral_, boundary_;
  std::vector<int> rank_, host;

 private:
  static long long key(long long x, long long y, long long z) { return x * 73856093LL ^ y * 19349663LL ^ z * 83492791LL; }
  double tol_;
  std::unordered_map<long long, std::vector<int>> grid_;
};

struct SegInfo {
  int tri = -1;
  bool left_ok[2] = {false, false};  // domain on the left of lo->hi, of hi->lo
};

struct Point {
  Vec2 param;
  Vec3 pos;
  bool boundary = false;
  int edge = -1;  // local edge index (i -> i+1) it lies on, -1 at a vertex / inside
  int vertex = -1;
};


// Cuts an even polygon (node ids, counter-clockwise) into quads, choosing among all
// quadrangulations (up to 12 corners; beyond, a fan of consecutive quads) the one with the
// largest smallest scaled Jacobian. Written by hand (a small exhaustive search).
double best_quadrangulation(const std::vector<int>& P, const std::vector<Vec3>& pos, const Vec3& nrm,
                            std::vector<Quad>* out) {
  const int n = static_cast<int>(P.size());
  if (n == 2) return 1e300;
  if (n == 4) {
    if (out) out->push_back({P[0], P[1], P[2], P[3]});
    return scaled_jacobian(pos[P[0]], pos[P[1]], pos[P[2]], pos[P[3]], nrm);
  }
  double best = -1e300;
  int ba = -1, bb = -1;
  for (int a = 2; a < n; a += 2)
    for (int b = a + 1; b < n; b += 2) {
      const double q = scaled_jacobian(pos[P[0]], pos[P[1]], pos[P[a]], pos[P[b]], nrm);
      if (q <= best) continue;
      const std::vector<int> s1(P.begin() + 1, P.begin() + a + 1), s2(P.begin() + a, P.begin() + b + 1);
      std::vector<int> s3(P.begin() + b, P.end());
      s3.push_back(P[0]);
      const double v = std::min({q, best_quadrangulation(s1, pos, nrm, nullptr), best_quadrangulation(s2, pos, nrm, nullptr),
                                 best_quadrangulation(s3, pos, nrm, nullptr)});
      if (v > best) { best = v; ba = a; bb = b; }
    }
  if (out && ba >= 0) {
    out->push_back({P[0], P[1], P[ba], P[bb]});
    const std::vector<int> s1(P.begin() + 1, P.begin() + ba + 1), s2(P.begin() + ba, P.begin() + bb + 1);
    std::vector<int> s3(P.begin() + bb, P.end());
    s3.push_back(P[0]);
    best_quadrangulation(s1, pos, nrm, out);
    best_quadrangulation(s2, pos, nrm, out);
    best_quadrangulation(s3, pos, nrm, out);
  }
  return best;
}

// The smallest scaled Jacobian of the best quadrangulation of an even polygon.
double split_score(const std::vector<int>& poly, const std::vector<Vec3>& pos, const Vec3& nrm) {
  double best = -1e300;
  for (std::size_t r = 0; r < poly.size(); ++r) {
    std::vector<int> P(poly.begin() + r, poly.end());
    P.insert(P.end(), poly.begin(), poly.begin() + r);
    best = std::max(best, best_quadrangulation(P, pos, nrm, nullptr));
  }
  return best;
}

void split_even_polygon(std::vector<int> poly, const std::vector<Vec3>& pos, const Vec3& nrm, std::vector<Quad>& pieces) {
  while (poly.size() > 12) {  // peel consecutive quads off a very large face
    pieces.push_back({poly[0], poly[1], poly[2], poly[3]});
    poly.erase(poly.begin() + 1, poly.begin() + 3);
  }
  // Try every rotation of the corner list: the search keeps edge (P0, P1) in one quad.
  double best = -1e300;
  std::size_t br = 0;
  for (std::size_t r = 0; r < poly.size(); ++r) {
    std::vector<int> P(poly.begin() + r, poly.end());
    P.insert(P.end(), poly.begin(), poly.begin() + r);
    const double v = best_quadrangulation(P, pos, nrm, nullptr);
    if (v > best) { best = v; br = r; }
  }
  std::vector<int> P(poly.begin() + br, poly.end());
  P.insert(P.end(), poly.begin(), poly.begin() + br);
  best_quadrangulation(P, pos, nrm, &pieces);
}

// The sum of the unit normals of a face's corner nodes (the plane's normal, scaled, on
// a planar domain): the side the face's corners turn counter-clockwise about.
Vec3 face_normal(const std::vector<int>& poly, const NodeSet& nodes) {
  Vec3 n = Vec3::Zero();
  for (int p : poly) n += nodes.normal[p];
  return n;
}

// A vertex on the boundary of the quad mesh that is not on the domain boundary is one
// the rounding put on a boundary iso-line: typically a singularity less than half a quad
// from the boundary, rounded onto the boundary's integer line, which collapses the
// triangles between it and the boundary (they have no parametric area, so no quad covers
// them). The map has then moved the singularity onto the boundary; the vertex is moved
// there too, to the nearest point of the triangulated boundary, and becomes a boundary
// vertex (of valence 4 for a -1/4 singularity). Only within one quad edge of the
// boundary; farther, it is left and shows in the quality's boundary distance.
void snap_to_boundary(QuadExtraction2D& R, const TriMesh2D& mesh, const TriTopology& topo, double H) {
  QuadMesh2D& M = R.mesh;
  std::map<std::pair<int, int>, int> count;
  for (const auto& q : M.quads)
    for (int i = 0; i < 4; ++i) ++count[{std::min(q[i], q[(i + 1) % 4]), std::max(q[i], q[(i + 1) % 4])}];
  std::vector<char> on_quad_boundary(M.num_vertices(), 0);
  for (const auto& [e, c] : count) if (c == 1) on_quad_boundary[e.first] = on_quad_boundary[e.second] = 1;
  for (int v = 0; v < M.num_vertices(); ++v) {
    if (!on_quad_boundary[v] || M.boundary_vertex[v]) continue;
    // 3D on a surface, the plane frame with z = 0 on a planar domain.
    auto at = [&](int u) { return mesh.is_surface() ? mesh.points[u] : Vec3(mesh.vertices[u].x(), mesh.vertices[u].y(), 0.0); };
    const Vec3 p = M.is_surface() ? M.points[v] : Vec3(M.vertices[v].x(), M.vertices[v].y(), 0.0);
    double best = 1e300;
    Vec3 target = p;
    for (int e : topo.boundary_edges) {
      const Vec3 a = at(topo.edges[e][0]), b = at(topo.edges[e][1]);
      const Vec3 d = b - a;
      const double s = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
      const Vec3 q = a + s * d;
      const double dist = (q - p).norm();
      if (dist < best) { best = dist; target = q; }
    }
    if (!(best <= H)) continue;
    if (M.is_surface()) {
      M.points[v] = target;
      M.vertices[v] = mesh.plane.to2d(target);
    } else {
      M.vertices[v] = Vec2(target.x(), target.y());
    }
    M.boundary_vertex[v] = 1;
    ++R.snapped_to_boundary;
  }
}

}  // namespace

QuadExtraction2D extract_quads_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                  const GridMap2D& map, double edge_length) {
  const int nf = mesh.num_facets(), nv = mesh.num_vertices();
  const bool surface = mesh.is_surface();
  NodeSet nodes(10 * kIntTol * edge_length);
  // Positions in 3D (z = 0 in the plane frame of a planar domain, so that the planar
  // results are those of plane geometry exactly) and surface normals: per vertex the
  // area-weighted mean of its triangles', per edge point the mean of its two triangles'.
  auto P3 = [&](int v) { return surface ? mesh.points[v] : Vec3(mesh.vertices[v].x(), mesh.vertices[v].y(), 0.0); };
  const Vec3 plane_normal = Vec3::UnitZ();
  std::vector<Vec3> vertex_normal(nv, plane_normal);
  if (surface) {
    std::fill(vertex_normal.begin(), vertex_normal.end(), Vec3::Zero());
    for (int t = 0; t < nf; ++t)
      for (int v : mesh.triangles[t]) vertex_normal[v] += mesh.area(t) * mesh.normal(t);
    for (Vec3& n : vertex_normal) n = n.norm() > 0 ? Vec3(n.normalized()) : Vec3::UnitZ();
  }
  auto tri_normal = [&](int t) { return surface ? mesh.normal(t) : plane_normal; };
  auto edge_normal = [&](int e) {
    if (!surface) return plane_normal;
    Vec3 n = mesh.normal(topo.edge_tris[e][0]);
    if (topo.edge_tris[e][1] >= 0) n += mesh.normal(topo.edge_tris[e][1]);
    return n.norm() > 0 ? Vec3(n.normalized()) : mesh.normal(topo.edge_tris[e][0]);
  };
  std::map<std::pair<int, int>, SegInfo> segs;
  auto add_seg = [&](int a, int b, int tri, bool ab_ok, bool ba_ok) {
    if (a == b) return;
    const bool flip = a > b;
    auto& s = segs[{std::min(a, b), std::max(a, b)}];
    if (s.tri < 0) s.tri = tri;
    s.left_ok[flip ? 1 : 0] |= ab_ok;
    s.left_ok[flip ? 0 : 1] |= ba_ok;
  };

  for (int t = 0; t < nf; ++t) {
    const auto& f = mesh.triangles[t];
    const auto& q = map.uv[t];
    const Vec3 X[3] = {P3(f[0]), P3(f[1]), P3(f[2])};
    Eigen::Matrix2d M;
    M.col(0) = q[1] - q[0];
    M.col(1) = q[2] - q[0];
    if (std::abs(M.determinant()) < 1e-14) continue;  // collapsed in the parametrization
    bool bnd_edge[3];
    for (int i = 0; i < 3; ++i) bnd_edge[i] = topo.is_boundary_edge(topo.tri_edges[t][i]);
    for (int c = 0; c < 2; ++c) {
      const int o = 1 - c;
      const double lo = std::min({q[0][c], q[1][c], q[2][c]}), hi = std::max({q[0][c], q[1][c], q[2][c]});
      for (double k = std::ceil(lo); k <= std::floor(hi); k += 1) {
        std::vector<Point> pts;
        for (int i = 0; i < 3; ++i) {
          if (q[i][c] == k) {
            Point p{q[i], X[i], topo.boundary_vertex[f[i]] != 0, -1, i};
            pts.push_back(p);
          }
        }
        for (int i = 0; i < 3; ++i) {
          const int j = (i + 1) % 3;
          const double di = q[i][c] - k, dj = q[j][c] - k;
          if (!(di * dj < 0)) continue;
          const double s = di / (di - dj);
          Point p;
          p.param = q[i] + s * (q[j] - q[i]);
          p.param[c] = k;
          if (is_int(p.param[o])) p.param[o] = std::round(p.param[o]);
          p.pos = X[i] + s * (X[j] - X[i]);
          p.boundary = bnd_edge[i];
          p.edge = i;
          pts.push_back(p);
        }
        if (pts.size() != 2) continue;
        if (pts[0].param[o] > pts[1].param[o]) std::swap(pts[0], pts[1]);
        const double a = pts[0].param[o], b = pts[1].param[o];
        if (!(b - a > 1e-12)) continue;
        // Does the segment run along a triangle edge (both ends vertices of it)?
        bool on_edge = false, ab_along_ccw = false;
        if (pts[0].vertex >= 0 && pts[1].vertex >= 0) {
          on_edge = true;
          ab_along_ccw = (pts[0].vertex + 1) % 3 == pts[1].vertex;
        }
        const bool seg_boundary = on_edge && bnd_edge[ab_along_ccw ? pts[0].vertex : pts[1].vertex];
        auto rank_of = [](const Point& p) { return p.vertex >= 0 ? 2 : (p.boundary ? 1 : 0); };
        auto normal_of = [&](const Point& p) {
          return p.vertex >= 0 ? vertex_normal[f[p.vertex]] : p.edge >= 0 ? edge_normal(topo.tri_edges[t][p.edge]) : tri_normal(t);
        };
        const Vec3 seg_normal = on_edge ? edge_normal(topo.tri_edges[t][ab_along_ccw ? pts[0].vertex : pts[1].vertex]) : tri_normal(t);
        std::vector<int> chain;
        chain.push_back(nodes.add(pts[0].pos, is_int(a), pts[0].boundary, rank_of(pts[0]), normal_of(pts[0]), t));
        for (double m = std::ceil(a + kIntTol); m < b - kIntTol; m += 1) {
          const Vec3 pos = pts[0].pos + (m - a) / (b - a) * (pts[1].pos - pts[0].pos);  // affine along it
          chain.push_back(nodes.add(pos, true, seg_boundary, seg_boundary ? 1 : 0, seg_normal, t));
        }
        chain.push_back(nodes.add(pts[1].pos, is_int(b), pts[1].boundary, rank_of(pts[1]), normal_of(pts[1]), t));
        for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
          if (on_edge) add_seg(chain[i], chain[i + 1], t, ab_along_ccw, !ab_along_ccw);
          else add_seg(chain[i], chain[i + 1], t, true, true);
        }
      }
    }
  }

  // Graph of segments; quad vertices are integer points and nodes of degree != 2.
  const int nn = static_cast<int>(nodes.pos.size());
  std::vector<std::vector<int>> adj(nn);
  for (const auto& [k, s] : segs) {
    adj[k.first].push_back(k.second);
    adj[k.second].push_back(k.first);
  }
  auto seg_ok = [&](int a, int b) {
    const auto& s = segs.at({std::min(a, b), std::max(a, b)});
    return s.left_ok[a < b ? 0 : 1];
  };
  std::vector<char> corner(nn, 0);
  QuadExtraction2D R;
  for (int i = 0; i < nn; ++i) {
    corner[i] = nodes.integral_[i] || adj[i].size() != 2;
    if (!nodes.integral_[i] && adj[i].size() != 2 && !adj[i].empty()) ++R.dangling_ends;
  }

  // Half-edges: chains from a quad vertex to the next.
  struct Half {
    int from, to, first, last;  // last: the node before `to`
    bool ok;
    double angle;
    std::vector<int> path;  // nodes from `from` to `to`
  };
  std::vector<Half> half;
  std::map<std::pair<int, int>, int> half_of;  // (from, first node) -> half-edge
  std::vector<std::vector<int>> out(nn);
  for (int a = 0; a < nn; ++a) {
    if (!corner[a]) continue;
    for (int n0 : adj[a]) {
      int prev = a, cur = n0, guard = 0;
      bool ok = seg_ok(a, n0);
      std::vector<int> path{a, n0};
      while (!corner[cur] && guard++ < 1000000) {
        const int nxt = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
        ok = ok && seg_ok(cur, nxt);
        prev = cur;
        cur = nxt;
        path.push_back(cur);
      }
      Half h;
      h.from = a;
      h.to = cur;
      h.first = n0;
      h.last = prev;
      h.path = path;
      h.ok = ok;
      // The plane orders the edges at a node; on a surface, its tangent plane (the
      // directions projected along the node's normal).
      const Vec3 d = nodes.pos[n0] - nodes.pos[a];
      if (surface) {
        const Vec3& nn = nodes.normal[a];
        const Vec3 e1 = (std::abs(nn.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(nn).normalized();
        const Vec3 e2 = nn.cross(e1);
        h.angle = std::atan2(d.dot(e2), d.dot(e1));
      } else {
        h.angle = std::atan2(d.y(), d.x());
      }
      half_of[{a, n0}] = static_cast<int>(half.size());
      out[a].push_back(static_cast<int>(half.size()));
      half.push_back(h);
    }
  }
  for (auto& o : out) std::sort(o.begin(), o.end(), [&](int x, int y) { return half[x].angle < half[y].angle; });
  std::vector<int> pos_in_out(half.size());
  for (int a = 0; a < nn; ++a)
    for (std::size_t i = 0; i < out[a].size(); ++i) pos_in_out[out[a][i]] = static_cast<int>(i);
  auto twin = [&](int h) { return half_of.at({half[h].to, half[h].last}); };
  auto next = [&](int h) {
    const int tw = twin(h);
    const auto& o = out[half[h].to];
    const int i = pos_in_out[tw];
    return o[(i + static_cast<int>(o.size()) - 1) % o.size()];
  };

  // Faces.
  std::vector<char> used(half.size(), 0);
  std::vector<int> vid(nn, -1);
  auto vertex_id = [&](int node) {
    if (vid[node] < 0) {
      vid[node] = R.mesh.num_vertices();
      const Vec3& p = nodes.pos[node];
      if (surface) {
        R.mesh.vertices.push_back(mesh.plane.to2d(p));
        R.mesh.points.push_back(p);
        R.mesh.normals.push_back(nodes.normal[node].normalized());
        R.mesh.host.push_back(nodes.host[node]);
      } else {
        R.mesh.vertices.push_back(Vec2(p.x(), p.y()));
      }
      R.mesh.boundary_vertex.push_back(nodes.boundary_[node]);
    }
    return vid[node];
  };
  auto plane_point = [&](int node) { return surface ? mesh.plane.to2d(nodes.pos[node]) : Vec2(nodes.pos[node].x(), nodes.pos[node].y()); };
  std::map<std::pair<int, int>, int> edge_seen;
  std::vector<std::vector<int>> faces;  // corner nodes, counter-clockwise
  std::map<std::pair<int, int>, std::vector<int>> boundary_path;  // (from, to) of boundary edges
  for (std::size_t h = 0; h < half.size(); ++h)
    if (half[h].ok && !half[twin(static_cast<int>(h))].ok) boundary_path[{half[h].from, half[h].to}] = half[h].path;
  for (std::size_t h0 = 0; h0 < half.size(); ++h0) {
    if (used[h0]) continue;
    std::vector<int> cyc;
    int h = static_cast<int>(h0), guard = 0;
    bool inside = true;
    do {
      used[h] = 1;
      cyc.push_back(h);
      inside = inside && half[h].ok;
      h = next(h);
    } while (h != static_cast<int>(h0) && ++guard < 100000);
    if (!inside) continue;
    // Two chains between the same two corners (a strip collapsed to an edge): in the
    // straight-edged quad mesh they are one edge, which both neighbours share.
    if (cyc.size() == 2) { ++R.collapsed_digons; continue; }
    // The face's corner nodes; it must turn counter-clockwise about the surface normal
    // (on a planar domain: the shoelace area > 0).
    std::vector<int> poly;
    for (int e : cyc) poly.push_back(half[e].from);
    const Vec3 fn = face_normal(poly, nodes);
    double area = 0;
    if (surface) {
      Vec3 va = Vec3::Zero();
      for (int e : cyc) va += (nodes.pos[half[e].from] - nodes.pos[poly[0]]).cross(nodes.pos[half[e].to] - nodes.pos[poly[0]]);
      area = va.dot(fn);
    } else {
      for (int e : cyc) {
        const Vec3 &p = nodes.pos[half[e].from], &r = nodes.pos[half[e].to];
        area += p.x() * r.y() - p.y() * r.x();
      }
    }
    if (!(area > 0)) {
      ++R.non_quad_faces;
      R.bad_faces.push_back(plane_point(half[cyc[0]].from));
      continue;
    }
    // A face with an odd number of corners gets the middle node of its longest boundary
    // edge (a point of the domain boundary) as one more corner.
    if (poly.size() % 2 == 1) {
      int best = -1;
      double best_len = 0;
      for (std::size_t i = 0; i < cyc.size(); ++i) {
        const Half& he = half[cyc[i]];
        if (half[twin(cyc[i])].ok || he.path.size() < 3) continue;  // not on the boundary
        const double len = (nodes.pos[he.to] - nodes.pos[he.from]).norm();
        if (len > best_len) { best_len = len; best = static_cast<int>(i); }
      }
      if (best >= 0) {
        const Half& he = half[cyc[best]];
        const Vec3 mid = 0.5 * (nodes.pos[he.from] + nodes.pos[he.to]);
        int pick = he.path[1];
        for (std::size_t k = 1; k + 1 < he.path.size(); ++k)
          if ((nodes.pos[he.path[k]] - mid).norm() < (nodes.pos[pick] - mid).norm()) pick = he.path[k];
        // Keep the insertion only if the face then splits into fair quads; otherwise the
        // parity strip below pairs the face with another odd face or boundary edge.
        std::vector<int> trial = poly;
        trial.insert(trial.begin() + best + 1, pick);
        if (trial.size() <= 12 && split_score(trial, nodes.pos, fn) >= 0.2) poly = trial;
      }
    }
    faces.push_back(poly);
  }

  // Parity: a face with an odd number of corners and no boundary edge to split is joined
  // by a strip of faces to the nearest other odd face or boundary edge; every edge the
  // strip crosses gets its midpoint as a new corner of both its faces (written by hand).
  auto same_edge = [](int a, int b, int c, int d) { return (a == c && b == d) || (a == d && b == c); };
  auto insert_after = [&](std::vector<int>& P, int a, int b, int m) {
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (same_edge(P[i], P[(i + 1) % P.size()], a, b)) { P.insert(P.begin() + i + 1, m); return; }
    }
  };
  for (int pass = 0; pass < 100; ++pass) {
    int f0 = -1;
    for (std::size_t f = 0; f < faces.size(); ++f) if (faces[f].size() % 2 == 1) { f0 = static_cast<int>(f); break; }
    if (f0 < 0) break;
    std::map<std::pair<int, int>, std::vector<int>> edge_faces;
    for (std::size_t f = 0; f < faces.size(); ++f)
      for (std::size_t i = 0; i < faces[f].size(); ++i) {
        const int a = faces[f][i], b = faces[f][(i + 1) % faces[f].size()];
        edge_faces[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(f));
      }
    std::vector<int> prev_face(faces.size(), -2);
    std::vector<std::pair<int, int>> via(faces.size());
    std::queue<int> q;
    q.push(f0);
    prev_face[f0] = -1;
    int goal = -1;
    std::pair<int, int> goal_bnd{-1, -1};
    while (!q.empty() && goal < 0) {
      const int f = q.front();
      q.pop();
      const auto& P = faces[f];
      for (std::size_t i = 0; i < P.size() && goal < 0; ++i) {
        const int a = P[i], b = P[(i + 1) % P.size()];
        const auto& fs = edge_faces[{std::min(a, b), std::max(a, b)}];
        if (fs.size() == 1 && f != f0) {
          auto it = boundary_path.find({a, b});
          if (it != boundary_path.end() && it->second.size() >= 3) { goal = f; goal_bnd = {a, b}; }
          continue;
        }
        for (int g : fs) {
          if (g == f || prev_face[g] != -2) continue;
          prev_face[g] = f;
          via[g] = {a, b};
          if (faces[g].size() % 2 == 1) { goal = g; break; }
          q.push(g);
        }
      }
    }
    if (goal < 0) break;
    if (goal_bnd.first >= 0) {
      const auto& path = boundary_path.at(goal_bnd);
      const Vec3 mid = 0.5 * (nodes.pos[goal_bnd.first] + nodes.pos[goal_bnd.second]);
      int pick = path[1];
      for (std::size_t k = 1; k + 1 < path.size(); ++k)
        if ((nodes.pos[path[k]] - mid).norm() < (nodes.pos[pick] - mid).norm()) pick = path[k];
      insert_after(faces[goal], goal_bnd.first, goal_bnd.second, pick);
    }
    for (int g = goal; prev_face[g] >= 0; g = prev_face[g]) {
      const auto [a, b] = via[g];
      const int m = nodes.add_unmerged(0.5 * (nodes.pos[a] + nodes.pos[b]), a);
      insert_after(faces[g], a, b, m);
      insert_after(faces[prev_face[g]], a, b, m);
    }
    ++R.parity_fixes;
  }

  vid.resize(nodes.pos.size(), -1);
  for (auto& poly : faces) {
    if (poly.size() < 4 || poly.size() % 2 == 1) {
      ++R.non_quad_faces;
      R.bad_faces.push_back(plane_point(poly[0]));
      continue;
    }
    if (poly.size() > 4) ++R.split_faces;
    std::vector<Quad> pieces;
    split_even_polygon(poly, nodes.pos, face_normal(poly, nodes), pieces);
    for (const auto& pc : pieces) {
      Quad qd;
      for (int i = 0; i < 4; ++i) qd[i] = vertex_id(pc[i]);
      R.mesh.quads.push_back(qd);
      for (int i = 0; i < 4; ++i) {
        const int a = qd[i], b = qd[(i + 1) % 4];
        const auto key = std::make_pair(std::min(a, b), std::max(a, b));
        if (edge_seen.emplace(key, static_cast<int>(R.edges.size())).second) {
          R.edges.push_back({key.first, key.second});
        }
      }
    }
  }
  snap_to_boundary(R, mesh, topo, edge_length);
  R.mesh.plane = mesh.plane;
  return R;
}

}  // namespace skewframe
