// Singular edges of a 3D frame field (MATH.md sec. 6). For each interior edge, compose
// the matchings around its ring of tets: across each face, the signed permutation P
// that best aligns the next frame's directions with the current one's (maximizing
// sum_i s_i <a_i, b_pi(i)>) among those that keep the two frames' orientation (a frame
// matching: see singular_edges_3d.cpp). The composition around the ring is classified:
//  - identity: regular, unless the directions turned by whole turns about the edge
//    (index +-1): other;
//  - a quarter turn (P^4 = I, P^2 != I) keeping one direction (the one running along
//    the edge): singular; the sense of the turn, from the accumulated rotation of the
//    two transverse directions about the edge's orientation, gives valence 3 (+1/4) or
//    5 (-1/4);
//  - anything else: "other" (invalid for hex meshing).
// Boundary edges where the boundary is smooth (its dihedral angle within the feature
// angle of 180 deg; sharp feature edges are the constraints' business) are classified
// by the hexes the field puts around them (as 2D boundary vertices by their quads),
// reported apart: see classify_boundary_edge_3d.
#pragma once
#include <array>
#include <vector>

#include "skewframe/field/frame_field_3d.h"
#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"

namespace skewframe {

enum class EdgeKind { Regular = 0, Valence3 = 3, Valence5 = 5, Other = -1 };

// What an "other" interior edge's composed matching P is (with det P = sign of the
// permutation x the product of the signs):
//  - WholeTurn: P = I, the transverse directions turned by a non-zero multiple of a
//    whole turn about the edge (index +-1);
//  - HalfTurn: a proper half turn (about a frame direction: the identity permutation
//    with two signs flipped; or about the bisector of two directions: those two
//    exchanged with equal signs, the third flipped);
//  - ThreeQuarterTurn: a quarter-turn matching whose transverse directions turned by
//    +-3/4 (or +-5/4, ...) of a turn about the edge;
//  - QuarterTurnOffEdge: a quarter-turn matching whose transverse directions turned by
//    an even number of quarters about the edge, which a turn about a direction along
//    the edge cannot give: its kept direction does not run along the edge;
//  - ThreeCycle: a 120 deg turn about a diagonal of the frame (the three directions
//    cyclically exchanged): the product of two quarter turns about different
//    directions, as where two singular lines of different axes share an edge;
//  - Jump: an improper P (det -1). The matching keeps the orientation of frames that
//    have one, so only a ring through a frame too flat to have one (|det| < 1e-6)
//    composes to it: the frames are not resolved there.
enum class OtherEdgeType { None = 0, WholeTurn, HalfTurn, ThreeQuarterTurn, QuarterTurnOffEdge, ThreeCycle, Jump };
const char* other_edge_type_name(OtherEdgeType t);  // "whole_turn", "half_turn", ...

struct SingularEdge {
  int edge;
  EdgeKind kind;
  OtherEdgeType other_type = OtherEdgeType::None;  // for kind Other
};

// A boundary edge by the number n of hexes the field puts around it (2 on a smooth
// boundary): n = 1 is index +1/4, n = 3 index -1/4, anything else (or a tracked normal
// that ends along the edge) other.
enum class BoundaryEdgeKind { Regular = 0, PlusQuarter = 1, MinusQuarter = -1, Other = 2 };

struct BoundarySingularEdge {
  int edge;
  BoundaryEdgeKind kind;
  int hexes;  // n; -1 for Other without a count
};

struct SingularEdges3D {
  std::vector<SingularEdge> edges;       // the non-regular interior edges
  int valence3 = 0, valence5 = 0, other = 0;
  // The "other" edges by OtherEdgeType (index OtherEdgeType; [0] unused).
  std::array<int, 7> other_by_type{};
  // Boundary edges on smooth parts of the boundary (boundary_checked of them): the
  // non-regular ones, by kind. boundary_skipped: sharp feature edges and pinches.
  std::vector<BoundarySingularEdge> boundary_edges;
  int boundary_plus = 0, boundary_minus = 0, boundary_other = 0;
  int boundary_checked = 0, boundary_skipped = 0;
  // The singular graph as polylines: chains of singular edges through vertices where
  // exactly two singular edges meet; each polyline is a list of vertex ids.
  std::vector<std::vector<int>> polylines;
};

// *other_type (if non-null) receives the OtherEdgeType of an Other edge (None otherwise).
EdgeKind classify_edge_3d(const TetMesh& mesh, const TetTopology& topo,
                          const FrameField3D& field, int edge, OtherEdgeType* other_type = nullptr);

// A boundary edge (topo.edge_boundary): the open ring is walked from the tet on its
// first boundary face to the tet on its last, tracking the frame by the same matching
// as interior rings. The direction that holds the first face's normal is followed: on a
// regular edge it ends as the last face's normal, having turned about the edge as the
// boundary bends. The frame's two transverse lines (the normal and the other direction
// off the edge) cut the plane about the edge into sectors of beta and 180 - beta deg
// (90 and 90 when orthogonal); each sector more that the tracked direction turns (in
// the sense of the ring, beyond the bend) takes a hex away from the 2 around a smooth
// boundary edge, each sector less adds one: n = 2 - q, q even when it ends on the
// normal, odd when it ends on the other transverse direction (the matching says which).
// Ending along the edge is other. *hexes (if non-null) receives n (-1 for other with
// n <= 0 or without a count). Returns Regular for an edge that is sharp
// (|alpha - 180 deg| at least the feature angle, alpha the interior dihedral angle:
// *hexes = 0) or where the domain pinches (several fans: *hexes = 0).
BoundaryEdgeKind classify_boundary_edge_3d(const TetMesh& mesh, const TetTopology& topo,
                                           const FrameField3D& field, int edge,
                                           double feature_angle_deg, int* hexes = nullptr);

SingularEdges3D singular_edges_3d(const TetMesh& mesh, const TetTopology& topo,
                                  const FrameField3D& field, double feature_angle_deg = 30.0);

// The polylines of SingularEdges3D for a given set of edges: maximal chains through
// vertices of singular degree 2, each starting at a vertex of another degree, in the
// order of `edges`; closed loops (every vertex of degree 2) repeat their first vertex
// at the end.
std::vector<std::vector<int>> singular_polylines(const TetTopology& topo,
                                                 const std::vector<SingularEdge>& edges);

}  // namespace skewframe
