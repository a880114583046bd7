// A structured triangle mesh of a parallelogram, built without gmsh: for unit tests
// that need a small mesh quickly. Vertices (i/nx) e1 + (j/ny) e2, each cell split into
// two triangles along alternating diagonals.
#pragma once
#include "skewframe/mesh/tri_mesh.h"

namespace skewframe::test {

TriMesh2D grid_mesh(int nx, int ny, Vec2 e1 = Vec2(1, 0), Vec2 e2 = Vec2(0, 1));

// A regular n-gon inscribed in the unit circle, as a fan of n triangles around a centre
// vertex 0; triangle k spans polygon vertices k and k+1 (counter-clockwise). `shift`
// rotates the order in which the triangles are listed.
TriMesh2D polygon_fan(int n, int shift = 0);

}  // namespace skewframe::test
