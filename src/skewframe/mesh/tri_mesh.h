// TriMesh2D: a triangle mesh of a planar domain, in 2D coordinates of its plane.
// Built from a RawMesh whose triangles all lie in one plane of 3D space (any plane:
// the plane is fitted, the mesh is expressed in an orthonormal frame of it, and
// `plane` maps results back to 3D). Triangles are oriented counter-clockwise in the
// plane frame. Only connectivity and positions live here; fields are separate.
#pragma once
#include <string>
#include <vector>

#include "skewframe/core/types.h"
#include "skewframe/mesh/raw_mesh.h"

namespace skewframe {

struct PlaneFrame {
  Vec3 origin = Vec3::Zero();
  Vec3 e1 = Vec3::UnitX(), e2 = Vec3::UnitY(), normal = Vec3::UnitZ();
  Vec3 to3d(const Vec2& p) const { return origin + p.x() * e1 + p.y() * e2; }
  Vec3 dir3d(const Vec2& d) const { return d.x() * e1 + d.y() * e2; }
  Vec2 to2d(const Vec3& p) const { return {(p - origin).dot(e1), (p - origin).dot(e2)}; }
};

struct TriMesh2D {
  std::string source;
  std::vector<Vec2> vertices;   // #V x 2, in the plane frame
  std::vector<Tri> triangles;   // #F x 3, counter-clockwise
  std::vector<int> raw_vertex;  // #V: index of each vertex in the RawMesh points
  PlaneFrame plane;
  // Corner / feature hints carried over from the file (vertex ids in this mesh).
  std::vector<int> corner_hints;
  std::vector<Seg> line_hints;

  int num_vertices() const { return static_cast<int>(vertices.size()); }
  int num_facets() const { return static_cast<int>(triangles.size()); }
  double area(int t) const;        // > 0
  Vec2 centroid(int t) const;
  double total_area() const;
  double bbox_diagonal() const;
};

struct PlanarMeshOptions {
  // Largest distance of a vertex from the fitted plane, relative to the bounding box
  // diagonal, for the mesh to count as planar.
  double planarity_tolerance = 1e-6;
};

// Builds the planar mesh. Throws InputError (naming raw.source) when there are no
// triangles, an index is out of range, a coordinate is not finite, the triangles are
// not coplanar, or a triangle has (near) zero area. Unreferenced points are dropped.
// Also rejects two referenced points at the same position (duplicate vertices: they
// would cut the domain open along a crack), coordinates beyond 1e100 in magnitude and
// meshes less than 1e-100 across (areas would overflow or underflow); the message
// says when non-planar triangles form a closed surface (no boundary).
TriMesh2D planar_tri_mesh(const RawMesh& raw, const PlanarMeshOptions& opt = {});

namespace detail {
// Shared with build_tet_mesh; `raw_ids` name the points in messages.
void check_coordinate_range(const std::string& source, const std::vector<Vec3>& pts,
                            const std::vector<int>& raw_ids);
void check_duplicate_points(const std::string& source, const std::vector<Vec3>& pts,
                            const std::vector<int>& raw_ids);
}  // namespace detail

}  // namespace skewframe
