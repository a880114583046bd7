// 2D fields on curved surfaces (MATH.md sec. 9) against ground truth: Poincare-Hopf with
// the angle defect (a sphere's eight +1/4 singularities, none on a torus or a cylinder),
// the constant skewed field of a developable bent parallelogram at E ~ 0, invariance of
// the energy under rigid motions and scaling, and a planar domain written as a surface
// (non-zero connection angles, zero holonomy) giving the planar result.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "skewframe/core/errors.h"
#include "skewframe/field/pipeline_2d.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/meshing/quad_pipeline_2d.h"
#include "support/surface_meshes.h"
#include "support/test_domains.h"

using namespace skewframe;
using namespace skewframe::test;

namespace {

int quarters(double x) { return static_cast<int>(std::lround(4 * x)); }

// index_sum + corner_terms = chi, in quarters, and the report's values agree.
void expect_poincare_hopf(const FieldResult2D& R) {
  EXPECT_EQ(quarters(R.index_sum()) + quarters(R.corner_terms), 4 * R.topo.euler_characteristic())
      << "index sum " << R.index_sum() << ", corner terms " << R.corner_terms << ", chi "
      << R.topo.euler_characteristic();
}

Eigen::Matrix3d some_rotation() {
  return (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(-1.1, Vec3::UnitX())).toRotationMatrix();
}

}  // namespace

TEST(SurfaceMesh, NonPlanarInputIsASurfaceWithConsistentOutwardNormals) {
  const TriMesh2D m = build_tri_mesh(cube_sphere(4));
  ASSERT_TRUE(m.is_surface());
  double volume = 0;
  for (int t = 0; t < m.num_facets(); ++t) {
    const auto& f = m.triangles[t];
    volume += m.points[f[0]].dot(m.points[f[1]].cross(m.points[f[2]])) / 6;
    EXPECT_NEAR(m.basis[t].n.dot(m.centroid3d(t).normalized()), 1.0, 0.1);  // outward
    EXPECT_NEAR(m.basis[t].e1.dot(m.basis[t].n), 0.0, 1e-15);
    EXPECT_NEAR(m.basis[t].e2.norm(), 1.0, 1e-15);
  }
  EXPECT_GT(volume, 3.5);  // the inscribed polyhedron of the unit ball (4.19)
  // A flat mesh takes the planar path: no tangent bases.
  EXPECT_FALSE(build_tri_mesh(unit_square(0.25)).is_surface());
}

TEST(SurfaceMesh, ConnectionAnglesAddUpToTheAngleDefectAroundAVertex) {
  const TriMesh2D m = build_tri_mesh(cube_sphere(3));
  const TriTopology topo = build_tri_topology(m);
  // Around every vertex the connection angles along its ring (counter-clockwise) sum to
  // the angle defect, modulo 2 pi (the holonomy of the discrete Levi-Civita connection).
  for (int v = 0; v < m.num_vertices(); ++v) {
    const auto& ring = topo.vertex_tris[v];
    double S = 0, angles = 0;
    int t = ring[0];
    for (std::size_t s = 0; s < ring.size(); ++s) {
      const auto& f = m.triangles[t];
      const int k = f[0] == v ? 0 : f[1] == v ? 1 : 2;
      angles += m.corner_angle(t, k);
      const int e = topo.tri_edges[t][(k + 2) % 3];
      const int n = topo.edge_tris[e][0] == t ? topo.edge_tris[e][1] : topo.edge_tris[e][0];
      S += m.connection_angle(t, n, v, f[(k + 2) % 3]);
      t = n;
    }
    const double defect = 2 * kPi - angles;
    EXPECT_GT(defect, 0);
    const double r = std::remainder(S - defect, 2 * kPi);
    EXPECT_NEAR(r, 0.0, 1e-12) << "vertex " << v;
  }
}

// The tangent bases are transported along a spanning tree of the facets (TriMesh2D,
// finish_surface): at least #F - #components pairs turn by exactly 0, on a closed
// sphere, a torus (also with its triangles reversed) and two spheres at once; on the
// bent parallelogram, whose planar strips make it developable (no angle defect), every
// pair does, so it is solved without any transport. With bases along each facet's first
// edge almost no pair had angle 0. Every basis stays orthonormal with e1 in the facet's
// plane.
TEST(SurfaceMesh, TangentBasesAreTransportedAlongASpanningTree) {
  RawMesh two = cube_sphere(3);
  {
    const RawMesh other = transformed(cube_sphere(3), Eigen::Matrix3d::Identity(), 1.0, Vec3(5, 0, 0));
    const int off = static_cast<int>(two.points.size());
    two.points.insert(two.points.end(), other.points.begin(), other.points.end());
    for (Tri f : other.triangles) two.triangles.push_back({f[0] + off, f[1] + off, f[2] + off});
  }
  RawMesh shuffled = torus(2, 0.7, 24, 12);
  std::reverse(shuffled.triangles.begin(), shuffled.triangles.end());
  for (const auto& [raw, what] : {std::pair<RawMesh, std::string>{cube_sphere(4), "sphere"},
                                  {torus(2, 0.7, 24, 12), "torus"},
                                  {shuffled, "torus, triangles reversed"},
                                  {bent_parallelogram(12, 8, 2.0), "bent parallelogram"},
                                  {two, "two spheres"}}) {
    const bool developable = what == "bent parallelogram";
    const TriMesh2D m = build_tri_mesh(raw);
    const TriTopology topo = build_tri_topology(m);
    ASSERT_TRUE(m.is_surface()) << what;
    int zero = 0;
    for (int e : topo.pairs) {
      const int i = topo.edge_tris[e][0], j = topo.edge_tris[e][1];
      zero += m.connection_angle(i, j, topo.edges[e][0], topo.edges[e][1]) == 0.0;
    }
    EXPECT_GE(zero, m.num_facets() - topo.num_components) << what;
    if (developable) EXPECT_EQ(zero, static_cast<int>(topo.pairs.size())) << what;
    else EXPECT_LT(zero, static_cast<int>(topo.pairs.size())) << what << ": a curved surface turns somewhere";
    for (int t = 0; t < m.num_facets(); ++t) {
      const TangentBasis& B = m.basis[t];
      EXPECT_NEAR(B.e1.norm(), 1.0, 1e-12) << what;
      EXPECT_NEAR(B.e1.dot(B.n), 0.0, 1e-12) << what;
      EXPECT_NEAR(B.e2.dot(B.e1), 0.0, 1e-12) << what;
      EXPECT_NEAR(B.n.dot(B.e2.cross(B.e1)), -1.0, 1e-12) << what;  // e2 = n x e1
    }
  }
}

TEST(SurfaceMesh, NonManifoldAndNonOrientableInputIsRefusedNamingTheFile) {
  RawMesh fin;  // three triangles on one edge, not in one plane
  fin.source = "fin.obj";
  fin.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  fin.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}};
  try {
    (void)build_tri_mesh(fin);
    FAIL() << "accepted a non-manifold edge";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("fin.obj: non-manifold edge", 0), 0u) << e.what();
  }
  // Two cones touching at their apex: a non-manifold vertex.
  RawMesh cones;
  cones.source = "cones.off";
  cones.points = {{0, 0, 0}, {1, 0, 1}, {-1, 1, 1}, {-1, -1, 1}, {1, 0, -1}, {-1, 1, -1}, {-1, -1, -1}};
  cones.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {0, 5, 4}, {0, 6, 5}, {0, 4, 6}};
  try {
    const TriMesh2D m = build_tri_mesh(cones);
    (void)build_tri_topology(m);
    FAIL() << "accepted a non-manifold vertex";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cones.off: non-manifold vertex", 0), 0u) << e.what();
  }
  // A Moebius strip.
  RawMesh strip;
  strip.source = "moebius.obj";
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    for (int s : {-1, 1}) {
      const double w = 0.3 * s;
      strip.points.push_back({(1 + w * std::cos(a / 2)) * std::cos(a), (1 + w * std::cos(a / 2)) * std::sin(a), w * std::sin(a / 2)});
    }
  }
  for (int i = 0; i < n; ++i) {
    const int a0 = 2 * i, a1 = 2 * i + 1;
    const bool last = i == n - 1;
    const int b0 = last ? 1 : 2 * i + 2, b1 = last ? 0 : 2 * i + 3;  // the half twist
    strip.triangles.push_back({a0, b0, b1});
    strip.triangles.push_back({a0, b1, a1});
  }
  try {
    (void)build_tri_mesh(strip);
    FAIL() << "accepted a Moebius strip";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("moebius.obj: the surface is not orientable"), std::string::npos) << e.what();
  }
}

TEST(SurfaceField, SphereHasEightQuarterSingularities) {
  FieldOptions2D o;
  o.lambda = 10;
  const FieldResult2D R = compute_field_2d(build_tri_mesh(cube_sphere(10)), o);
  EXPECT_EQ(R.topo.euler_characteristic(), 2);
  int plus = 0;
  for (const auto& s : R.singularities) plus += s.index == 0.25;
  EXPECT_EQ(R.singularities.size(), 8u);
  EXPECT_EQ(plus, 8);
  EXPECT_EQ(R.index_sum(), 2.0);
  EXPECT_EQ(R.corner_terms, 0.0);
  EXPECT_TRUE(R.constraints.feature_edges.empty());
  EXPECT_EQ(R.stats.degenerate, 0);
  EXPECT_LT(R.mbo.final_energy, R.mbo.initial_energy);
}

TEST(SurfaceField, TorusAndOpenCylinderHaveNoSingularity) {
  {
    const FieldResult2D R = compute_field_2d(build_tri_mesh(torus(2.0, 0.7, 48, 16)), {});
    EXPECT_EQ(R.topo.euler_characteristic(), 0);
    EXPECT_TRUE(R.singularities.empty()) << R.singularities.size() << " singularities";
    expect_poincare_hopf(R);
  }
  {
    const FieldResult2D R = compute_field_2d(build_tri_mesh(open_cylinder(40, 10, 2.0)), {});
    EXPECT_EQ(R.topo.euler_characteristic(), 0);
    EXPECT_EQ(R.topo.boundary_loops.size(), 2u);
    EXPECT_TRUE(R.constraints.corner_vertices.empty());
    EXPECT_TRUE(R.singularities.empty()) << R.singularities.size() << " singularities";
    expect_poincare_hopf(R);
    // Boundary-aligned and smooth on a developable surface: the constant field of
    // rulings and circles, E ~ 0.
    EXPECT_LT(R.mbo.final_energy, 1e-8);
  }
}

// An unstructured torus (gmsh's OpenCASCADE torus, moved off the axes): the connection
// Laplacian's smallest eigenvector, normalized, keeps six +-1/4 pairs there (E about 2.5x
// the principal directions' field) and the optimizer cannot remove them; the
// curvature-aligned start has none. Swept over sizes and a thinner ring. A fat torus
// (R 1.2, r 1) is not asserted: there the energy's minimum has singularities (the
// principal field ends about twice as high as the field with pairs).
TEST(SurfaceField, GmshTorusHasNoSingularityAtEverySize) {
  for (const auto& [R, r, h] : {std::tuple{2.0, 0.7, 0.35}, std::tuple{2.0, 0.7, 0.25}, std::tuple{2.0, 0.7, 0.2},
                                std::tuple{3.0, 0.5, 0.2}}) {
    char geo[400];
    std::snprintf(geo, sizeof geo,
                  "SetFactory(\"OpenCASCADE\");\nTorus(1) = {0.3, -0.2, 0.1, %g, %g};\n"
                  "Rotate {{1, 2, 3}, {0, 0, 0}, 0.7} { Volume{1}; }\nMesh.MeshSizeMax = %g;\n",
                  R, r, h);
    const RawMesh raw = mesh_geo_source(geo, ReadOptions{0, 2, 0}, "torus.geo");
    const FieldResult2D F = compute_field_2d(build_tri_mesh(raw), {});
    SCOPED_TRACE(::testing::Message() << "R " << R << " r " << r << " h " << h << ", " << F.mesh.num_facets() << " triangles");
    EXPECT_EQ(F.topo.euler_characteristic(), 0);
    EXPECT_TRUE(F.singularities.empty()) << F.singularities.size() << " singularities";
    expect_poincare_hopf(F);
    // The same mesh scaled: the start and the result do not depend on the scale.
    const FieldResult2D S = compute_field_2d(build_tri_mesh(transformed(raw, some_rotation(), 40.0, Vec3(1, 2, 3))), {});
    EXPECT_TRUE(S.singularities.empty()) << S.singularities.size() << " singularities, scaled";
    EXPECT_NEAR(S.mbo.initial_energy, F.mbo.initial_energy, 1e-6 * F.mbo.initial_energy);
    EXPECT_NEAR(S.mbo.final_energy, F.mbo.final_energy, 1e-6 * F.mbo.final_energy);
  }
}

// A box fused onto a cylinder with one face tangent to it: on the box's end faces the
// cylinder's circle meets the tangent face's edge at a cusp. The two curves' lines
// there are a few degrees apart, so holding both made degenerate frames (2, down to
// 2.8 deg); the cusp sector holds their mean line and the other is counted as dropped.
TEST(SurfaceField, CuspBetweenTangentFeatureCurvesLeavesNoDegenerateFrame) {
  const char* geo =
      "SetFactory(\"OpenCASCADE\");\nCylinder(1) = {0, 0, 0, 2, 0, 0, 1};\nBox(2) = {0.5, 0, 0, 1, 1, 2};\n"
      "BooleanUnion{ Volume{1}; Delete; }{ Volume{2}; Delete; }\nMesh.MeshSizeMax = 0.12;\n";
  const FieldResult2D F = compute_field_2d(build_tri_mesh(mesh_geo_source(geo, ReadOptions{0, 2, 0}, "cusp.geo")), {});
  EXPECT_EQ(F.stats.degenerate, 0) << "smallest frame angle " << F.stats.min_angle_deg;
  EXPECT_GT(F.stats.min_angle_deg, 10.0);
  ASSERT_GT(F.constraints.dropped.count(), 0);
  EXPECT_EQ(F.constraints.dropped.by_reason.count("a cusp sector narrower than 8 deg"), 1u);
  expect_poincare_hopf(F);
}

// A 10 deg sector of a cylinder (the acute line of the HexMe set): each end face has a
// 10 deg corner, which measures a little under 10 deg on its mesh. It is no cusp: both
// of its lines are held and the frames there are 10 deg ones, at three mesh sizes and
// moved (rotated, scaled by 7.5). At its file's size (0.07) the quad map then follows
// them: held as a cusp (one mean line, the threshold at 10 deg), that surface map folded
// 116 triangles at every size tried and its constraints alone flattened the corner
// triangles. (Not at every mesh size: at 0.03 a cone beside the corner still flattens
// 6 triangles there, docs/quad-meshing.md.)
TEST(SurfaceField, TenDegreeCornerIsNoCuspAndKeepsBothLines) {
  const std::string geo = "SetFactory(\"OpenCASCADE\");\nCylinder(1) = {0, 0, 0, 1, 0, 0, 1, 10*Pi/180};\n";
  const std::string moved =
      geo + "Rotate {{1, 2, 3}, {0.3, -0.2, 0.5}, 0.7} { Volume{1}; }\nDilate {{0, 0, 0}, 7.5} { Volume{1}; }\n";
  for (const auto& [source, size] : {std::pair{geo, 0.03}, std::pair{geo, 0.14}, std::pair{moved, 0.525}}) {
    SCOPED_TRACE((source == geo ? "size " : "moved, size ") + std::to_string(size));
    const FieldResult2D F = compute_field_2d(build_tri_mesh(mesh_geo_source(source, ReadOptions{size, 2, 0}, "acute.geo")), {});
    EXPECT_EQ(F.constraints.dropped.by_reason.count("a cusp sector narrower than 8 deg"), 0u);
    EXPECT_NEAR(F.stats.min_angle_deg, 10.0, 0.5);
  }
  const FieldResult2D F = compute_field_2d(build_tri_mesh(mesh_geo_source(geo, ReadOptions{0.07, 2, 0}, "acute.geo")), {});
  EXPECT_EQ(F.constraints.dropped.by_reason.count("a cusp sector narrower than 8 deg"), 0u);
  EXPECT_NEAR(F.stats.min_angle_deg, 10.0, 0.5);
  expect_poincare_hopf(F);
  QuadOptions2D qo;
  qo.feature_edges = F.constraints.feature_edges;
  const QuadResult2D q = quad_mesh_2d(F.mesh, F.topo, F.field, F.constraints.corner_vertices, qo);
  EXPECT_EQ(q.map.flattened_triangles, 0);
  EXPECT_EQ(q.map.flipped_triangles, 0);
}

TEST(SurfaceField, BentParallelogramGetsTheConstantSkewedField) {
  const TriMesh2D mesh = build_tri_mesh(bent_parallelogram(16, 12, 1.0));
  ASSERT_TRUE(mesh.is_surface());
  FieldOptions2D o;
  o.init.kind = InitKind::Smooth;  // from the orthogonal cross field, far from the optimum
  const FieldResult2D R = compute_field_2d(mesh, o);
  EXPECT_EQ(R.constraints.corner_vertices.size(), 4u);
  EXPECT_TRUE(R.singularities.empty()) << R.singularities.size() << " singularities";
  expect_poincare_hopf(R);
  EXPECT_GT(R.mbo.initial_energy, 1.0);
  EXPECT_LT(R.mbo.final_energy, 1e-6 * R.mbo.initial_energy) << R.mbo.initial_energy << " -> " << R.mbo.final_energy;
  EXPECT_NEAR(R.stats.min_angle_deg, 60.0, 0.5);
  EXPECT_NEAR(R.stats.max_angle_deg, 60.0, 0.5);
  // The default PolyVector start is the constant field already.
  const FieldResult2D P = compute_field_2d(mesh, {});
  EXPECT_LT(P.mbo.initial_energy, 1e-12);
  EXPECT_LT(P.mbo.final_energy, 1e-12);
}

TEST(SurfaceField, PoincareHopfOnSeveralSurfaces) {
  // The cube's surface: 12 feature edges, 8 corners whose indices (+1/4 each, from the
  // angle defect) are its corner terms; no other singularity.
  const FieldResult2D C = compute_field_2d(build_tri_mesh(cube_surface(5)), {});
  EXPECT_EQ(C.constraints.corner_vertices.size(), 8u);
  EXPECT_EQ(C.constraints.feature_edges.size(), 12u * 5u);
  EXPECT_EQ(C.corner_terms, 2.0);
  EXPECT_TRUE(C.singularities.empty()) << C.singularities.size();
  EXPECT_LT(C.mbo.final_energy, 1e-8);
  expect_poincare_hopf(C);
  // Two components (a torus and a sphere): chi = 2.
  RawMesh two = torus(2.0, 0.7, 36, 12);
  const RawMesh ball = transformed(cube_sphere(6), Eigen::Matrix3d::Identity(), 1.0, Vec3(0, 0, 5));
  const int off = static_cast<int>(two.points.size());
  two.points.insert(two.points.end(), ball.points.begin(), ball.points.end());
  for (Tri t : ball.triangles) two.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  FieldOptions2D o;
  o.lambda = 10;
  const FieldResult2D T = compute_field_2d(build_tri_mesh(two), o);
  EXPECT_EQ(T.topo.num_components, 2);
  EXPECT_EQ(T.topo.euler_characteristic(), 2);
  expect_poincare_hopf(T);
  // A hemisphere-like open cap: the cube sphere cut at z > -0.2.
  RawMesh cap = cube_sphere(8), kept = cap;
  kept.triangles.clear();
  for (const Tri& t : cap.triangles) {
    double z = 0;
    for (int v : t) z += cap.points[v].z() / 3;
    if (z > -0.2) kept.triangles.push_back(t);
  }
  const FieldResult2D H = compute_field_2d(build_tri_mesh(kept), {});
  EXPECT_EQ(H.topo.euler_characteristic(), 1);
  expect_poincare_hopf(H);
}

TEST(SurfaceField, EnergyIsInvariantUnderRigidMotionsAndScaling) {
  const RawMesh base = torus(2.0, 0.7, 30, 10);
  const FieldResult2D A = compute_field_2d(build_tri_mesh(base), {});
  for (double scale : {1e-3, 1.0, 250.0}) {
    const TriMesh2D moved = build_tri_mesh(transformed(base, some_rotation(), scale, Vec3(3, -7, 11)));
    const TriTopology topo = build_tri_topology(moved);
    // The same field (per-facet angles in the tangent bases, which move with the mesh).
    const SmoothnessEnergy2D E(facet_pairs_2d(moved, topo, PairWeighting::Uniform), moved.num_facets(), 1.5, {});
    const double e = E.evaluate(pack_field_2d(A.field), nullptr);
    EXPECT_NEAR(e, A.mbo.final_energy, 1e-10 * (1 + A.mbo.final_energy)) << "scale " << scale;
    // And the whole computation.
    const FieldResult2D B = compute_field_2d(moved, {});
    EXPECT_NEAR(B.mbo.final_energy, A.mbo.final_energy, 1e-6 * (1 + A.mbo.final_energy)) << "scale " << scale;
    EXPECT_EQ(B.singularities.size(), A.singularities.size());
  }
}

TEST(SurfaceField, PlanarDomainAsASurfaceGivesThePlanarResult) {
  // The disk in surface form: every facet has its own basis, so the connection angles
  // are not zero, but the domain is flat and the field is the same.
  const TriMesh2D planar = build_tri_mesh(disk(1.0, 0.12));
  ASSERT_FALSE(planar.is_surface());
  const TriMesh2D surface = as_surface(planar);
  const TriTopology topo = build_tri_topology(surface);
  int turned = 0;
  for (const FacetPair& p : facet_pairs_2d(surface, topo, PairWeighting::Uniform)) turned += p.angle != 0;
  EXPECT_GT(turned, 100);
  const FieldResult2D P = compute_field_2d(planar, {});
  const FieldResult2D S = compute_field_2d(surface, {});
  EXPECT_NEAR(S.mbo.initial_energy, P.mbo.initial_energy, 1e-9 * P.mbo.initial_energy);
  // The optimizer's path differs by round-off (and the PolyVector start by its 1e-12
  // shift): the minima it stops at agree to 1e-6.
  EXPECT_NEAR(S.mbo.final_energy, P.mbo.final_energy, 1e-6 * P.mbo.final_energy);
  EXPECT_EQ(S.singularities.size(), P.singularities.size());
  EXPECT_EQ(S.index_sum(), P.index_sum());
  EXPECT_EQ(S.constraints.corner_vertices.size(), P.constraints.corner_vertices.size());
  expect_poincare_hopf(S);
}

TEST(SurfaceField, SkewedCornersGiveTheSameStartAsASurface) {
  // The demo plate (corners of 90, 135 and 36.9 deg) and a 60 deg parallelogram in
  // surface form. The smooth cross field holds a corner's first line, so the surface's
  // fan sectors must list a corner's two lines in the planar boundary loop's order
  // (incoming edge first): then both give the same cross field, and the same start,
  // smooth or PolyVector (whose fallback facets take it), to round-off, as the disk
  // above (which has no corner); also for the plate turned in space and scaled by 3. The
  // plate fails on the former order.
  const RawMesh plate = cad_plate(0.25);
  for (const RawMesh& raw : {plate, parallelogram(60.0, 0.1), transformed(plate, some_rotation(), 3.0, Vec3(1, -2, 0.5))}) {
    const TriMesh2D planar = build_tri_mesh(raw);
    ASSERT_FALSE(planar.is_surface());
    const TriMesh2D surface = as_surface(planar);
    for (InitKind kind : {InitKind::Smooth, InitKind::PolyVector}) {
      FieldOptions2D o;
      o.init.kind = kind;
      o.mbo.max_iterations = 0;
      const FieldResult2D P = compute_field_2d(planar, o), S = compute_field_2d(surface, o);
      EXPECT_GT(P.constraints.corner_vertices.size(), 3u);
      EXPECT_EQ(S.constraints.corner_vertices.size(), P.constraints.corner_vertices.size());
      EXPECT_NEAR(S.mbo.initial_energy, P.mbo.initial_energy, 1e-9 * P.mbo.initial_energy + 1e-12)
          << raw.triangles.size() << " triangles, init " << (kind == InitKind::Smooth ? "smooth" : "polyvector");
    }
  }
}

TEST(SurfaceField, TiltedPlanarMeshIsPlanarWithTheSameEnergy) {
  const RawMesh flat = parallelogram(60.0, 0.1);
  const RawMesh tilted = transformed(flat, some_rotation(), 1.0, Vec3(1, 2, 3));
  const TriMesh2D a = build_tri_mesh(flat), b = build_tri_mesh(tilted);
  EXPECT_FALSE(b.is_surface());  // the planar path: no transport
  FieldOptions2D o;
  o.init.kind = InitKind::Smooth;
  const FieldResult2D A = compute_field_2d(a, o), B = compute_field_2d(b, o);
  EXPECT_NEAR(B.mbo.initial_energy, A.mbo.initial_energy, 1e-9 * A.mbo.initial_energy);
  EXPECT_NEAR(B.mbo.final_energy, A.mbo.final_energy, 1e-6 * A.mbo.initial_energy);
  EXPECT_EQ(B.singularities.size(), A.singularities.size());
}
