// Quality of a quad mesh of a planar domain or a curved surface, measured the same way
// for our meshes and for gmsh's (bench/quad): element validity, vertex irregularity,
// conformity to the domain and alignment with a frame field. On a surface every measure
// is taken in 3D: corners' cross products along the quad's normal (quad_normal: its
// vector area's direction, signed by the surface normals under it), distances in space,
// the area as the sum of the quads' vector area magnitudes (negative when flipped), and the field's frame of the triangle under the vertex nearer an edge's
// midpoint, the edge projected onto it.
//  - scaled Jacobian of a quad: the smallest, over its four corners, of
//    cross(e_next, e_prev) / (|e_next| |e_prev|) (Knupp, "Achieving finite element mesh
//    quality via optimization of the Jacobian matrix norm", 2000): 1 for a rectangle,
//    sin(30 deg) = 0.5 for a 30 deg rhombus, <= 0 for an inverted or degenerate quad;
//  - valence: the number of mesh edges at a vertex; an interior vertex is irregular when
//    its valence is not 4, a boundary vertex that is not a sharp corner when not 3;
//  - sharp corners kept: corners of the domain that are vertices of the quad mesh;
//  - boundary distance: the largest distance of a boundary vertex of the quad mesh to the
//    domain's boundary edges;
//  - field alignment: per quad edge, the angle between the edge and the nearer of the two
//    lines of the frame of the triangle under the edge's midpoint.
#pragma once
#include <map>
#include <vector>

#include "skewframe/field/frame_field_2d.h"
#include "skewframe/meshing/quad_mesh.h"
#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"

namespace skewframe {

struct QuadQuality2D {
  int quads = 0, vertices = 0;
  int boundary_vertices = 0;
  std::map<int, int> interior_irregular;  // valence -> count, valence != 4
  std::map<int, int> boundary_irregular;  // valence -> count, non-corner boundary, != 3
  int irregular_interior = 0, irregular_boundary = 0;
  double sj_min = 0, sj_mean = 0;
  std::vector<double> sj_bins;  // histogram edges: (-inf, 0], (0, 0.1], ..., (0.9, 1]
  std::vector<int> sj_histogram;
  int inverted = 0;             // scaled Jacobian <= 0
  double area = 0;
  int corners = 0, corners_kept = 0;
  double boundary_distance = 0;
  double angle_dev_mean_deg = -1, angle_dev_max_deg = -1;  // -1: no field given
};

// Scaled Jacobian of one quad (see above).
double scaled_jacobian(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);
// The same for a quad in 3D, cross products measured along the unit normal n (its
// direction is what counts: n need not be unit).
double scaled_jacobian(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& n);
// The unit normal of quad i: the plane's; on a surface the direction of its vector area
// (c - a) x (d - b), turned to the side of the surface normals under its corners. A quad
// flipped against the surface has corners turning clockwise about it.
Vec3 quad_normal(const QuadMesh2D& quads, int i);
// Quad i of a mesh, its corners' cross products along quad_normal (so a quad flipped
// against the surface normal has a negative value).
double quad_scaled_jacobian(const QuadMesh2D& quads, int i);

// `corners`: vertex ids of the domain's sharp corners; `field` may be null.
QuadQuality2D measure_quads_2d(const QuadMesh2D& quads, const TriMesh2D& domain,
                               const TriTopology& topo, const std::vector<int>& corners,
                               const FrameField2D* field);

}  // namespace skewframe
