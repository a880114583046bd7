// TetMesh: a tetrahedral mesh of a 3D domain. Built from a RawMesh's tets; every tet
// is positively oriented (det[b-a, c-a, d-a] > 0) after construction: inverted tets are
// reoriented and counted (a consistent mesh written with the other handedness is
// common; the count goes to the report as a warning). Connectivity only plus
// positions; fields are separate.
#pragma once
#include <string>
#include <vector>

#include "skewframe/core/types.h"
#include "skewframe/mesh/raw_mesh.h"

namespace skewframe {

struct TetMesh {
  std::string source;
  std::vector<Vec3> vertices;  // #V x 3
  std::vector<Tet> tets;       // #K x 4, positive volume
  std::vector<int> raw_vertex; // #V: index into the RawMesh points
  int reoriented = 0;          // tets whose orientation was flipped on reading
  // Feature hints from the file (vertex ids in this mesh): lines and triangles with
  // entity tags let CAD-based feature detection know the surface patches.
  std::vector<Tri> surface_hints;
  std::vector<int> surface_hint_tags;
  // The model's curves (mesh line elements, with their curve tags when known) and points
  // (point elements): where present, sharp feature detection only looks at them.
  std::vector<Seg> line_hints;
  std::vector<int> line_hint_tags;
  std::vector<int> corner_hints;

  int num_vertices() const { return static_cast<int>(vertices.size()); }
  int num_facets() const { return static_cast<int>(tets.size()); }
  double volume(int k) const;  // > 0
  Vec3 centroid(int k) const;
  double bbox_diagonal() const;
};

// Throws InputError (naming raw.source) when there are no tets, an index is out of
// range, a coordinate is not finite, a tet repeats a vertex or has (near) zero volume,
// two referenced points coincide (duplicate vertices) or coordinates are out of the
// supported range (see planar_tri_mesh).
TetMesh build_tet_mesh(const RawMesh& raw);

}  // namespace skewframe
