// Edge connectivity, boundary loops and components of a triangle mesh (planar or a surface).
#include "skewframe/mesh/tri_topology.h"

#include <algorithm>
#include <numeric>
#include <string>
#include <unordered_map>

#include "skewframe/core/errors.h"

namespace skewframe {

int TriTopology::euler_characteristic() const {
  return static_cast<int>(vertex_tris.size()) - static_cast<int>(edges.size()) +
         static_cast<int>(tri_edges.size());
}

namespace {
// A vertex as the input numbers it (0-based point index), for messages.
std::string raw_id(const TriMesh2D& mesh, int v) {
  return std::to_string(mesh.raw_vertex.empty() ? v : mesh.raw_vertex[v]);
}

int find_root(std::vector<int>& p, int x) {
  while (p[x] != x) { p[x] = p[p[x]]; x = p[x]; }
  return x;
}
}  // namespace

TriTopology build_tri_topology(const TriMesh2D& mesh) {
  TriTopology T;
  const int nv = mesh.num_vertices(), nf = mesh.num_facets();
  T.tri_edges.resize(nf);
  T.vertex_tris.assign(nv, {});
  std::unordered_map<long long, int> edge_id;
  edge_id.reserve(std::size_t(nf) * 2);
  for (int t = 0; t < nf; ++t) {
    const auto& f = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      T.vertex_tris[f[k]].push_back(t);
      const int a = f[k], b = f[(k + 1) % 3];
      const int lo = std::min(a, b), hi = std::max(a, b);
      const long long key = (long long)lo * nv + hi;
      auto [it, inserted] = edge_id.try_emplace(key, static_cast<int>(T.edges.size()));
      const int e = it->second;
      if (inserted) {
        T.edges.push_back({lo, hi});
        T.edge_tris.push_back({t, -1});
      } else {
        auto& et = T.edge_tris[e];
        if (et[1] >= 0) {
          throw InputError(mesh.source + ": non-manifold edge between vertices " + raw_id(mesh, lo) +
                           " and " + raw_id(mesh, hi) + " (triangles " + std::to_string(et[0]) + ", " +
                           std::to_string(et[1]) + " and " + std::to_string(t) + " share it)");
        }
        // Consistent orientation: the neighbour must run the edge the other way.
        const auto& g = mesh.triangles[et[0]];
        for (int j = 0; j < 3; ++j) {
          if (g[j] == a && g[(j + 1) % 3] == b) {
            throw InputError(mesh.source + ": triangles " + std::to_string(et[0]) + " and " +
                             std::to_string(t) + " overlap (the domain folds over itself)");
          }
        }
        et[1] = t;
      }
      T.tri_edges[t][k] = e;
    }
  }
  T.boundary_vertex.assign(nv, 0);
  std::vector<int> next(nv, -1);
  for (int e = 0; e < static_cast<int>(T.edges.size()); ++e) {
    if (T.edge_tris[e][1] >= 0) { T.pairs.push_back(e); continue; }
    T.boundary_edges.push_back(e);
    const int t = T.edge_tris[e][0];
    const auto& f = mesh.triangles[t];
    int k = 0;
    while (T.tri_edges[t][k] != e) ++k;
    const int a = f[k], b = f[(k + 1) % 3];  // domain on the left of a -> b
    if (next[a] >= 0) {
      throw InputError(mesh.source + ": non-manifold vertex " + raw_id(mesh, a) +
                       " (the boundary touches itself there)");
    }
    next[a] = b;
    T.boundary_vertex[a] = T.boundary_vertex[b] = 1;
  }
  // Every vertex's triangles form one fan (two cones touching at a vertex do not).
  for (int v = 0; v < nv; ++v) {
    const auto& ring = T.vertex_tris[v];
    const int n = static_cast<int>(ring.size());
    if (n < 2) continue;
    std::vector<int> group(n);
    std::iota(group.begin(), group.end(), 0);
    auto pos = [&](int t) { return static_cast<int>(std::find(ring.begin(), ring.end(), t) - ring.begin()); };
    for (int r = 0; r < n; ++r) {
      const int t = ring[r];
      for (int k = 0; k < 3; ++k) {
        const int e = T.tri_edges[t][k];
        if (T.edges[e][0] != v && T.edges[e][1] != v) continue;
        const int o = T.edge_tris[e][0] == t ? T.edge_tris[e][1] : T.edge_tris[e][0];
        if (o < 0) continue;
        const int a = find_root(group, r), b = find_root(group, pos(o));
        if (a != b) group[std::max(a, b)] = std::min(a, b);
      }
    }
    for (int r = 0; r < n; ++r) {
      if (find_root(group, r) != 0) {
        throw InputError(mesh.source + ": non-manifold vertex " + raw_id(mesh, v) +
                         " (its triangles form more than one fan: parts of the surface touch there)");
      }
    }
  }
  std::vector<char> seen(nv, 0);
  for (int e : T.boundary_edges) {
    int s = T.edges[e][0];
    if (next[s] < 0) s = T.edges[e][1];
    if (seen[s]) continue;
    std::vector<int> loop;
    int v = s;
    while (!seen[v]) {
      seen[v] = 1;
      loop.push_back(v);
      v = next[v];
      SKEWFRAME_CHECK(v >= 0);
    }
    T.boundary_loops.push_back(std::move(loop));
  }
  std::vector<int> parent(nf);
  std::iota(parent.begin(), parent.end(), 0);
  for (int e : T.pairs) {
    const int a = find_root(parent, T.edge_tris[e][0]), b = find_root(parent, T.edge_tris[e][1]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  T.component.assign(nf, -1);
  std::vector<int> label(nf, -1);
  for (int t = 0; t < nf; ++t) {
    const int r = find_root(parent, t);
    if (label[r] < 0) label[r] = T.num_components++;
    T.component[t] = label[r];
  }
  return T;
}

}  // namespace skewframe
