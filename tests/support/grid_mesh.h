// A structured triangle mesh of a parallelogram, built without gmsh: for unit tests
// that need a small mesh quickly. Vertices (i/nx) e1 + (j/ny) e2, each cell split into
// two triangles along alternating diagonals.
#pragma once
#include "skewframe/mesh/tri_mesh.h"

namespace skewframe::test {

TriMesh2D grid_mesh(int nx, int ny, Vec2 e1 = Vec2(1, 0), Vec2 e2 = Vec2(0, 1));

}  // namespace skewframe::test
