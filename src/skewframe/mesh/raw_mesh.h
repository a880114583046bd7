// RawMesh: what a reader returns, before any topology is built. Element kinds are kept
// apart; readers keep every kind they meet (points, lines, triangles, tets), split faces
// of more corners (quads, polygons) into triangles (split_polygons counts them), count
// volume cells other than tets (hexahedra, prisms, pyramids: ignored_volumes; the tet
// pipelines refuse such meshes) and drop anything else into `ignored_elements`. Vertex
// ids are 0-based indices into `points`. Entity tags (gmsh geometric entities / MEDIT
// references / VTK cell data) are optional: an empty vector means "not provided";
// otherwise it is parallel to its element vector.
#pragma once
#include <cstddef>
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
  std::size_t ignored_volumes = 0;  // hexahedra, prisms, pyramids, ... (not tetrahedra)
  std::size_t split_polygons = 0;   // faces of 4 or more corners, now in `triangles`
  // When this mesh was made from a model: the target edge length used (0: the file's
  // own sizes) and the rule that chose it (the size given, or the CAD default's rule).
  double mesh_size = 0;
  std::string mesh_size_rule;
};

// Whether the mesh has volume elements (tets, or cells the tet pipelines refuse): the
// commands then take the 3D route, which reports the refused cells.
inline bool has_volume(const RawMesh& m) { return !m.tets.empty() || m.ignored_volumes > 0; }
// What a command that refuses volumes calls them in its message: "tetrahedra" when
// the mesh has any, else "volume elements".
inline const char* volume_kind(const RawMesh& m) { return m.tets.empty() ? "volume elements" : "tetrahedra"; }

// Appends a face of n corners (0-based ids, in order around it) to the triangles: fewer
// than 3 are counted in ignored_elements; a triangle as it is; a quad along the diagonal
// whose two triangles face the same way (the shorter one when both do: a non-convex quad
// has one valid diagonal); a larger polygon as a fan from its first corner (mesh files'
// polygons are convex). `tag` goes to triangle_tags when the mesh keeps tags (has_tags).
// Ids out of range are left for the mesh checks to report (the quad then takes its first
// diagonal).
void add_face(RawMesh& mesh, const int* ids, std::size_t n, bool has_tags = false, int tag = 0);

}  // namespace skewframe
