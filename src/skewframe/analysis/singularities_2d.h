// Singularities of a 2D frame field (MATH.md sec. 6 and, on curved surfaces, sec. 9).
// For each interior vertex, walk its ring of triangles; across each edge match the two
// lines of the next frame to the tracked ones (the permutation with the smallest
// squared rotation, each rotation taken in (-pi/2, pi/2]), and accumulate the rotation
// of both tracked directions. The index is (rot(u) + rot(v)) / (4 pi): a multiple of
// 1/4 even when the loop swaps the two skewed directions.
// On a curved surface the frames are compared after transport (each triangle's angles
// carried into the previous one's tangent basis by the connection angle,
// TriMesh2D::connection_angle), and the index adds the vertex's angle defect over 2 pi:
// (rot(u) + rot(v)) / (4 pi) + defect / (2 pi) (Ray et al. 2008). A sharp feature corner
// of a surface is an interior vertex: its index is its corner term.
// Boundary vertices: the frame lines are tracked along the fan from one boundary edge
// to the other, and the quads the field puts at the vertex are counted as the sectors
// its rays cut out of the interior angle: n quads give the term (2 - n) / 4 (MATH.md
// sec. 6: a 90 deg corner 1/4, a straight boundary point 0, a 270 deg corner -1/4),
// exact for skewed frames too. A boundary point other than a sharp corner with a
// non-zero term is a boundary singularity (on a surface the fan is unfolded into its
// first triangle's plane). Poincare-Hopf: the terms of all vertices, interior, boundary
// and corners, sum to chi.
#pragma once
#include <vector>

#include "skewframe/core/types.h"
#include "skewframe/field/frame_field_2d.h"
#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"

namespace skewframe {

struct Singularity2D {
  int vertex = -1;
  double index = 0;  // a multiple of 1/4
  Vec2 position;     // in the plane frame (planar domains; mesh.plane.to3d for 3D)
  bool boundary = false;
  Vec3 point = Vec3::Zero();  // in 3D (TriMesh2D::point3d)
};

// The singularity's position in 3D: `point` on a surface, `position` mapped by the plane
// frame on a planar domain.
inline Vec3 singularity_point_3d(const TriMesh2D& mesh, const Singularity2D& s) {
  return mesh.is_surface() ? s.point : mesh.plane.to3d(s.position);
}

// Index of the field around interior vertex v, in quarters (an integer).
int vertex_index_quarters_2d(const TriMesh2D& mesh, const TriTopology& topo,
                             const FrameField2D& field, int v);

// Term (2 - n) of boundary vertex v, n the quads the field puts there, in quarters.
int boundary_vertex_index_quarters_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                      const FrameField2D& field, int v);

// Term of corner vertex v in quarters: the boundary term at a boundary vertex, the
// index at an interior one (a feature corner of a surface).
int corner_term_quarters_2d(const TriMesh2D& mesh, const TriTopology& topo,
                            const FrameField2D& field, int v);

// All interior vertices other than `corners`, and the boundary vertices other than
// `corners`, with a non-zero index.
std::vector<Singularity2D> singularities_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                            const FrameField2D& field,
                                            const std::vector<int>& corners = {});

}  // namespace skewframe
