// Quad meshes of curved surfaces (integer-grid map in the triangles' tangent bases,
// extraction ordered in the tangent planes): a torus and a parallelogram bent onto a
// cylinder are regular grids, the sphere's field with eight +1/4 singularities gives
// eight valence-3 vertices, the cube's surface has its corners as valence-3 vertices and
// its edges as quad edges. Every mesh is checked for validity (no quad flipped against
// the surface normal, scaled Jacobian > 0), its area (within 1% of the triangulated
// surface's) and its topology (V - E + F of the quad mesh is the surface's chi).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "skewframe/field/pipeline_2d.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/meshing/integer_grid_map.h"
#include "skewframe/meshing/quad_pipeline_2d.h"
#include "support/surface_meshes.h"
#include "support/tet_domains.h"

using namespace skewframe;
using namespace skewframe::test;

namespace {

struct SurfaceQuadRun {
  FieldResult2D field;
  QuadResult2D quad;
};

SurfaceQuadRun run(const RawMesh& raw, const FieldOptions2D& fo, double H = 0) {
  SurfaceQuadRun r{compute_field_2d(build_tri_mesh(raw), fo), {}};
  EXPECT_TRUE(r.field.mesh.is_surface());
  QuadOptions2D qo;
  qo.edge_length = H;
  qo.feature_edges = r.field.constraints.feature_edges;
  r.quad = quad_mesh_2d(r.field.mesh, r.field.topo, r.field.field, r.field.constraints.corner_vertices, qo);
  const auto& q = r.quad.quality;
  std::printf("quads %d vertices %d irregular interior %d boundary %d sj min %.3f mean %.3f flipped %d non-quad %d "
              "singular %zu field singularities %zu area %.6f of %.6f H %.3f attempts %d\n",
              q.quads, q.vertices, q.irregular_interior, q.irregular_boundary, q.sj_min, q.sj_mean,
              r.quad.map.flipped_triangles, r.quad.extraction.non_quad_faces, r.quad.map.singular_vertices.size(),
              r.field.singularities.size(), q.area, r.field.mesh.total_area(), r.quad.edge_length, r.quad.attempts);
  return r;
}

// Valid, area within 1%, every vertex on the surface's side (normals unit), and the quad
// mesh's Euler characteristic is the surface's.
void expect_valid(const SurfaceQuadRun& r) {
  const auto& q = r.quad.quality;
  const QuadMesh2D& M = r.quad.extraction.mesh;
  ASSERT_TRUE(M.is_surface());
  EXPECT_GT(q.quads, 0);
  EXPECT_EQ(r.quad.extraction.non_quad_faces, 0);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_GT(q.sj_min, 0.0);
  EXPECT_TRUE(quad_mesh_is_valid(r.quad, 0.05));
  const double A = r.field.mesh.total_area();
  EXPECT_NEAR(q.area, A, 0.01 * A);
  EXPECT_EQ(q.corners_kept, q.corners);
  std::set<std::pair<int, int>> edges;
  for (const auto& f : M.quads)
    for (int i = 0; i < 4; ++i) edges.insert({std::min(f[i], f[(i + 1) % 4]), std::max(f[i], f[(i + 1) % 4])});
  EXPECT_EQ(q.vertices - static_cast<int>(edges.size()) + q.quads, r.field.topo.euler_characteristic());
}

}  // namespace

TEST(QuadSurface, TorusIsARegularGrid) {
  // Quads well below the tube's radius: their chords keep the area within 1%.
  const SurfaceQuadRun r = run(torus(2.0, 0.7, 96, 32), {}, 0.2);
  ASSERT_TRUE(r.field.singularities.empty());
  expect_valid(r);
  EXPECT_EQ(r.quad.quality.irregular_interior, 0);
  EXPECT_EQ(r.quad.quality.boundary_vertices, 0);
  EXPECT_TRUE(r.quad.map.singular_vertices.empty());
}

TEST(QuadSurface, BentParallelogramIsASkewedRegularGrid) {
  const SurfaceQuadRun r = run(bent_parallelogram(32, 24, 1.0), {});
  ASSERT_TRUE(r.field.singularities.empty());
  expect_valid(r);
  EXPECT_EQ(r.quad.quality.irregular_interior, 0);
  EXPECT_EQ(r.quad.quality.irregular_boundary, 0);
  EXPECT_LT(r.quad.quality.boundary_distance, 1e-9);
  // The 60 deg field: every quad a 60 deg parallelogram (scaled Jacobian sin 60 deg),
  // up to the bending of the quads across the prism's faces.
  EXPECT_NEAR(r.quad.quality.sj_mean, std::sin(kPi / 3), 0.01);
  EXPECT_GT(r.quad.quality.sj_min, std::sin(kPi / 3) - 0.02);
}

TEST(QuadSurface, SphereHasEightValenceThreeVertices) {
  FieldOptions2D fo;
  fo.lambda = 10;
  const SurfaceQuadRun r = run(cube_sphere(20), fo, 0.15);
  ASSERT_EQ(r.field.singularities.size(), 8u);
  expect_valid(r);
  EXPECT_EQ(r.quad.quality.irregular_interior, 8);
  EXPECT_EQ(r.quad.quality.interior_irregular.count(3) ? r.quad.quality.interior_irregular.at(3) : 0, 8);
  EXPECT_EQ(r.quad.map.singular_vertices.size(), 8u);
}

TEST(QuadSurface, CubeSurfaceFollowsItsEdgesWithValenceThreeCorners) {
  const SurfaceQuadRun r = run(cube_surface(8), {});
  expect_valid(r);
  EXPECT_EQ(r.quad.quality.corners, 8);
  EXPECT_EQ(r.quad.quality.irregular_interior, 8);
  EXPECT_EQ(r.quad.quality.interior_irregular.count(3) ? r.quad.quality.interior_irregular.at(3) : 0, 8);
  // Quads do not cross the cube's edges: every quad is flat (scaled Jacobian 1 for a
  // square, within rounding) and lies in one face.
  EXPECT_NEAR(r.quad.quality.sj_min, 1.0, 1e-6);
}

// The transition prism of the HexMe set (a wedge whose apex angle turns from 80 to 150
// deg along its length), its surface meshed by gmsh with the CAD curves as feature
// curves. Each side of a feature edge holds constant the coordinate that does not run
// along it, so the two sides' coordinates must correspond by the transition across the
// edge: the same coordinate for an even quarter turn, the other one for an odd one.
// Matched by comparing whole frames, 4 edges where the sharply folded faces' frames skew
// differently got an odd turn between equal coordinates: both coordinates were held on
// them, the triangles along them collapsed and every map folded 150 to 180 triangles
// (5 at H 0.48 with the edges matched by the curve, integer_grid_map.cpp).
TEST(QuadSurface, FeatureEdgesHoldOneCoordinateConsistentlyAcrossTheTransition) {
  const std::string geo = test::transition_prism_geo();
  const FieldResult2D F = compute_field_2d(build_tri_mesh(mesh_geo_source(geo, ReadOptions{0.16, 2, 0}, "prism.geo")), {});
  ASSERT_TRUE(F.mesh.is_surface());
  ASSERT_GT(F.constraints.feature_edges.size(), 100u);
  GridMapOptions2D go;
  go.edge_length = 0.48;
  go.corner_vertices = F.constraints.corner_vertices;
  go.feature_edges = F.constraints.feature_edges;
  const GridMap2D G = integer_grid_map_2d(F.mesh, F.topo, F.field, go);
  int checked = 0;
  for (int e : F.constraints.feature_edges) {
    if (F.topo.is_boundary_edge(e)) continue;
    const int a = F.topo.edges[e][0], b = F.topo.edges[e][1];
    int c[2];
    bool follows = true;
    for (int side = 0; side < 2; ++side) {
      const int t = F.topo.edge_tris[e][side];
      Eigen::Matrix2d Fr;
      Fr.col(0) = G.frame[t][0];
      Fr.col(1) = G.frame[t][1];
      const Vec2 j = Fr.inverse() * F.mesh.tangent(t, a, b);  // the edge in frame coordinates
      c[side] = std::abs(j[0]) < std::abs(j[1]) ? 0 : 1;       // the coordinate constant along it
      follows = follows && std::min(std::abs(j[0]), std::abs(j[1])) <= 0.2 * std::max(std::abs(j[0]), std::abs(j[1]));
    }
    if (!follows) continue;
    ++checked;
    EXPECT_EQ(G.edge_rotation[e] % 2 == 1, c[0] != c[1]) << "feature edge " << e << " rotation " << G.edge_rotation[e];
  }
  EXPECT_GT(checked, 100);
  std::printf("flipped %d stiffened %d of %d triangles\n", G.flipped_triangles, G.stiffened_folds, F.mesh.num_facets());
  EXPECT_LT(G.flipped_triangles, 40);
}

// A sphere as gmsh meshes a CAD sphere (seam and poles in its triangulation), at the
// default lambda: the eight +1/4 cones fall between mesh vertices, and the quads around
// a cone came out of the extraction as darts (its vertex pulled inside the triangle of
// its neighbours, scaled Jacobian down to -0.8) at every size. Smoothing on the surface
// (smooth_quads_surface) makes them convex. Swept over sizes from 0.1 to 0.3 R, and
// rotated and scaled.
TEST(QuadSurface, CadSphereQuadsAroundItsConesAreConvexAtEverySize) {
  for (const auto& [angle_deg, scale] : {std::pair{0.0, 1.0}, std::pair{29.0, 5.0}}) {
    char geo[300];
    std::snprintf(geo, sizeof geo, R"(SetFactory("OpenCASCADE");
Sphere(1) = {0, 0, 0, %g};
Rotate {{1, 2, 3}, {0, 0, 0}, %g} { Volume{1}; }
)", scale, deg2rad(angle_deg));
    const RawMesh raw = mesh_geo_source(geo, ReadOptions{0.05 * scale, 2, 0}, "sphere.geo");
    const FieldResult2D f = compute_field_2d(build_tri_mesh(raw), {});
    ASSERT_EQ(f.singularities.size(), 8u);
    for (double h : {0.1, 0.15, 0.3}) {
      QuadOptions2D qo;
      qo.edge_length = h * scale;
      const QuadResult2D q = quad_mesh_2d(f.mesh, f.topo, f.field, f.constraints.corner_vertices, qo);
      const std::string where = "H " + std::to_string(h) + " R, rotated " + std::to_string(angle_deg);
      EXPECT_TRUE(quad_mesh_is_valid(q, qo.min_scaled_jacobian)) << where << ": " << quad_mesh_failure(q, f.topo);
      EXPECT_GT(q.quality.sj_min, 0.2) << where;
      EXPECT_EQ(q.quality.irregular_interior, 8) << where;
      EXPECT_EQ(q.quality.interior_irregular.count(3) ? q.quality.interior_irregular.at(3) : 0, 8) << where;
      // Flat quads cut the sphere's chords: within 1% of its area up to 0.15 R.
      const double A = f.mesh.total_area();
      if (h <= 0.15) EXPECT_NEAR(q.quality.area, A, 0.01 * A) << where;
    }
  }
}
