// Boundary, corner and user constraints of 2D fields (MATH.md sec. 5).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "skewframe/core/errors.h"
#include "skewframe/field/constraints_2d.h"
#include "support/grid_mesh.h"

using namespace skewframe;

namespace {

double line_gap_deg(const Vec2& a, const Vec2& b) {
  return rad2deg(std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))));
}

std::string write_file(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("skewframe_cons_" + name);
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(Constraints2D, SquareHasFourCornersAndBoundaryTangents) {
  const TriMesh2D m = test::grid_mesh(6, 6);
  const TriTopology T = build_tri_topology(m);
  const Constraints2D C = boundary_constraints_2d(m, T, {});
  EXPECT_EQ(C.corner_vertices.size(), 4u);
  for (int e : T.boundary_edges) {
    const int t = T.edge_tris[e][0];
    const auto& c = C.facets[t];
    ASSERT_GE(c.count, 1);
    const Vec2 edge = m.vertices[T.edges[e][1]] - m.vertices[T.edges[e][0]];
    double best = 90;
    for (int k = 0; k < c.count; ++k) best = std::min(best, line_gap_deg(c.dir[k], edge));
    EXPECT_LT(best, 1e-9);
  }
  for (int v : C.corner_vertices) {
    for (int t : T.vertex_tris[v]) {
      EXPECT_EQ(C.facets[t].count, 2);
      EXPECT_EQ(C.facets[t].source, ConstraintSource::Corner);
      EXPECT_NEAR(line_gap_deg(C.facets[t].dir[0], C.facets[t].dir[1]), 90.0, 1e-9);
    }
  }
  // Interior triangles are free.
  for (int t = 0; t < m.num_facets(); ++t) {
    bool touches = false;
    for (int k = 0; k < 3; ++k) touches |= T.boundary_vertex[m.triangles[t][k]] != 0;
    if (!touches) EXPECT_EQ(C.facets[t].count, 0);
  }
}

TEST(Constraints2D, RhombusCornersTurningExactlyTheFeatureAngleAreCorners) {
  // 30 deg rhombus: the 150 deg corners turn by exactly 30 deg, the 30 deg ones by 150.
  const TriMesh2D m = test::grid_mesh(8, 8, Vec2(1, 0), Vec2(std::cos(kPi / 6), std::sin(kPi / 6)));
  const TriTopology T = build_tri_topology(m);
  const Constraints2D C = boundary_constraints_2d(m, T, {});
  EXPECT_EQ(C.corner_vertices.size(), 4u);
  for (int v : C.corner_vertices) {
    for (int t : T.vertex_tris[v]) EXPECT_NEAR(line_gap_deg(C.facets[t].dir[0], C.facets[t].dir[1]), 30.0, 1e-9);
  }
}

TEST(Constraints2D, UniformlyTurningPolylineIsNotAChainOfCorners) {
  // A circle with 12 segments turns by exactly 30 deg at every vertex: no corner.
  {
    const TriMesh2D m = test::polygon_fan(12);
    const TriTopology T = build_tri_topology(m);
    EXPECT_TRUE(detect_corners_2d(m, T, {}).empty());
  }
  // A coarser polygon with larger turning (hexagon: 60 deg) and a triangle are corners.
  for (int n : {6, 3}) {
    const TriMesh2D m = test::polygon_fan(n);
    const TriTopology T = build_tri_topology(m);
    EXPECT_EQ(detect_corners_2d(m, T, {}).size(), std::size_t(n));
  }
  // A lower feature angle does not make the 12-gon a chain of corners either...
  const TriMesh2D m = test::polygon_fan(12);
  const TriTopology T = build_tri_topology(m);
  ConstraintOptions2D low;
  low.feature_angle_deg = 20;
  EXPECT_TRUE(detect_corners_2d(m, T, low).empty());
  // Inside a uniform run only a turning of max(2 x feature angle, 60 deg) counts, so a
  // lower feature angle keeps the 12-gon smooth, and a higher one makes the hexagon smooth.
  ConstraintOptions2D lower;
  lower.feature_angle_deg = 15;
  EXPECT_TRUE(detect_corners_2d(m, T, lower).empty());
  const TriMesh2D hex = test::polygon_fan(6);
  const TriTopology HT = build_tri_topology(hex);
  ConstraintOptions2D high;
  high.feature_angle_deg = 35;
  EXPECT_TRUE(detect_corners_2d(hex, HT, high).empty());
}

TEST(Constraints2D, NearlyCollinearBoundaryEdgesInOneTriangleCountOnce) {
  // Triangle 0 has two boundary edges meeting at vertex 2 with a 10 deg turning, away
  // from the corners: one constraint along their mean tangent (5 deg).
  const double t = std::tan(deg2rad(10.0));
  RawMesh raw;
  raw.source = "kink";
  raw.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, t, 0), Vec3(4, 2 * t, 0),
                Vec3(4, 2, 0), Vec3(0, 2, 0), Vec3(2, 1, 0)};
  raw.triangles = {{1, 2, 3}, {0, 1, 7}, {1, 3, 7}, {3, 4, 7}, {4, 5, 7}, {5, 6, 7}, {6, 0, 7}};
  const TriMesh2D m = planar_tri_mesh(raw);
  const TriTopology T = build_tri_topology(m);
  const Constraints2D C = boundary_constraints_2d(m, T, {});
  EXPECT_EQ(C.corner_vertices.size(), 4u);  // raw vertices 0, 4, 5, 6
  ASSERT_EQ(C.facets[0].count, 1);
  EXPECT_EQ(C.facets[0].source, ConstraintSource::Boundary);
  EXPECT_NEAR(line_gap_deg(C.facets[0].dir[0], Vec2(std::cos(deg2rad(5.0)), std::sin(deg2rad(5.0)))), 0, 1e-9);
}

TEST(Constraints2D, UserConstraintsWinAndBadFilesAreInputErrors) {
  const TriMesh2D m = test::grid_mesh(4, 4);
  const TriTopology T = build_tri_topology(m);
  Constraints2D C = boundary_constraints_2d(m, T, {});
  const std::string good = write_file("good.txt", "# facet angle [angle]\n\n5 30\n0 10 75  # a corner triangle\n");
  apply_user_constraints_2d(good, m, C);
  EXPECT_EQ(C.facets[5].count, 1);
  EXPECT_EQ(C.facets[5].source, ConstraintSource::User);
  EXPECT_NEAR(line_gap_deg(C.facets[5].dir[0], Vec2(std::cos(deg2rad(30.0)), std::sin(deg2rad(30.0)))), 0, 1e-9);
  EXPECT_EQ(C.facets[0].count, 2);
  EXPECT_NEAR(line_gap_deg(C.facets[0].dir[0], C.facets[0].dir[1]), 65.0, 1e-9);

  struct Bad { const char* text; const char* message; };
  for (const Bad& b : {Bad{"5\n", "line 1"}, Bad{"5 10 20 30\n", "line 1"}, Bad{"x 10\n", "not an integer"},
                       Bad{"1 abc\n", "not a number"}, Bad{"999 10\n", "out of range"}, Bad{"-1 10\n", "out of range"},
                       Bad{"3 10\n3 20\n", "twice"}, Bad{"3 10 190.5\n", "parallel"}, Bad{"3 nan\n", "not finite"},
                       Bad{"\n\n2 inf\n", "line 3"}}) {
    const std::string p = write_file("bad.txt", b.text);
    Constraints2D D = boundary_constraints_2d(m, T, {});
    try {
      apply_user_constraints_2d(p, m, D);
      ADD_FAILURE() << "no error for: " << b.text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(b.message), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(apply_user_constraints_2d("/nonexistent/constraints.txt", m, C), InputError);
}

// A triangle at two corners keeps the tangents of both when they lie on two lines (a
// rectangle's triangles: every corner is {x, y}) and counts the ones that cannot be held
// (a frame has two directions), never dropping them silently.
TEST(Constraints2D, TrianglesAtTwoCornersKeepBothOrCountTheDropped) {
  RawMesh square;
  square.points = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  const TriMesh2D sm = planar_tri_mesh(square);
  const TriTopology st = build_tri_topology(sm);
  const Constraints2D sc = boundary_constraints_2d(sm, st, ConstraintOptions2D{});
  EXPECT_EQ(sc.corner_vertices.size(), 4u);
  EXPECT_EQ(sc.dropped.count(), 0);
  for (const auto& f : sc.facets) {
    ASSERT_EQ(f.count, 2);
    EXPECT_NEAR(line_gap_deg(f.dir[0], f.dir[1]), 90.0, 1e-9);
  }
  // One equilateral triangle: three corners, three tangent lines, two fit.
  RawMesh tri;
  tri.points = {{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}};
  tri.triangles = {{0, 1, 2}};
  const TriMesh2D tm = planar_tri_mesh(tri);
  const TriTopology tt = build_tri_topology(tm);
  const Constraints2D tc = boundary_constraints_2d(tm, tt, ConstraintOptions2D{});
  EXPECT_EQ(tc.facets[0].count, 2);
  EXPECT_GT(tc.dropped.count(), 0);
  EXPECT_EQ(tc.dropped.first_facet, 0);
}
