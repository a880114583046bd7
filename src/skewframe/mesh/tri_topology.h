// TriTopology: edge-based connectivity of a TriMesh2D.
//  - edges[e] = {a, b} with a < b; edge_tris[e] = {t0, t1} (t1 = -1 on the boundary)
//  - tri_edges[t][k] = the edge joining triangles[t][k] and triangles[t][(k+1)%3]
//  - pairs: the interior edges, i.e. the set E of adjacent facet pairs (MATH.md sec. 1)
//  - boundary_loops: closed vertex loops, each oriented with the domain on its left
//  - vertex_tris: triangles around each vertex (unordered)
#pragma once
#include <vector>

#include "skewframe/core/types.h"
#include "skewframe/mesh/tri_mesh.h"

namespace skewframe {

struct TriTopology {
  std::vector<Seg> edges;
  std::vector<std::array<int, 2>> edge_tris;
  std::vector<std::array<int, 3>> tri_edges;
  std::vector<int> pairs;           // interior edge ids
  std::vector<int> boundary_edges;  // boundary edge ids
  std::vector<char> boundary_vertex;
  std::vector<std::vector<int>> vertex_tris;
  std::vector<std::vector<int>> boundary_loops;  // vertex ids, domain on the left
  int num_components = 0;
  std::vector<int> component;  // per triangle

  bool is_boundary_edge(int e) const { return edge_tris[e][1] < 0; }
  // Euler characteristic V - E + F.
  int euler_characteristic() const;
};

// Throws InputError on non-manifold edges (shared by more than two triangles),
// non-manifold vertices (a boundary touching itself, or triangles around a vertex that
// form more than one fan) and inconsistently oriented neighbours.
TriTopology build_tri_topology(const TriMesh2D& mesh);

}  // namespace skewframe
