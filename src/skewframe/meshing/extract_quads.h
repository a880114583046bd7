// Extraction of the quad mesh of an integer-grid map: the integer iso-lines of the
// parametrization, clipped triangle by triangle (each triangle's iso-lines s = k and
// t = k are straight segments in it, split at the integer points along them), merged
// across triangle edges and cuts by position, contracted to edges between integer
// points, and the faces of that planar graph traced (next half-edge = the one just
// clockwise of the twin at the arrival vertex). In the spirit of QEx (Ebke, Bommes,
// Chen, Kobbelt, "QEx: Robust Quad Mesh Extraction", SIGGRAPH Asia 2013), simplified
// for planar domains, where the plane itself orders the edges at a vertex: written by
// hand because QEx is not a Debian package.
// Where the map collapses (a singularity or a boundary line rounded onto a nearby
// boundary) a face may have more than four corners: an even one is cut into quads, an
// odd one first gets the middle node of its longest boundary edge as one more corner, or,
// without one, is joined by a strip of split edges to another odd face or a boundary edge.
// A vertex the rounding put on a boundary iso-line without being on the boundary (a
// singularity within half a quad of it) is moved onto the boundary (snapped_to_boundary).
#pragma once
#include <vector>

#include "skewframe/meshing/integer_grid_map.h"
#include "skewframe/meshing/quad_mesh.h"

namespace skewframe {

struct QuadExtraction2D {
  QuadMesh2D mesh;
  std::vector<Seg> edges;          // the extracted quad edges (vertex ids of mesh)
  int non_quad_faces = 0;          // interior faces that could not be made quads (dropped)
  std::vector<Vec2> bad_faces;     // a corner of each of them
  int collapsed_digons = 0;        // two-edge faces of a collapsed strip, merged to one edge
  int parity_fixes = 0;            // odd faces joined by a strip of split edges
  int split_faces = 0;             // faces of 6, 8, ... corners cut into quads
  int dangling_ends = 0;           // iso-line ends not at an integer point
  int snapped_to_boundary = 0;     // quad-boundary vertices moved onto the domain boundary
};

QuadExtraction2D extract_quads_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                  const GridMap2D& map, double edge_length);

}  // namespace skewframe
