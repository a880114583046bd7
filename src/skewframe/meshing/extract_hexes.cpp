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

}  // namespace

HexExtraction3D extract_hexes_3d(const TetMesh& mesh, const TetTopology& topo, const GridMap3D& map, double tolerance) {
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
