// Singular edges of a 3D frame field (MATH.md sec. 6). For each interior edge, compose
// the matchings around its ring of tets: across each face, the signed permutation P
// that best aligns the next frame's directions with the current one's (maximizing
// sum_i |<a_i, b_pi(i)>|, signs from the dot products). The composition around the
// ring is classified:
//  - identity: regular, unless the directions turned by whole turns about the edge
//    (index +-1): other;
//  - a quarter turn (P^4 = I, P^2 != I) keeping one direction (the one running along
//    the edge): singular; the sense of the turn, from the accumulated rotation of the
//    two transverse directions about the edge's orientation, gives valence 3 (+1/4) or
//    5 (-1/4);
//  - anything else: "other" (invalid for hex meshing).
#pragma once
#include <vector>

#include "skewframe/field/frame_field_3d.h"
#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"

namespace skewframe {

enum class EdgeKind { Regular = 0, Valence3 = 3, Valence5 = 5, Other = -1 };

struct SingularEdge {
  int edge;
  EdgeKind kind;
};

struct SingularEdges3D {
  std::vector<SingularEdge> edges;       // the non-regular interior edges
  int valence3 = 0, valence5 = 0, other = 0;
  // The singular graph as polylines: chains of singular edges through vertices where
  // exactly two singular edges meet; each polyline is a list of vertex ids.
  std::vector<std::vector<int>> polylines;
};

EdgeKind classify_edge_3d(const TetMesh& mesh, const TetTopology& topo,
                          const FrameField3D& field, int edge);

SingularEdges3D singular_edges_3d(const TetMesh& mesh, const TetTopology& topo,
                                  const FrameField3D& field);

// The polylines of SingularEdges3D for a given set of edges: maximal chains through
// vertices of singular degree 2, each starting at a vertex of another degree, in the
// order of `edges`; closed loops (every vertex of degree 2) repeat their first vertex
// at the end.
std::vector<std::vector<int>> singular_polylines(const TetTopology& topo,
                                                 const std::vector<SingularEdge>& edges);

}  // namespace skewframe
