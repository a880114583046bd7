// Hex extraction (see extract_hexes.h).
#include "skewframe/meshing/extract_hexes.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

namespace skewframe {

namespace {

using Key = std::array<int, 3>;

struct Hit {
  int tet;
  Eigen::Vector4d bary;
};

struct Region {
  Vec3 x;               // 3D position
  bool boundary = false;
};

int find_root(std::vector<int>& p, int x) {
  while (p[x] != x) { p[x] = p[p[x]]; x = p[x]; }
  return x;
}

bool share_face(const TetTopology& topo, int a, int b) {
  for (int f : topo.tet_faces[a]) {
    if (topo.face_tets[f][0] == b || topo.face_tets[f][1] == b) return true;
  }
  return false;
}

// Groups the hits of one lattice point into face-connected regions (and regions whose
// positions coincide), each with its 3D position.
std::vector<Region> regions_of(const TetMesh& mesh, const TetTopology& topo, const std::vector<Hit>& hits,
                               double tolerance, double merge_distance) {
  const int n = static_cast<int>(hits.size());
  std::vector<Region> pos(n);
  for (int i = 0; i < n; ++i) {
    const Hit& h = hits[i];
    Eigen::Vector4d l = h.bary;
    const Tet& t = mesh.tets[h.tet];
    for (int j = 0; j < 4; ++j) {
      if (l[j] <= tolerance && topo.is_boundary_face(topo.tet_faces[h.tet][j])) {
        pos[i].boundary = true;
        l[j] = 0;
      }
      l[j] = std::max(l[j], 0.0);
    }
    l /= l.sum();
    pos[i].x = Vec3::Zero();
    for (int j = 0; j < 4; ++j) pos[i].x += l[j] * mesh.vertices[t[j]];
  }
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (share_face(topo, hits[i].tet, hits[j].tet) || (pos[i].x - pos[j].x).norm() <= merge_distance) {
        const int a = find_root(parent, i), b = find_root(parent, j);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  std::vector<Region> out;
  std::vector<int> id(n, -1);
  for (int i = 0; i < n; ++i) {
    const int r = find_root(parent, i);
    if (id[r] < 0) {
      id[r] = static_cast<int>(out.size());
      out.push_back(pos[r]);
    }
    // A boundary hit wins: its position is exactly on the boundary face.
    if (pos[i].boundary && !out[id[r]].boundary) out[id[r]] = pos[i];
  }
  return out;
}

// The extraction of a cut map (HexEx Sec. 4-5, Lyon et al. 2016): lattice points and
// cell centres per tet in the tet's own chart; a point on a face is the same point as
// its image under the face's transition in the neighbour (union-find); each cell is
// assembled in the chart of a tet holding its centre by a walk over the tets whose
// images, carried into that chart by the composed transitions, meet the cell.
HexExtraction3D extract_hexes_cut(const TetMesh& mesh, const TetTopology& topo, const GridMap3D& map, double tolerance) {
  HexExtraction3D X;
  const int nk = mesh.num_facets();
  const auto& group = chiral_octahedral_group();
  struct ChartHit {
    int tet;
    Key q;  // integer point, or for centres 2 x the half-integer point
    Eigen::Vector4d bary;
  };
  std::vector<ChartHit> points, centres;
  std::map<std::pair<int, Key>, int> point_index, centre_index;
  std::vector<Eigen::Matrix3d> Minv(nk);
  for (int t = 0; t < nk; ++t) {
    const auto& P = map.f[t];
    Eigen::Matrix3d M;
    for (int i = 0; i < 3; ++i) M.col(i) = P[i + 1] - P[0];
    if (!(M.determinant() > 0)) continue;
    Minv[t] = M.inverse();
    Vec3 lo = P[0], hi = P[0];
    for (int i = 1; i < 4; ++i) { lo = lo.cwiseMin(P[i]); hi = hi.cwiseMax(P[i]); }
    for (int pass = 0; pass < 2; ++pass) {
      const double off = pass == 0 ? 0.0 : 0.5;
      Key a, b;
      for (int c = 0; c < 3; ++c) {
        a[c] = static_cast<int>(std::ceil(lo[c] - off - tolerance));
        b[c] = static_cast<int>(std::floor(hi[c] - off + tolerance));
      }
      for (int i = a[0]; i <= b[0]; ++i)
        for (int j = a[1]; j <= b[1]; ++j)
          for (int k = a[2]; k <= b[2]; ++k) {
            const Vec3 q(i + off, j + off, k + off);
            const Vec3 l3 = Minv[t] * (q - P[0]);
            const Eigen::Vector4d l(1 - l3.sum(), l3[0], l3[1], l3[2]);
            if (l.minCoeff() < -tolerance) continue;
            if (pass == 0) {
              point_index[{t, {i, j, k}}] = static_cast<int>(points.size());
              points.push_back({t, {i, j, k}, l});
            } else {
              const Key key = {2 * i + 1, 2 * j + 1, 2 * k + 1};
              centre_index[{t, key}] = static_cast<int>(centres.size());
              centres.push_back({t, key, l});
            }
          }
    }
  }
  // The point p of tet a's chart in the chart of b, across face f.
  auto across = [&](int f, int a, const Vec3& p) -> Vec3 {
    const Eigen::Matrix3d& Q = group[map.face_matching[f]];
    const Vec3& T = map.face_translation[f];
    return topo.face_tets[f][0] == a ? Vec3(Q.transpose() * (p - T)) : Vec3(Q * p + T);
  };
  auto unite = [&](std::vector<ChartHit>& hits, std::map<std::pair<int, Key>, int>& index, double scale) {
    std::vector<int> parent(hits.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (std::size_t h = 0; h < hits.size(); ++h) {
      const ChartHit& x = hits[h];
      for (int j = 0; j < 4; ++j) {
        if (x.bary[j] > tolerance) continue;
        const int f = topo.tet_faces[x.tet][j];
        const int o = topo.face_tets[f][0] == x.tet ? topo.face_tets[f][1] : topo.face_tets[f][0];
        if (o < 0) continue;
        const Vec3 p(x.q[0] / scale, x.q[1] / scale, x.q[2] / scale);
        const Vec3 q = across(f, x.tet, p) * scale;
        const Key k = {static_cast<int>(std::lround(q[0])), static_cast<int>(std::lround(q[1])), static_cast<int>(std::lround(q[2]))};
        const auto it = index.find({o, k});
        if (it == index.end()) continue;
        const int a = find_root(parent, static_cast<int>(h)), b = find_root(parent, it->second);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
    for (std::size_t h = 0; h < hits.size(); ++h) parent[h] = find_root(parent, static_cast<int>(h));
    return parent;
  };
  const std::vector<int> point_root = unite(points, point_index, 1.0);
  const std::vector<int> centre_root = unite(centres, centre_index, 2.0);
  // Vertices: one per point class; positions from a boundary hit where there is one.
  std::vector<int> vertex_of(points.size(), -1);
  std::vector<Region> verts;
  for (std::size_t h = 0; h < points.size(); ++h) {
    const int r = point_root[h];
    const std::vector<Hit> one = {{points[h].tet, points[h].bary}};
    const Region reg = regions_of(mesh, topo, one, tolerance, 0)[0];
    if (vertex_of[r] < 0) {
      vertex_of[r] = static_cast<int>(verts.size());
      verts.push_back(reg);
    } else if (reg.boundary && !verts[vertex_of[r]].boundary) {
      verts[vertex_of[r]] = reg;
    }
    vertex_of[h] = vertex_of[r];
  }
  X.lattice_points = static_cast<int>(verts.size());
  static const int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                    {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  std::vector<Hex> hexes;
  std::set<std::array<int, 8>> seen;
  std::vector<int> stamp(nk, -1);
  for (std::size_t h = 0; h < centres.size(); ++h) {
    if (centre_root[h] != static_cast<int>(h)) continue;  // one walk per cell
    ++X.cells_inside;
    const ChartHit& c = centres[h];
    const Vec3 centre(c.q[0] / 2.0, c.q[1] / 2.0, c.q[2] / 2.0);
    const Vec3 box_lo = centre - Vec3::Constant(0.5 + 1e-6), box_hi = centre + Vec3::Constant(0.5 + 1e-6);
    Hex hx;
    hx.fill(-1);
    int found = 0;
    struct Visit {
      int tet;
      Eigen::Matrix3d A;  // local -> cell chart: x = A x_local + t
      Vec3 t;
    };
    std::vector<Visit> queue = {{c.tet, Eigen::Matrix3d::Identity(), Vec3::Zero()}};
    stamp[c.tet] = static_cast<int>(h);
    for (std::size_t qi = 0; qi < queue.size() && found < 8 && queue.size() < 4000; ++qi) {
      const Visit v = queue[qi];
      for (int i = 0; i < 8; ++i) {
        if (hx[i] >= 0) continue;
        const Vec3 q = centre + Vec3(kCorner[i][0] - 0.5, kCorner[i][1] - 0.5, kCorner[i][2] - 0.5);
        const Vec3 ql = v.A.transpose() * (q - v.t);
        const Key k = {static_cast<int>(std::lround(ql[0])), static_cast<int>(std::lround(ql[1])), static_cast<int>(std::lround(ql[2]))};
        const auto it = point_index.find({v.tet, k});
        if (it != point_index.end()) { hx[i] = vertex_of[it->second]; ++found; }
      }
      for (int j = 0; j < 4; ++j) {
        const int f = topo.tet_faces[v.tet][j];
        const int o = topo.face_tets[f][0] == v.tet ? topo.face_tets[f][1] : topo.face_tets[f][0];
        if (o < 0 || stamp[o] == static_cast<int>(h) || Minv[o].isZero()) continue;
        // o's chart -> v.tet's chart: x_v = Q x_o + T when v.tet is face_tets[f][0].
        const Eigen::Matrix3d& Q = group[map.face_matching[f]];
        const Vec3& T = map.face_translation[f];
        Eigen::Matrix3d A;
        Vec3 t;
        if (topo.face_tets[f][0] == v.tet) { A = v.A * Q; t = v.A * T + v.t; }
        else { A = v.A * Q.transpose(); t = v.t - v.A * Q.transpose() * T; }
        Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
        for (const Vec3& p : map.f[o]) {
          const Vec3 y = A * p + t;
          lo = lo.cwiseMin(y);
          hi = hi.cwiseMax(y);
        }
        if ((lo.array() > box_hi.array()).any() || (hi.array() < box_lo.array()).any()) continue;
        stamp[o] = static_cast<int>(h);
        queue.push_back({o, A, t});
      }
    }
    if (found < 8) { ++X.incomplete_cells; continue; }
    std::array<int, 8> s = hx;
    std::sort(s.begin(), s.end());
    if (std::unique(s.begin(), s.end()) != s.end()) { ++X.incomplete_cells; continue; }
    if (seen.insert(s).second) hexes.push_back(hx);
  }
  std::vector<int> new_id(verts.size(), -1);
  for (Hex& hx : hexes)
    for (int& v : hx) {
      if (new_id[v] < 0) {
        new_id[v] = X.mesh.num_vertices();
        X.mesh.vertices.push_back(verts[v].x);
        X.boundary_vertex.push_back(verts[v].boundary ? 1 : 0);
      }
      v = new_id[v];
    }
  X.mesh.hexes = std::move(hexes);
  return X;
}

}  // namespace

HexExtraction3D extract_hexes_3d(const TetMesh& mesh, const TetTopology& topo, const GridMap3D& map, double tolerance) {
  if (map.ok && map.cut) return extract_hexes_cut(mesh, topo, map, tolerance);
  HexExtraction3D X;
  if (!map.ok) return X;
  const int nk = mesh.num_facets();
  // 1. Lattice points (offset 0) and cell centres (offset 0.5) inside each tet's image.
  std::map<Key, std::vector<Hit>> points, centres;
  for (int t = 0; t < nk; ++t) {
    const auto& P = map.f[t];
    Eigen::Matrix3d M;
    for (int i = 0; i < 3; ++i) M.col(i) = P[i + 1] - P[0];
    if (!(M.determinant() > 0)) continue;  // a flipped tet holds no lattice point
    const Eigen::Matrix3d Mi = M.inverse();
    Vec3 lo = P[0], hi = P[0];
    for (int i = 1; i < 4; ++i) { lo = lo.cwiseMin(P[i]); hi = hi.cwiseMax(P[i]); }
    for (int pass = 0; pass < 2; ++pass) {
      const double off = pass == 0 ? 0.0 : 0.5;
      auto& dest = pass == 0 ? points : centres;
      Key a, b;
      for (int c = 0; c < 3; ++c) {
        a[c] = static_cast<int>(std::ceil(lo[c] - off - tolerance));
        b[c] = static_cast<int>(std::floor(hi[c] - off + tolerance));
      }
      for (int i = a[0]; i <= b[0]; ++i)
        for (int j = a[1]; j <= b[1]; ++j)
          for (int k = a[2]; k <= b[2]; ++k) {
            const Vec3 q(i + off, j + off, k + off);
            const Vec3 l3 = Mi * (q - P[0]);
            const Eigen::Vector4d l(1 - l3.sum(), l3[0], l3[1], l3[2]);
            if (l.minCoeff() < -tolerance) continue;
            dest[{i, j, k}].push_back({t, l});
          }
    }
  }
  const double merge = 1e-9 * mesh.bbox_diagonal();

  // 2. Vertices: one per (lattice point, region).
  std::map<Key, std::vector<int>> vertex_ids;
  std::vector<Region> verts;
  for (const auto& [q, hits] : points) {
    for (const Region& r : regions_of(mesh, topo, hits, tolerance, merge)) {
      vertex_ids[q].push_back(static_cast<int>(verts.size()));
      verts.push_back(r);
    }
  }
  X.lattice_points = static_cast<int>(verts.size());

  // 3. Cells: the centre inside, all 8 corners present.
  static const int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                    {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  std::vector<Hex> hexes;
  std::set<std::array<int, 8>> seen;
  for (const auto& [c, hits] : centres) {
    for (const Region& r : regions_of(mesh, topo, hits, tolerance, merge)) {
      ++X.cells_inside;
      Hex h;
      bool complete = true;
      for (int i = 0; i < 8 && complete; ++i) {
        const Key q = {c[0] + kCorner[i][0], c[1] + kCorner[i][1], c[2] + kCorner[i][2]};
        const auto it = vertex_ids.find(q);
        if (it == vertex_ids.end()) { complete = false; break; }
        int best = -1;
        double bd = 1e300;
        for (int v : it->second) {
          const double d = (verts[v].x - r.x).squaredNorm();
          if (d < bd) { bd = d; best = v; }
        }
        h[i] = best;
      }
      if (!complete) { ++X.incomplete_cells; continue; }
      std::array<int, 8> s = h;
      std::sort(s.begin(), s.end());
      if (seen.insert(s).second) hexes.push_back(h);
    }
  }

  // 4. Keep the vertices the hexes use, in order of first use.
  std::vector<int> new_id(verts.size(), -1);
  for (Hex& h : hexes) {
    for (int& v : h) {
      if (new_id[v] < 0) {
        new_id[v] = X.mesh.num_vertices();
        X.mesh.vertices.push_back(verts[v].x);
        X.boundary_vertex.push_back(verts[v].boundary ? 1 : 0);
      }
      v = new_id[v];
    }
  }
  X.mesh.hexes = std::move(hexes);
  return X;
}

}  // namespace skewframe
