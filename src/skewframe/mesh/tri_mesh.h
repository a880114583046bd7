// TriMesh2D: the triangle mesh a 2D field lives on: a planar domain, or a curved
// manifold surface (MATH.md sec. 9).
//  - Planar: built from a RawMesh whose triangles all lie in one plane of 3D space (any
//    plane: the plane is fitted, the mesh is expressed in an orthonormal frame of it,
//    and `plane` maps results back to 3D). Triangles are counter-clockwise in the plane
//    frame, and every facet's tangent basis is the plane frame's (e1, e2).
//  - Surface (is_surface()): `points` holds the 3D positions and `basis` a tangent basis
//    per facet (n its unit normal, e2 = n x e1; e1 along the edge f[0] -> f[1] on the
//    first facet of each component, transported from its breadth-first parent across
//    their shared edge on every other, so the pairs of that spanning tree do not turn);
//    triangles are consistently oriented (counter-clockwise about n; on a closed
//    component n points outward). `vertices` then holds the projection onto the fitted
//    plane, which no field computation reads.
// Field directions are 2D vectors in their facet's tangent basis in both cases; the
// accessors below (tangent, dir3d, point3d, ...) hide which case it is. Only
// connectivity and positions live here; fields are separate.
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

// The tangent basis of one facet of a curved surface.
struct TangentBasis {
  Vec3 e1, e2, n;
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
  // The model surface of each facet (the file's triangle entity tags, e.g. gmsh's
  // geometric surfaces); empty when the file has none.
  std::vector<int> triangle_tags;
  // Curved surfaces only (both empty for a planar domain).
  std::vector<Vec3> points;         // #V x 3
  std::vector<TangentBasis> basis;  // #F

  bool is_surface() const { return !basis.empty(); }
  // Position of vertex v in 3D.
  Vec3 point3d(int v) const { return is_surface() ? points[v] : plane.to3d(vertices[v]); }
  // The vector from vertex a to vertex b in facet t's tangent basis (projected onto its
  // plane on a surface; a and b need not be corners of t).
  Vec2 tangent(int t, int a, int b) const {
    return is_surface() ? local(t, points[b] - points[a]) : Vec2(vertices[b] - vertices[a]);
  }
  // A 3D vector in facet t's tangent basis (its projection onto the facet's plane).
  Vec2 local(int t, const Vec3& d) const {
    if (!is_surface()) return {d.dot(plane.e1), d.dot(plane.e2)};
    return {d.dot(basis[t].e1), d.dot(basis[t].e2)};
  }
  // A direction of facet t's tangent basis in 3D.
  Vec3 dir3d(int t, const Vec2& d) const {
    return is_surface() ? Vec3(d.x() * basis[t].e1 + d.y() * basis[t].e2) : plane.dir3d(d);
  }
  // The point at `offset` (tangent basis of t) from facet t's centroid, in 3D.
  Vec3 at3d(int t, const Vec2& offset) const {
    return is_surface() ? Vec3(centroid3d(t) + dir3d(t, offset)) : plane.to3d(centroid(t) + offset);
  }
  Vec3 centroid3d(int t) const;
  // Unit normal of facet t (the plane's normal on a planar domain).
  Vec3 normal(int t) const { return is_surface() ? basis[t].n : plane.normal; }
  // Connection angle t_ij of facets i and j across their shared edge (vertices a, b):
  // the edge's angle in j's tangent basis minus its angle in i's, in (-pi, pi] (the
  // discrete Levi-Civita connection, MATH.md sec. 9). A direction at angle x in j's basis
  // is at x - t_ij in i's after unfolding j onto i's plane about the edge. Exactly 0 on
  // a planar domain.
  double connection_angle(int i, int j, int a, int b) const;
  // Interior angle of facet t at its corner k, in (0, pi).
  double corner_angle(int t, int k) const;

  int num_vertices() const { return static_cast<int>(vertices.size()); }
  int num_facets() const { return static_cast<int>(triangles.size()); }
  double area(int t) const;        // > 0
  Vec2 centroid(int t) const;      // planar domains: in the plane frame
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

// The mesh a 2D field is computed on: planar_tri_mesh when the triangles are coplanar
// (the same mesh, bit for bit), else a curved surface (is_surface()). A surface must be a
// manifold (every edge in at most two triangles, every vertex's triangles one fan) and
// orientable; triangles are reoriented consistently, outward on closed components. Any
// genus, open or closed, several components. Throws InputError naming raw.source for the
// planar checks above, non-manifold edges or vertices, and non-orientable surfaces.
TriMesh2D build_tri_mesh(const RawMesh& raw, const PlanarMeshOptions& opt = {});

namespace detail {
// Shared with build_tet_mesh; `raw_ids` name the points in messages.
void check_coordinate_range(const std::string& source, const std::vector<Vec3>& pts,
                            const std::vector<int>& raw_ids);
void check_duplicate_points(const std::string& source, const std::vector<Vec3>& pts,
                            const std::vector<int>& raw_ids);
}  // namespace detail

}  // namespace skewframe
