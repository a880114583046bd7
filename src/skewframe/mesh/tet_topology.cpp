// Face and edge connectivity of a tetrahedral mesh (MATH.md sec. 1: the pairs E of
// facets sharing a triangle; sec. 6: the rings of tets around edges that singular
// edges are read from), outward boundary triangles, components.
#include "skewframe/mesh/tet_topology.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "skewframe/core/errors.h"

namespace skewframe {

int TetTopology::euler_characteristic() const {
  return static_cast<int>(boundary_vertex.size()) - static_cast<int>(edges.size()) +
         static_cast<int>(faces.size()) - static_cast<int>(tet_faces.size());
}

namespace {

int find_root(std::vector<int>& p, int x) {
  while (p[x] != x) { p[x] = p[p[x]]; x = p[x]; }
  return x;
}

// Parity (0 even, 1 odd) of the permutation of distinct values in `v`.
template <std::size_t N>
int parity(const std::array<int, N>& v) {
  int inv = 0;
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = i + 1; j < N; ++j) inv += v[i] > v[j];
  return inv & 1;
}

// A vertex as the input numbers it (0-based point index), for messages.
std::string raw_id(const TetMesh& mesh, int v) {
  return std::to_string(mesh.raw_vertex.empty() ? v : mesh.raw_vertex[v]);
}

constexpr int kEdgeLocal[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

}  // namespace

TetTopology build_tet_topology(const TetMesh& mesh) {
  TetTopology T;
  const int nv = mesh.num_vertices(), nk = mesh.num_facets();
  T.tet_faces.resize(nk);
  // outward[k][i]: the stored (sorted) triple of face i of tet k is oriented outward of k.
  std::vector<std::array<char, 4>> outward(nk);
  // Faces and edges are looked up among those of their smallest vertex (a handful each):
  // faster than a global hash map, and the ids stay in order of first occurrence.
  std::vector<std::vector<std::array<int, 3>>> faces_at(nv);  // (b, c, id) of faces (a, b, c)
  for (int k = 0; k < nk; ++k) {
    const Tet& t = mesh.tets[k];
    for (int i = 0; i < 4; ++i) {
      // Vertices in tet order; for a positively oriented tet this order is outward
      // when i is even (face 0 = (1,2,3), face 1 = (0,2,3) reversed, ...).
      Tri f;
      int n = 0;
      for (int j = 0; j < 4; ++j)
        if (j != i) f[n++] = t[j];
      Tri s = f;
      std::sort(s.begin(), s.end());
      // Parity of the permutation taking s to f.
      std::array<int, 3> pos;
      for (int j = 0; j < 3; ++j) pos[j] = static_cast<int>(std::find(s.begin(), s.end(), f[j]) - s.begin());
      outward[k][i] = static_cast<char>(((i & 1) ^ parity(pos)) == 0);
      int fid = -1;
      for (const auto& x : faces_at[s[0]])
        if (x[0] == s[1] && x[1] == s[2]) { fid = x[2]; break; }
      if (fid < 0) {
        fid = static_cast<int>(T.faces.size());
        faces_at[s[0]].push_back({s[1], s[2], fid});
        T.faces.push_back(s);
        T.face_tets.push_back({k, -1});
      } else {
        auto& ft = T.face_tets[fid];
        if (ft[1] >= 0) {
          throw InputError(mesh.source + ": non-manifold face between vertices " + raw_id(mesh, s[0]) + ", " +
                           raw_id(mesh, s[1]) + " and " + raw_id(mesh, s[2]) + " (tets " +
                           std::to_string(ft[0]) + ", " + std::to_string(ft[1]) + " and " + std::to_string(k) +
                           " share it)");
        }
        const int k0 = ft[0];
        int i0 = 0;
        while (T.tet_faces[k0][i0] != fid) ++i0;
        if (outward[k0][i0] == outward[k][i]) {
          throw InputError(mesh.source + ": tets " + std::to_string(k0) + " and " + std::to_string(k) +
                           " overlap (they lie on the same side of their common face)");
        }
        ft[1] = k;
      }
      T.tet_faces[k][i] = fid;
    }
  }

  T.boundary_vertex.assign(nv, 0);
  const int nf = static_cast<int>(T.faces.size());
  for (int f = 0; f < nf; ++f) {
    if (T.face_tets[f][1] >= 0) { T.pairs.push_back(f); continue; }
    const int k = T.face_tets[f][0];
    int i = 0;
    while (T.tet_faces[k][i] != f) ++i;
    Tri tri = T.faces[f];
    if (!outward[k][i]) std::swap(tri[1], tri[2]);
    const Vec3& a = mesh.vertices[tri[0]];
    const Vec3 n = (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a);
    T.boundary_faces.push_back(f);
    T.boundary_tri.push_back(tri);
    T.boundary_normal.push_back(n.normalized());
    for (int v : tri) T.boundary_vertex[v] = 1;
  }

  // Edges in order of first occurrence, with their tets in increasing order.
  std::vector<std::vector<std::array<int, 2>>> edges_at(nv);  // (b, id) of edges (a, b)
  std::vector<std::vector<int>> incident;
  for (int k = 0; k < nk; ++k) {
    const Tet& t = mesh.tets[k];
    for (const auto& le : kEdgeLocal) {
      const int lo = std::min(t[le[0]], t[le[1]]), hi = std::max(t[le[0]], t[le[1]]);
      int eid = -1;
      for (const auto& x : edges_at[lo])
        if (x[0] == hi) { eid = x[1]; break; }
      if (eid < 0) {
        eid = static_cast<int>(T.edges.size());
        edges_at[lo].push_back({hi, eid});
        T.edges.push_back({lo, hi});
        incident.emplace_back();
      }
      incident[eid].push_back(k);
    }
  }

  // Rings. For tet k around edge (a, b) with other vertices c, d (in tet order), the
  // tet spans the wedge from c to d counter-clockwise about a -> b when (a, b, c, d) is
  // an even permutation of the tet's order (positive orientation); walking
  // counter-clockwise leaves it through the face containing d, the one opposite c.
  const int ne = static_cast<int>(T.edges.size());
  T.edge_tets.assign(ne, {});
  T.edge_boundary.assign(ne, 0);
  std::vector<int> ccw_face, cw_face;  // per tet around the edge
  std::vector<char> used;
  for (int e = 0; e < ne; ++e) {
    const auto& inc = incident[e];
    const int m = static_cast<int>(inc.size());
    ccw_face.resize(m);
    cw_face.resize(m);
    for (int j = 0; j < m; ++j) {
      const int k = inc[j];
      const Tet& t = mesh.tets[k];
      std::array<int, 4> perm;
      int n = 0, ia = -1, ib = -1;
      for (int i = 0; i < 4; ++i) {
        if (t[i] == T.edges[e][0]) ia = i;
        else if (t[i] == T.edges[e][1]) ib = i;
      }
      perm[0] = ia;
      perm[1] = ib;
      n = 2;
      for (int i = 0; i < 4; ++i)
        if (i != ia && i != ib) perm[n++] = i;
      const int pc = perm[2], pd = perm[3];
      const bool even = parity(perm) == 0;
      ccw_face[j] = T.tet_faces[k][even ? pc : pd];
      cw_face[j] = T.tet_faces[k][even ? pd : pc];
      if (T.is_boundary_face(ccw_face[j]) || T.is_boundary_face(cw_face[j])) T.edge_boundary[e] = 1;
    }
    auto local = [&](int k) { return static_cast<int>(std::lower_bound(inc.begin(), inc.end(), k) - inc.begin()); };
    used.assign(m, 0);
    auto& ring = T.edge_tets[e];
    ring.reserve(m);
    while (static_cast<int>(ring.size()) < m) {
      // Start of the next fan: a tet whose clockwise face is on the boundary, so that
      // walking counter-clockwise runs to the fan's other end; else any tet (a cycle).
      int s = -1;
      for (int j = 0; j < m && s < 0; ++j)
        if (!used[j] && T.is_boundary_face(cw_face[j])) s = j;
      for (int j = 0; j < m && s < 0; ++j)
        if (!used[j]) s = j;
      int j = s;
      while (j >= 0 && !used[j]) {
        used[j] = 1;
        ring.push_back(inc[j]);
        const auto& ft = T.face_tets[ccw_face[j]];
        const int next = ft[0] == inc[j] ? ft[1] : ft[0];
        j = next < 0 ? -1 : local(next);
      }
    }
  }

  std::vector<int> parent(nk);
  std::iota(parent.begin(), parent.end(), 0);
  for (int f : T.pairs) {
    const int a = find_root(parent, T.face_tets[f][0]), b = find_root(parent, T.face_tets[f][1]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  T.component.assign(nk, -1);
  std::vector<int> label(nk, -1);
  for (int k = 0; k < nk; ++k) {
    const int r = find_root(parent, k);
    if (label[r] < 0) label[r] = T.num_components++;
    T.component[k] = label[r];
  }
  return T;
}

}  // namespace skewframe
