// RawMesh: what a reader returns, before any topology is built. Element kinds are kept
// apart; readers keep every kind they meet (points, lines, triangles, tets) and drop
// others (quads, hexes, ...) into `ignored_elements`. Vertex ids are 0-based indices into
// `points`. Entity tags (gmsh geometric entities / MEDIT references / VTK cell data) are
// optional: an empty vector means "not provided"; otherwise it is parallel to its
// element vector.
#pragma once
#include <string>
#include <vector>

#include "skewframe/core/types.h"

namespace skewframe {

struct RawMesh {
  std::string source;              // the file it came from (for error messages)
  std::vector<Vec3> points;        // #points, 2D files get z = 0
  std::vector<Tri> triangles;      // #T x 3 vertex ids
  std::vector<Tet> tets;           // #K x 4 vertex ids
  std::vector<Seg> lines;          // #L x 2 vertex ids (feature hints in 2D)
  std::vector<int> corners;        // point elements: vertex ids (corner hints in 2D)
  std::vector<int> triangle_tags;  // optional, parallel to triangles
  std::vector<int> line_tags;      // optional, parallel to lines
  std::size_t ignored_elements = 0;
  // When this mesh was made from a model: the target edge length used (0: the file's
  // own sizes) and the rule that chose it (the size given, or the CAD default's rule).
  double mesh_size = 0;
  std::string mesh_size_rule;
};

}  // namespace skewframe
