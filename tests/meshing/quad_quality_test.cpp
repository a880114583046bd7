// Quad quality measures on hand-made meshes: scaled Jacobian of rectangles, rhombi and
// inverted quads; valences, corners kept, boundary distance and area of a 2 x 2 grid.
#include <gtest/gtest.h>

#include <cmath>

#include "skewframe/meshing/quad_quality.h"
#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"

using namespace skewframe;

TEST(QuadQuality, ScaledJacobianOfRectanglesRhombiAndInvertedQuads) {
  EXPECT_NEAR(scaled_jacobian({0, 0}, {3, 0}, {3, 1}, {0, 1}), 1.0, 1e-15);
  const double a = deg2rad(30);
  const Vec2 e(std::cos(a), std::sin(a));
  EXPECT_NEAR(scaled_jacobian({0, 0}, {1, 0}, Vec2(1, 0) + e, e), 0.5, 1e-12);
  EXPECT_LT(scaled_jacobian({0, 0}, {0, 1}, {1, 1}, {1, 0}), 0.0);        // clockwise
  EXPECT_LT(scaled_jacobian({0, 0}, {2, 0}, {0.5, 0.5}, {0, 2}), 0.0);    // non-convex
  EXPECT_NEAR(scaled_jacobian({0, 0}, {1, 0}, {2, 0}, {0, 1}), 0.0, 1e-15);  // degenerate
}

TEST(QuadQuality, TwoByTwoGridOfTheUnitSquare) {
  // Domain: the unit square as two triangles.
  TriMesh2D dom;
  dom.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  dom.triangles = {{0, 1, 2}, {0, 2, 3}};
  const TriTopology topo = build_tri_topology(dom);
  QuadMesh2D Q;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) Q.vertices.push_back({0.5 * i, 0.5 * j});
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) Q.quads.push_back({3 * j + i, 3 * j + i + 1, 3 * j + i + 4, 3 * j + i + 3});
  FrameField2D field;
  field.resize(2);  // u along x (ub = (1, 0)), v along y (vb = (-1, 0))
  const QuadQuality2D q = measure_quads_2d(Q, dom, topo, {0, 1, 2, 3}, &field);
  EXPECT_EQ(q.quads, 4);
  EXPECT_EQ(q.vertices, 9);
  EXPECT_EQ(q.boundary_vertices, 8);
  EXPECT_EQ(q.irregular_interior, 0);
  EXPECT_EQ(q.irregular_boundary, 0);
  EXPECT_EQ(q.corners_kept, 4);
  EXPECT_NEAR(q.sj_min, 1.0, 1e-15);
  EXPECT_NEAR(q.area, 1.0, 1e-15);
  EXPECT_LT(q.boundary_distance, 1e-15);
  EXPECT_NEAR(q.angle_dev_max_deg, 0.0, 1e-9);
  EXPECT_EQ(q.sj_histogram.back(), 4);
  // Moving the centre off the grid makes it no less regular, but skews the quads.
  Q.vertices[4] = {0.6, 0.55};
  const QuadQuality2D m = measure_quads_2d(Q, dom, topo, {0, 1, 2, 3}, &field);
  EXPECT_LT(m.sj_min, 1.0);
  EXPECT_GT(m.angle_dev_max_deg, 1.0);
  EXPECT_NEAR(m.area, 1.0, 1e-15);
}
