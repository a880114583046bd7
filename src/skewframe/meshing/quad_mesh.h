// QuadMesh2D: an all-quad mesh of a planar domain or of a curved triangle surface.
//  - Planar: `vertices` in the 2D coordinates of the domain's plane (PlaneFrame maps to
//    3D), quads counter-clockwise.
//  - Surface (is_surface()): `points` holds the 3D positions, `normals` the unit surface
//    normal under each vertex (the quads are counter-clockwise about it) and `vertices`
//    the projection onto the surface's fitted plane (as in TriMesh2D: nothing measured
//    reads it).
// Only connectivity and positions; quality measures are in quad_quality.h.
#pragma once
#include <array>
#include <vector>

#include "skewframe/core/types.h"
#include "skewframe/mesh/tri_mesh.h"

namespace skewframe {

using Quad = std::array<int, 4>;

struct QuadMesh2D {
  std::vector<Vec2> vertices;        // #V
  std::vector<Quad> quads;           // #Q, counter-clockwise
  std::vector<char> boundary_vertex; // #V: 1 when on the domain boundary
  PlaneFrame plane;
  // Curved surfaces only (both empty for a planar domain).
  std::vector<Vec3> points;   // #V x 3
  std::vector<Vec3> normals;  // #V: unit surface normal
  std::vector<int> host;      // #V: a triangle of the domain under the vertex (-1: unknown)

  bool is_surface() const { return !points.empty(); }
  Vec3 point3d(int v) const { return is_surface() ? points[v] : plane.to3d(vertices[v]); }
  Vec3 normal(int v) const { return is_surface() ? normals[v] : plane.normal; }
  int num_vertices() const { return static_cast<int>(vertices.size()); }
  int num_quads() const { return static_cast<int>(quads.size()); }
};

}  // namespace skewframe
