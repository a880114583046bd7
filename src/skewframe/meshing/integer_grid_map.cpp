// Integer-grid map (see integer_grid_map.h for the method, papers and equations).
#include "skewframe/meshing/integer_grid_map.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <queue>
#include <string>

#include "skewframe/analysis/singularities_2d.h"
#include "skewframe/core/errors.h"
#include "skewframe/meshing/greedy_rounding.h"

namespace skewframe {

namespace {

using Mat2 = Eigen::Matrix2d;
using SpMat = Eigen::SparseMatrix<double>;

int find_root(std::vector<int>& p, int x) {
  while (p[x] != x) { p[x] = p[p[x]]; x = p[x]; }
  return x;
}

int local_index(const Tri& f, int v) {
  for (int i = 0; i < 3; ++i) if (f[i] == v) return i;
  return -1;
}

// k in 0..3 minimising |F2 R^k - F1|_F (the frame matching across an edge).
int best_rotation(const Mat2& F1, const Mat2& F2) {
  int best = 0;
  double bd = 1e300;
  for (int k = 0; k < 4; ++k) {
    const double d = (F2 * quarter_turn(k) - F1).squaredNorm();
    if (d < bd) { bd = d; best = k; }
  }
  return best;
}

using Row = LinearRow;

}  // namespace

GridMap2D integer_grid_map_2d(const TriMesh2D& mesh, const TriTopology& topo,
                              const FrameField2D& field, const GridMapOptions2D& opt) {
  if (!(opt.edge_length > 0) || !std::isfinite(opt.edge_length)) {
    throw UsageError("the quad edge length must be a positive number");
  }
  const int nf = mesh.num_facets(), nv = mesh.num_vertices();
  const int ne = static_cast<int>(topo.edges.size());
  SKEWFRAME_CHECK(field.size() == nf);
  const double H = opt.edge_length;
  GridMap2D G;

  // 1. Frames as oriented pairs (u, v) with det > 0, combed along a dual BFS tree.
  std::vector<Mat2> F(nf);
  for (int t = 0; t < nf; ++t) {
    const Vec2 u = line_direction(field.ub[t]);
    Vec2 v = line_direction(field.vb[t]);
    if (u.x() * v.y() - u.y() * v.x() < 0) v = -v;
    F[t].col(0) = u;
    F[t].col(1) = v;
    const double det = F[t].determinant();
    if (!(std::abs(det) > 1e-3)) {
      throw NumericalError("triangle " + std::to_string(t) + " has a degenerate frame (parallel directions): no quad mesh can follow it");
    }
  }
  // On a curved surface each frame is in its own triangle's tangent basis: the frame of
  // the neighbour o is compared with t's after transport across their shared edge by the
  // connection angle (a direction at angle x in o's basis is at x - theta in t's).
  auto transported = [&](int t, int o, int e) -> Mat2 {
    if (!mesh.is_surface()) return F[o];
    const double th = mesh.connection_angle(t, o, topo.edges[e][0], topo.edges[e][1]);
    return Eigen::Rotation2Dd(-th).toRotationMatrix() * F[o];
  };
  // The matching k across edge e from t to o. Across a feature curve it is read from the
  // curve itself where both frames follow it (a direction within about 11 deg of the
  // edge): the direction each side has along the edge is the same line, so k is the
  // quarter turn taking t's edge coordinates to o's. Comparing the whole frames
  // (best_rotation) can pick another k where the two faces meet at a sharp angle and
  // their frames skew differently: the coordinate each side holds constant on the curve
  // then contradicts the transition, both coordinates are held on the edge and the
  // triangles along it collapse (the transition prism n04o: 4 such edges, and every map
  // folded 150 to 180 triangles; with this rule its continuous solution folds 12 and the
  // rounded map 5 at H 0.48).
  std::vector<char> is_feature(ne, 0);
  for (int e : opt.feature_edges) if (e >= 0 && e < ne) is_feature[e] = 1;
  auto matching = [&](int t, int o, int e) {
    const Mat2 Fo = transported(t, o, e);
    if (is_feature[e]) {
      const Vec2 d = mesh.tangent(t, topo.edges[e][0], topo.edges[e][1]);
      const Vec2 a = F[t].inverse() * d, b = Fo.inverse() * d;  // d in each frame's coordinates
      auto follows = [](const Vec2& j) {
        return std::min(std::abs(j[0]), std::abs(j[1])) <= 0.2 * std::max(std::abs(j[0]), std::abs(j[1]));
      };
      if (follows(a) && follows(b)) {
        // F_o R^k = F_t maps t's coordinates a of d to o's: b = R^k a.
        int best = 0;
        double bd = 1e300;
        for (int k = 0; k < 4; ++k) {
          const double dk = (quarter_turn(k) * a.normalized() - b.normalized()).squaredNorm();
          if (dk < bd) { bd = dk; best = k; }
        }
        return best;
      }
    }
    return best_rotation(F[t], Fo);
  };
  std::vector<char> tree_edge(ne, 0), visited(nf, 0);
  for (int root = 0; root < nf; ++root) {
    if (visited[root]) continue;
    std::queue<int> q;
    q.push(root);
    visited[root] = 1;
    while (!q.empty()) {
      const int t = q.front();
      q.pop();
      for (int k = 0; k < 3; ++k) {
        const int e = topo.tri_edges[t][k];
        const int o = topo.edge_tris[e][0] == t ? topo.edge_tris[e][1] : topo.edge_tris[e][0];
        if (o < 0 || visited[o]) continue;
        visited[o] = 1;
        tree_edge[e] = 1;
        F[o] = F[o] * quarter_turn(matching(t, o, e));
        q.push(o);
      }
    }
  }
  G.frame.resize(nf);
  for (int t = 0; t < nf; ++t) G.frame[t] = {Vec2(F[t].col(0)), Vec2(F[t].col(1))};
  G.edge_rotation.assign(ne, 0);
  for (int e : topo.pairs) {
    const int t0 = topo.edge_tris[e][0], t1 = topo.edge_tris[e][1];
    G.edge_rotation[e] = tree_edge[e] ? 0 : matching(t0, t1, e);
  }

  // 2. Holonomy around interior vertices: walk the ring, sum the signed rotations.
  auto holonomy = [&](int v) {
    const int t0 = topo.vertex_tris[v][0];
    int t = t0, came = -1, sum = 0, guard = 0;
    do {
      const auto& f = mesh.triangles[t];
      const int i = local_index(f, v);
      const int ea = topo.tri_edges[t][i], eb = topo.tri_edges[t][(i + 2) % 3];
      const int e = (ea != came) ? ea : eb;
      const int o = topo.edge_tris[e][0] == t ? topo.edge_tris[e][1] : topo.edge_tris[e][0];
      sum += topo.edge_tris[e][0] == t ? G.edge_rotation[e] : -G.edge_rotation[e];
      came = e;
      t = o;
    } while (t != t0 && ++guard < 10000);
    return ((sum % 4) + 4) % 4;
  };
  std::vector<char> singular(nv, 0);
  for (int v = 0; v < nv; ++v) {
    if (topo.boundary_vertex[v] || topo.vertex_tris[v].empty()) continue;
    if (holonomy(v) != 0) singular[v] = 1;
  }

  // 2b. Singularities too close to each other or to the boundary to round apart.
  // Moving a cone from a to b across the edge (a, b) is a change of that edge's rotation
  // k (the period jumps of MIQ Sec. 4.2): the k that makes a's holonomy 0 puts it on b.
  // The edges of such a path leave the spanning tree (they carry a transition) and join
  // the cut. Paths run along interior mesh edges (shortest, Dijkstra) and never through
  // another singular vertex.
  //  - A pair of opposite singular vertices (holonomies adding to 0 mod 4, a +1/4 and a
  //    -1/4) closer than `singularity_merge_distance` H is merged: one moved onto the
  //    other, both vanish (a dipole smaller than a quad has no quad mesh).
  //  - A singular vertex within `singularity_boundary_distance` H of the boundary or of
  //    a feature curve (and not on one) is moved to the nearest vertex off both at least
  //    that far from them and from every other singular vertex (within 3 H). Where no
  //    vertex is that far (a face narrower than two quads), to the vertex within 3 H
  //    farthest from them, when that is at least 1.25 times as far as where it is; else
  //    it stays.
  auto P3 = [&](int v) { return mesh.point3d(v); };
  // Where the map's iso-lines are held: the boundary and, on a surface, its feature
  // curves (their edges are integer iso-lines on both sides, so a cone next to one folds
  // the map as next to the boundary). Paths never run through them.
  std::vector<int> barrier_edges(topo.boundary_edges.begin(), topo.boundary_edges.end());
  barrier_edges.insert(barrier_edges.end(), opt.feature_edges.begin(), opt.feature_edges.end());
  std::vector<char> barrier_vertex(topo.boundary_vertex.begin(), topo.boundary_vertex.end());
  for (int e : opt.feature_edges) for (int p : topo.edges[e]) barrier_vertex[p] = 1;
  std::vector<std::vector<std::pair<int, int>>> nbr(nv);  // (vertex, edge)
  for (int e : topo.pairs) {
    nbr[topo.edges[e][0]].push_back({topo.edges[e][1], e});
    nbr[topo.edges[e][1]].push_back({topo.edges[e][0], e});
  }
  // The edges from p to `target` along the Dijkstra tree `via` (empty for target -1).
  auto trace_path = [&](int p, int target, const std::vector<int>& via) {
    std::vector<int> path;
    for (int v = target; target >= 0 && v != p;) {
      const int e = via[v];
      path.push_back(e);
      v = topo.edges[e][0] == v ? topo.edges[e][1] : topo.edges[e][0];
    }
    std::reverse(path.begin(), path.end());
    return path;
  };
  // Dijkstra from p along interior mesh edges within max_length, never into a barrier
  // vertex nor on through another singular vertex: visit(v) is called for each vertex
  // reached (p excluded) in order of distance until it returns true. Returns the tree.
  auto shortest_paths = [&](int p, double max_length, const std::function<bool(int)>& visit) {
    std::vector<double> dist(nv, 1e300);
    std::vector<int> via(nv, -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
    dist[p] = 0;
    pq.push({0, p});
    while (!pq.empty()) {
      const auto [d, v] = pq.top();
      pq.pop();
      if (d > dist[v]) continue;
      if (d > max_length) break;
      if (v != p && visit(v)) break;
      if (v != p && singular[v]) continue;  // never through another singularity
      for (const auto& [w, e] : nbr[v]) {
        if (barrier_vertex[w]) continue;
        const double nd = d + (P3(w) - P3(v)).norm();
        if (nd < dist[w]) { dist[w] = nd; via[w] = e; pq.push({nd, w}); }
      }
    }
    return via;
  };
  // The edges of the shortest path from p to the nearest vertex `accept` takes, within
  // max_length; empty when there is none.
  auto path_to = [&](int p, double max_length, const std::function<bool(int)>& accept) {
    int target = -1;
    const auto via = shortest_paths(p, max_length, [&](int v) {
      if (accept(v)) target = v;
      return target >= 0;
    });
    return trace_path(p, target, via);
  };
  // The edges of the shortest path from p to the vertex of highest score within
  // max_length, when that score exceeds `above`; else empty.
  auto path_to_best = [&](int p, double max_length, double above, const std::function<double(int)>& score) {
    int target = -1;
    double best = above;
    const auto via = shortest_paths(p, max_length, [&](int v) {
      const double sc = score(v);
      if (sc > best) { best = sc; target = v; }
      return false;
    });
    return trace_path(p, target, via);
  };
  // Moves the cone at p along the path; returns the vertex it ends on.
  auto move_cone = [&](int p, const std::vector<int>& path) {
    int a = p;
    for (int e : path) {
      const int b = topo.edges[e][0] == a ? topo.edges[e][1] : topo.edges[e][0];
      const int k0 = G.edge_rotation[e];
      int dk = 1;
      for (; dk < 4; ++dk) {
        G.edge_rotation[e] = (k0 + dk) % 4;
        if (holonomy(a) == 0) break;
      }
      SKEWFRAME_CHECK(dk < 4);  // edge e is in a's ring: one of the three k clears it
      tree_edge[e] = 0;
      singular[a] = 0;
      singular[b] = holonomy(b) != 0;
      a = b;
    }
    return a;
  };
  if (opt.singularity_merge_distance > 0) {
    const double dmerge = opt.singularity_merge_distance * H;
    for (int p = 0; p < nv; ++p) {
      if (!singular[p]) continue;
      // Quarter-turn cones only (holonomy 1 and 3): two half turns also add to 0 mod 4,
      // but their indices may add to +-1, which no regular vertex has.
      const int hp = holonomy(p);
      if (hp != 1 && hp != 3) continue;
      const auto path = path_to(p, dmerge, [&](int q) { return singular[q] && holonomy(q) == 4 - hp; });
      if (path.empty()) continue;
      const int q = move_cone(p, path);
      SKEWFRAME_CHECK(!singular[p] && !singular[q]);
      ++G.merged_singularity_pairs;
    }
  }
  if (opt.singularity_boundary_distance > 0 && !barrier_edges.empty() &&
      std::count(singular.begin(), singular.end(), 1) > 0) {
    const double dmin = opt.singularity_boundary_distance * H;
    std::vector<double> bdist(nv, 1e300);
    for (int v = 0; v < nv; ++v) {
      const Vec3 x = P3(v);
      for (int e : barrier_edges) {
        const Vec3 a = P3(topo.edges[e][0]), d = P3(topo.edges[e][1]) - a;
        const double s = std::clamp((x - a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
        bdist[v] = std::min(bdist[v], (a + s * d - x).norm());
      }
    }
    for (int p = 0; p < nv; ++p) {
      // Cones on a feature curve (a cube's corners) stay where the geometry puts them.
      if (!singular[p] || barrier_vertex[p] || bdist[p] >= dmin) continue;
      auto far_from_singular = [&](int q) {
        for (int r = 0; r < nv; ++r)
          if (singular[r] && r != p && (P3(r) - P3(q)).norm() < dmin) return false;
        return true;
      };
      auto path = path_to(p, 3 * H, [&](int q) { return !singular[q] && bdist[q] >= dmin && far_from_singular(q); });
      if (path.empty()) {
        // No vertex that far (a face narrower than 2 H around the cone: a quarter disk
        // of radius 1.7 H holds its cone at most 0.71 H from its sides): the vertex
        // within 3 H farthest from the barriers and the other cones, when it is at least
        // a quarter farther than where the cone is.
        std::vector<int> others;
        for (int r = 0; r < nv; ++r)
          if (singular[r] && r != p) others.push_back(r);
        auto clearance = [&](int q) {
          double c = bdist[q];
          for (int r : others) c = std::min(c, (P3(r) - P3(q)).norm());
          return c;
        };
        path = path_to_best(p, 3 * H, 1.25 * clearance(p), clearance);
      }
      if (path.empty()) continue;
      const int q = move_cone(p, path);
      SKEWFRAME_CHECK(singular[q]);
      ++G.moved_singularities;
    }
  }
  for (int v = 0; v < nv; ++v) if (singular[v]) G.singular_vertices.push_back(v);

  // 3. Cut graph: non-tree interior edges, pruned of branches that end at a regular
  // interior vertex (their rotation is then 0 by the holonomy argument).
  std::vector<char> cut(ne, 0);
  std::vector<int> degree(nv, 0);
  std::vector<std::vector<int>> vertex_cut_edges(nv);
  for (int e : topo.pairs) {
    if (tree_edge[e]) continue;
    cut[e] = 1;
    for (int p : topo.edges[e]) { ++degree[p]; vertex_cut_edges[p].push_back(e); }
  }
  std::vector<int> stack;
  auto prunable = [&](int p) { return degree[p] == 1 && !topo.boundary_vertex[p] && !singular[p]; };
  for (int p = 0; p < nv; ++p) if (prunable(p)) stack.push_back(p);
  while (!stack.empty()) {
    const int p = stack.back();
    stack.pop_back();
    if (!prunable(p)) continue;
    for (int e : vertex_cut_edges[p]) {
      if (!cut[e]) continue;
      cut[e] = 0;
      SKEWFRAME_CHECK(G.edge_rotation[e] == 0);
      for (int q : topo.edges[e]) {
        --degree[q];
        if (prunable(q)) stack.push_back(q);
      }
      break;
    }
  }
  G.cut_edge = cut;

  // 4. Wedges: corners (3t + i) joined across interior non-cut edges.
  std::vector<int> parent(3 * nf);
  std::iota(parent.begin(), parent.end(), 0);
  for (int e : topo.pairs) {
    if (cut[e]) continue;
    const int t0 = topo.edge_tris[e][0], t1 = topo.edge_tris[e][1];
    for (int p : topo.edges[e]) {
      const int a = find_root(parent, 3 * t0 + local_index(mesh.triangles[t0], p));
      const int b = find_root(parent, 3 * t1 + local_index(mesh.triangles[t1], p));
      if (a != b) parent[a] = b;
    }
  }
  std::vector<int> wedge(3 * nf, -1), root_id(3 * nf, -1);
  int nw = 0;
  for (int c = 0; c < 3 * nf; ++c) {
    const int r = find_root(parent, c);
    if (root_id[r] < 0) root_id[r] = nw++;
    wedge[c] = root_id[r];
  }
  auto var = [&](int t, int p, int coord) {
    return 2 * wedge[3 * t + local_index(mesh.triangles[t], p)] + coord;
  };
  std::vector<int> cut_list;
  for (int e = 0; e < ne; ++e) if (cut[e]) cut_list.push_back(e);
  const int n = 2 * nw + 2 * static_cast<int>(cut_list.size());

  // 5. Energy sum_t area |grad g - J_t|^2 as |A x - b|^2.
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(4 * nf);
  for (int t = 0; t < nf; ++t) {
    const auto& f = mesh.triangles[t];
    Mat2 E;  // the triangle's edges in its tangent basis
    E.col(0) = mesh.tangent(t, f[0], f[1]);
    E.col(1) = mesh.tangent(t, f[0], f[2]);
    Eigen::Matrix<double, 3, 2> S;
    S << -1, -1, 1, 0, 0, 1;
    const Eigen::Matrix<double, 3, 2> B = S * E.inverse();
    const Mat2 J = F[t].inverse() / H;
    const double w = std::sqrt(mesh.area(t));
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) {
        const int row = 4 * t + 2 * r + c;
        for (int j = 0; j < 3; ++j) trip.emplace_back(row, 2 * wedge[3 * t + j] + r, w * B(j, c));
        b[row] = w * J(r, c);
      }
  }
  SpMat A(4 * nf, n);
  A.setFromTriplets(trip.begin(), trip.end());
  SpMat Hm = SpMat(A.transpose()) * A;
  Eigen::VectorXd Atb = A.transpose() * b;
  // Per-triangle stiffness (the weights of local stiffening, step 7b): the energy's rows
  // of triangle t scaled by sqrt(stiff[t]).
  std::vector<double> stiff(nf, 1.0);
  auto reweight = [&]() {
    Eigen::VectorXd d(4 * nf);
    for (int t = 0; t < nf; ++t) d.segment<4>(4 * t).setConstant(std::sqrt(stiff[t]));
    const SpMat Aw = d.asDiagonal() * A;
    Hm = SpMat(Aw.transpose()) * Aw;
    Atb = Aw.transpose() * d.asDiagonal() * b;
  };
  double mean_diag = 0;
  for (int i = 0; i < n; ++i) mean_diag += Hm.coeff(i, i);
  mean_diag = std::max(mean_diag / std::max(n, 1), 1e-300);

  // 6. Linear constraints and integer candidates.
  std::vector<Row> rows;
  std::vector<int> candidates;
  std::vector<int> group(n, 9);  // rounding order: 0 singular, 1 corner, 2 boundary, 3 translation
  for (std::size_t ci = 0; ci < cut_list.size(); ++ci) {
    const int e = cut_list[ci];
    const int t0 = topo.edge_tris[e][0], t1 = topo.edge_tris[e][1];
    const Mat2 R = quarter_turn(G.edge_rotation[e]);
    const int tv = 2 * nw + 2 * static_cast<int>(ci);
    for (int p : topo.edges[e]) {
      for (int r = 0; r < 2; ++r) {
        Row row;  // g1_r - sum_c R_rc g0_c - T_r = 0
        row.terms.push_back({var(t1, p, r), 1.0});
        for (int c = 0; c < 2; ++c) if (R(r, c) != 0) row.terms.push_back({var(t0, p, c), -R(r, c)});
        row.terms.push_back({tv + r, -1.0});
        rows.push_back(row);
      }
    }
    candidates.push_back(tv);
    candidates.push_back(tv + 1);
    group[tv] = group[tv + 1] = 3;
  }
  G.boundary_coordinate.assign(ne, -1);
  for (int e : topo.boundary_edges) {
    const int t = topo.edge_tris[e][0];
    const auto& f = mesh.triangles[t];
    int k = 0;
    while (topo.tri_edges[t][k] != e) ++k;
    const int pa = f[k], pb = f[(k + 1) % 3];
    const Vec2 Jd = F[t].inverse() * mesh.tangent(t, pa, pb);
    const int c = std::abs(Jd[0]) < std::abs(Jd[1]) ? 0 : 1;
    G.boundary_coordinate[e] = c;
    rows.push_back({{{var(t, pb, c), 1.0}, {var(t, pa, c), -1.0}}, 0.0});
    candidates.push_back(var(t, pa, c));
    group[var(t, pa, c)] = std::min(group[var(t, pa, c)], 2);
  }
  // Feature curves constrain like boundaries, on both sides (the two sides are different
  // wedges where the curve is a cut): the coordinate that does not run along the edge is
  // constant on it and integer.
  for (int e : opt.feature_edges) {
    if (e < 0 || e >= ne || topo.is_boundary_edge(e)) continue;
    for (int side = 0; side < 2; ++side) {
      const int t = topo.edge_tris[e][side];
      const int pa = topo.edges[e][0], pb = topo.edges[e][1];
      const Vec2 Jd = F[t].inverse() * mesh.tangent(t, pa, pb);
      const int c = std::abs(Jd[0]) < std::abs(Jd[1]) ? 0 : 1;
      if (side == 0) G.boundary_coordinate[e] = c;
      rows.push_back({{{var(t, pb, c), 1.0}, {var(t, pa, c), -1.0}}, 0.0});
      candidates.push_back(var(t, pa, c));
      group[var(t, pa, c)] = std::min(group[var(t, pa, c)], 2);
    }
  }
  auto add_vertex_candidates = [&](int p, int g) {
    if (p < 0 || p >= nv || topo.vertex_tris[p].empty()) return;
    const int t = topo.vertex_tris[p][0];
    for (int c = 0; c < 2; ++c) {
      candidates.push_back(var(t, p, c));
      group[var(t, p, c)] = std::min(group[var(t, p, c)], g);
    }
  };
  for (int p : G.singular_vertices) add_vertex_candidates(p, 0);
  // Boundary singularities (a boundary point other than a sharp corner where the field
  // puts 1 or 3 quads instead of 2): the boundary lines on either side of it are iso-lines
  // of different coordinates, so it is a corner of the parametrization, rounded first and
  // in both coordinates like an interior singular vertex.
  {
    std::vector<char> is_corner(nv, 0);
    for (int p : opt.corner_vertices) if (p >= 0 && p < nv) is_corner[p] = 1;
    for (int p = 0; p < nv; ++p) {
      if (!topo.boundary_vertex[p] || is_corner[p] || topo.vertex_tris[p].empty()) continue;
      if (boundary_vertex_index_quarters_2d(mesh, topo, field, p) == 0) continue;
      G.boundary_singular_vertices.push_back(p);
      add_vertex_candidates(p, 0);
    }
  }
  for (int p : opt.corner_vertices) add_vertex_candidates(p, 1);
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  G.integer_variables = static_cast<int>(candidates.size());

  // 7. Greedy rounding with augmented-Lagrangian constrained solves.
  ConstrainedSolve constrained(Hm, Atb, opt.penalty * mean_diag, 1e-9 * mean_diag, opt.multiplier_iterations,
                               "integer-grid map");
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<char> fixed(n, 0);
  auto solve = [&]() { G.max_constraint_residual = constrained(rows, x); };
  // Parametric triangles with det <= 0 for the current solution.
  auto flipped = [&](int t) {
    Vec2 g[3];
    for (int i = 0; i < 3; ++i) g[i] = Vec2(x[2 * wedge[3 * t + i]], x[2 * wedge[3 * t + i] + 1]);
    const Vec2 a = g[1] - g[0], c = g[2] - g[0];
    return a.x() * c.y() - a.y() * c.x() <= 0;
  };
  auto count_flips = [&]() {
    int flips = 0;
    for (int t = 0; t < nf; ++t) flips += flipped(t);
    return flips;
  };
  // Singular vertices are rounded first: a singular point is the fixed point of its
  // transition, (I - R)^{-1} T, so rounding translations first could force it onto a
  // half-integer. A rounding that the constraints cannot satisfy (the value is already
  // implied, non-integer) is undone and the variable left to the constraints.
  G.rounding_steps += greedy_round(x, candidates, group, fixed, rows, [&] {
    solve();
    return G.max_constraint_residual;
  }, count_flips);
  const double kConflict = 1e-6;  // a solve that misses its constraints (greedy_rounding.h)

  // 7b. Local stiffening (MIQ, "local stiffening"): with every integer fixed, triangles the map
  // still folds get a stiffer energy (x 8, their vertex neighbours x 2) and the map is
  // solved again, a few times; the solution with the fewest folds is kept.
  if (opt.stiffening_iterations > 0) {
    const int f0 = count_flips();
    int best_f = f0;
    Eigen::VectorXd best_x = x;
    double best_res = G.max_constraint_residual;
    for (int it = 0; it < opt.stiffening_iterations && best_f > 0; ++it) {
      std::vector<char> hit(nf, 0);
      for (int t = 0; t < nf; ++t) {
        if (!flipped(t)) continue;
        hit[t] = 2;
        for (int v : mesh.triangles[t])
          for (int o : topo.vertex_tris[v]) hit[o] = std::max<char>(hit[o], 1);
      }
      for (int t = 0; t < nf; ++t) stiff[t] *= hit[t] == 2 ? 8.0 : hit[t] == 1 ? 2.0 : 1.0;
      reweight();
      solve();
      const int f = count_flips();
      if (f < best_f && G.max_constraint_residual <= kConflict) {
        best_f = f;
        best_x = x;
        best_res = G.max_constraint_residual;
      }
    }
    x = best_x;
    G.max_constraint_residual = best_res;
    G.stiffened_folds = f0 - best_f;
  }
  for (int j : candidates) {
    if (std::abs(x[j] - std::round(x[j])) < 1e-6) x[j] = std::round(x[j]);
    else ++G.unrounded_variables;
  }
  // 7c. Triangles the constraints alone make flat: in one coordinate all three corners
  // are tied to one value by the iso-line rows, the transitions and the rounded integers
  // (row_classes), so no solution unfolds them and no energy is to blame. Seen on CAD
  // surfaces: a cusp where two feature curves on one coordinate meet at a near-zero
  // angle (the sliver between them is squashed onto one iso-line), an acute wedge's
  // corner triangle with both edges on one coordinate, a strip whose two sides round to
  // one integer.
  {
    const RowClasses rc = row_classes(n, rows);
    for (int t = 0; t < nf; ++t) {
      bool flat = false;
      for (int c = 0; c < 2 && !flat; ++c) {
        const int a = 2 * wedge[3 * t] + c;
        flat = rc.same(a, 2 * wedge[3 * t + 1] + c) && rc.same(a, 2 * wedge[3 * t + 2] + c);
      }
      if (!flat) continue;
      if (G.flattened_triangles++ == 0) {
        const auto& f = mesh.triangles[t];
        G.flattened_at = (P3(f[0]) + P3(f[1]) + P3(f[2])) / 3;
      }
    }
  }

  // 8. Per-corner coordinates; values within kVertexSnap of an integer are snapped so that
  // the extraction sees exact iso-lines. The extraction merges nodes closer than 1e-5 H
  // (extract_quads.cpp): a vertex left a few 1e-6 off an integer had the iso-line circle
  // it at about that distance, its crossings on the vertex's edges partly merged and
  // partly not, and the graph dangling there (the 35k-triangle plate at H 0.57: a vertex
  // at u = 8 - 2.8e-6, two dangling ends, two spurious vertex pairs). Snapped within
  // 1e-4, an iso-line that misses a vertex misses it by more than the merge tolerance.
  constexpr double kVertexSnap = 1e-4;
  G.uv.resize(nf);
  for (int t = 0; t < nf; ++t) {
    for (int i = 0; i < 3; ++i) {
      Vec2 g(x[2 * wedge[3 * t + i]], x[2 * wedge[3 * t + i] + 1]);
      for (int c = 0; c < 2; ++c) if (std::abs(g[c] - std::round(g[c])) < kVertexSnap) g[c] = std::round(g[c]);
      G.uv[t][i] = g;
    }
    const Vec2 a = G.uv[t][1] - G.uv[t][0], c = G.uv[t][2] - G.uv[t][0];
    if (a.x() * c.y() - a.y() * c.x() <= 0) ++G.flipped_triangles;
  }
  return G;
}

}  // namespace skewframe
