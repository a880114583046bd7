// HexMesh: an all-hex mesh of a 3D domain. Corners in the VTK / MEDIT / gmsh order:
// 0..3 the bottom face (0,0,0) (1,0,0) (1,1,0) (0,1,0), 4..7 the top face above them, so
// that a positively oriented hex has det[x1 - x0, x3 - x0, x4 - x0] > 0. Only
// connectivity and positions; quality measures are in hex_quality.h.
#pragma once
#include <array>
#include <vector>

#include "skewframe/core/types.h"

namespace skewframe {

using Hex = std::array<int, 8>;

struct HexMesh {
  std::vector<Vec3> vertices;
  std::vector<Hex> hexes;

  int num_vertices() const { return static_cast<int>(vertices.size()); }
  int num_hexes() const { return static_cast<int>(hexes.size()); }
};

// The 6 faces of a hex as corner indices, each counter-clockwise seen from outside.
inline const std::array<std::array<int, 4>, 6>& hex_faces() {
  static const std::array<std::array<int, 4>, 6> f = {{{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                        {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
  return f;
}
// The 12 edges of a hex as corner pairs.
inline const std::array<std::array<int, 2>, 12>& hex_edges() {
  static const std::array<std::array<int, 2>, 12> e = {{{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                                        {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}}};
  return e;
}

}  // namespace skewframe
