// QuadMesh2D: an all-quad mesh of a planar domain, in the 2D coordinates of the domain's
// plane (PlaneFrame maps to 3D), quads counter-clockwise. Only connectivity and
// positions; quality measures are in quad_quality.h.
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

  int num_vertices() const { return static_cast<int>(vertices.size()); }
  int num_quads() const { return static_cast<int>(quads.size()); }
};

}  // namespace skewframe
