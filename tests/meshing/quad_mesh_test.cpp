// Quad meshes from non-orthogonal 2D frame fields (integer-grid map + iso-line
// extraction): regular grids on square / parallelogram / rhombus / L-shape, one valence-3
// vertex in an equilateral triangle, a valid boundary-conforming mesh of the CAD plate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "skewframe/field/pipeline_2d.h"
#include "skewframe/io/quad_outputs_2d.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/meshing/quad_pipeline_2d.h"
#include "support/test_domains.h"

using namespace skewframe;

namespace {

struct QuadRun {
  FieldResult2D field;
  QuadResult2D quad;
};

QuadRun run(const RawMesh& raw, double H, MboSolver solver = MboSolver::GaussNewton) {
  FieldOptions2D fo;
  fo.mbo.solver = solver;
  // The former MBO solvers as they were measured: from the cross-field start.
  if (solver != MboSolver::Manifold) fo.init.kind = InitKind::Smooth;
  QuadRun r{compute_field_2d(planar_tri_mesh(raw), fo), {}};
  QuadOptions2D qo;
  qo.edge_length = H;
  r.quad = quad_mesh_2d(r.field.mesh, r.field.topo, r.field.field, r.field.constraints.corner_vertices, qo);
  const auto& q = r.quad.quality;
  std::printf("quads %d vertices %d irregular interior %d boundary %d sj min %.3f mean %.3f flipped %d non-quad %d dangling %d sing %zu area %.6f H %.3f mean edge %.3f\n",
              q.quads, q.vertices, q.irregular_interior, q.irregular_boundary, q.sj_min, q.sj_mean,
              r.quad.map.flipped_triangles, r.quad.extraction.non_quad_faces, r.quad.extraction.dangling_ends,
              r.quad.map.singular_vertices.size(), q.area, r.quad.edge_length, r.quad.mean_edge_length);
  for (const Vec2& p : r.quad.extraction.bad_faces) std::printf("non-quad face at %.3f %.3f\n", p.x(), p.y());
  return r;
}

void expect_valid(const QuadRun& r, double domain_area, double area_tol) {
  const auto& q = r.quad.quality;
  EXPECT_GT(q.quads, 0);
  EXPECT_EQ(r.quad.extraction.non_quad_faces, 0);
  EXPECT_GT(q.sj_min, 0.0);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_NEAR(q.area, domain_area, area_tol);
  EXPECT_EQ(q.corners_kept, q.corners);
  EXPECT_LT(q.boundary_distance, 1e-9 * std::sqrt(domain_area));
}

}  // namespace

TEST(QuadMesh, SquareIsARegularGrid) {
  QuadRun r = run(test::unit_square(0.05), 0.1);
  expect_valid(r, 1.0, 1e-9);
  EXPECT_EQ(r.quad.quality.irregular_interior, 0);
  EXPECT_EQ(r.quad.quality.irregular_boundary, 0);
  EXPECT_EQ(r.quad.quality.quads, 100);
  EXPECT_NEAR(r.quad.quality.sj_min, 1.0, 1e-6);
}

// Angle (deg, in [0, 180]) at corner i of quad q.
double corner_angle(const QuadMesh2D& m, const Quad& q, int i) {
  const Vec2 a = m.vertices[q[(i + 1) % 4]] - m.vertices[q[i]], b = m.vertices[q[(i + 3) % 4]] - m.vertices[q[i]];
  return rad2deg(std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0)));
}

// Every quad corner is within tol of `acute` or 180 - acute.
void expect_sheared(const QuadMesh2D& m, double acute, double tol) {
  double worst = 0;
  for (const auto& q : m.quads)
    for (int i = 0; i < 4; ++i) {
      const double a = corner_angle(m, q, i);
      worst = std::max(worst, std::min(std::abs(a - acute), std::abs(a - (180 - acute))));
    }
  EXPECT_LT(worst, tol);
}

TEST(QuadMesh, ParallelogramSixtyDegreesIsAShearedGrid) {
  QuadRun r = run(test::parallelogram(60, 0.05), 0.1);
  expect_valid(r, std::sin(deg2rad(60)), 1e-9);
  EXPECT_EQ(r.quad.quality.irregular_interior, 0);
  EXPECT_EQ(r.quad.quality.irregular_boundary, 0);
  expect_sheared(r.quad.extraction.mesh, 60, 1.0);
}

TEST(QuadMesh, RhombusThirtyDegreesKeepsItsCornerAngles) {
  QuadRun r = run(test::rhombus(30, 0.07), 0.1);
  expect_valid(r, std::sin(deg2rad(30)), 1e-9);
  EXPECT_EQ(r.quad.quality.irregular_interior, 0);
  EXPECT_EQ(r.quad.quality.irregular_boundary, 0);
  expect_sheared(r.quad.extraction.mesh, 30, 1.0);
  EXPECT_NEAR(r.quad.quality.sj_min, 0.5, 0.02);
}

TEST(QuadMesh, LShapeHasNoIrregularVertex) {
  QuadRun r = run(test::l_shape(0.04), 0.1);
  expect_valid(r, 0.75, 1e-9);
  EXPECT_EQ(r.quad.quality.irregular_interior, 0);
  EXPECT_EQ(r.quad.quality.irregular_boundary, 0);
}

TEST(QuadMesh, RotatedAndScaledLShapeGivesTheSameGrid) {
  RawMesh raw = test::l_shape(0.04);
  const double c = std::cos(deg2rad(37)), s = std::sin(deg2rad(37)), k = 1e3;
  for (Vec3& p : raw.points) p = Vec3(k * (c * p.x() - s * p.y()) + 5e3, k * (s * p.x() + c * p.y()) - 2e3, 0);
  QuadRun r = run(raw, 0.1 * k);
  expect_valid(r, 0.75 * k * k, 1e-9 * k * k);
  EXPECT_EQ(r.quad.quality.quads, 75);
  EXPECT_EQ(r.quad.quality.irregular_interior, 0);
  EXPECT_EQ(r.quad.quality.irregular_boundary, 0);
  EXPECT_NEAR(r.quad.quality.sj_min, 1.0, 1e-6);
}

TEST(QuadMesh, EquilateralTriangleHasOneValenceThreeVertex) {
  QuadRun r = run(test::equilateral_triangle(0.03), 0.12);
  expect_valid(r, std::sqrt(3.0) / 4, 1e-9);
  EXPECT_EQ(r.quad.quality.irregular_interior, 1);
  ASSERT_EQ(r.quad.quality.interior_irregular.count(3), 1u);
  EXPECT_EQ(r.quad.quality.interior_irregular.at(3), 1);
}

// Distance from p to the boundary of the triangulated domain.
double boundary_distance(const FieldResult2D& f, const Vec2& p) {
  double d = 1e300;
  for (int e : f.topo.boundary_edges) {
    const Vec2 a = f.mesh.vertices[f.topo.edges[e][0]], b = f.mesh.vertices[f.topo.edges[e][1]];
    const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    d = std::min(d, (a + s * (b - a) - p).norm());
  }
  return d;
}

// The CAD plate with both diffusion solvers. With Gauss-Newton four of the six -1/4
// singularities lie about half a quad (0.14-0.20 at H = 0.4) from the hole or the
// chamfer, are rounded onto the boundary's iso-line and end as boundary vertices of
// valence 4; with L-BFGS the same three at the hole are rounded inside and none is.
void check_plate(MboSolver solver) {
  const double H = 0.4;
  const RawMesh raw = test::cad_plate(0.2);
  QuadRun r = run(raw, H, solver);
  const auto& q = r.quad.quality;
  EXPECT_EQ(r.quad.extraction.non_quad_faces, 0);
  EXPECT_GT(q.sj_min, 0.0);
  EXPECT_EQ(q.corners_kept, q.corners);
  EXPECT_LT(q.boundary_distance, 1e-9);
  EXPECT_EQ(q.inverted, 0);
  // The quads tile the domain: their boundary vertices lie on the triangulated boundary,
  // so the area differs from the exact one only by the chords across the round hole.
  EXPECT_NEAR(q.area, test::cad_plate_area(), 5e-3 * test::cad_plate_area());
  // Singularities: interior ones farther than one quad edge from the boundary each give
  // an interior valence-5 vertex (index -1/4); one nearer may be rounded onto the
  // boundary's iso-line (in parametric units the map is stretched next to it) and become,
  // like a boundary singularity, a boundary vertex of valence 4 (3 quads: the boundary
  // term -1/4).
  int far = 0, near = 0;
  for (const auto& s : r.field.singularities) {
    EXPECT_EQ(s.index, -0.25);
    const double d = s.boundary ? 0.0 : boundary_distance(r.field, s.position);
    std::printf("singularity at %.3f %.3f, %.3f from the boundary\n", s.position.x(), s.position.y(), d);
    if (d > H) ++far;
    else ++near;
  }
  std::printf("singularities: %d farther than H from the boundary, %d nearer or on it; snapped %d\n", far, near,
              r.quad.extraction.snapped_to_boundary);
  EXPECT_GE(q.interior_irregular.count(5) ? q.interior_irregular.at(5) : 0, far);
  EXPECT_LE(q.irregular_boundary, near);
  EXPECT_LE(r.quad.extraction.snapped_to_boundary, near);
  // Singularities nearer the boundary than a quad edge are moved inward before rounding.
  int interior_singularities = 0;
  for (const auto& s : r.field.singularities) interior_singularities += !s.boundary;
  EXPECT_LE(r.quad.map.moved_singularities, near);
  EXPECT_EQ(static_cast<int>(r.quad.map.singular_vertices.size()), interior_singularities);
  // The mesh's irregular interior vertices are exactly the field's interior
  // singularities, each of its valence (5 for -1/4), and the boundary has none.
  EXPECT_EQ(q.irregular_interior, interior_singularities);
  EXPECT_EQ(q.interior_irregular.count(5) ? q.interior_irregular.at(5) : 0, interior_singularities);
  EXPECT_EQ(q.irregular_boundary, 0);
  EXPECT_LE(q.irregular_interior, 2 * static_cast<int>(r.field.singularities.size()));
  // ... and every irregular vertex, interior or boundary (other than a sharp corner), is
  // within 2.5 H of a singularity of the field or a sharp corner (rounding moves a
  // singularity to an integer point, a repair next to it adds one).
  const QuadMesh2D& M = r.quad.extraction.mesh;
  const auto val = quad_valences(M);
  const auto bnd = quad_boundary_vertices(M);
  for (int v = 0; v < M.num_vertices(); ++v) {
    if (val[v] == (bnd[v] ? 3 : 4)) continue;
    double d = 1e300, dc = 1e300;
    for (const auto& s : r.field.singularities) d = std::min(d, (s.position - M.vertices[v]).norm());
    for (int c : r.field.constraints.corner_vertices) dc = std::min(dc, (r.field.mesh.vertices[c] - M.vertices[v]).norm());
    if (bnd[v] && dc < 1e-9) continue;  // a sharp corner itself
    EXPECT_LT(std::min(d, dc), 2.5 * H) << (bnd[v] ? "boundary" : "interior") << " irregular vertex (valence " << val[v]
                                        << ") at " << M.vertices[v].transpose() << ", " << std::min(d, dc)
                                        << " from a singularity or corner";
  }
  // The requested edge length is respected on average.
  EXPECT_NEAR(r.quad.mean_edge_length, H, 0.1 * H);
}

// With each field the irregular vertices are the singularities, one each.
TEST(QuadMesh, PlateWithHoleAndChamferIsValidAndBoundaryConforming) { check_plate(MboSolver::GaussNewton); }

TEST(QuadMesh, PlateWithTheLbfgsFieldIsValidAndBoundaryConforming) { check_plate(MboSolver::Lbfgs); }
TEST(QuadMesh, PlateWithTheDefaultFieldIsValidAndBoundaryConforming) { check_plate(MboSolver::Manifold); }

// A +1/4 / -1/4 dipole much smaller than a quad: the field angle is
// (arg(x - c1) - arg(x - c2)) / 4 with |c1 - c2| = 0.4 H, faded out before the boundary. No quad mesh has a v3 and a v5
// that close: the map merges the pair (both vanish) and the mesh is a regular grid; with
// merging off, the pair stays and the mesh gets irregular vertices.
TEST(QuadMesh, DipoleSmallerThanAQuadIsMerged) {
  const TriMesh2D mesh = planar_tri_mesh(test::unit_square(0.025));
  const TriTopology topo = build_tri_topology(mesh);
  const double H = 0.1;
  const Vec2 c1(0.48, 0.51), c2(0.52, 0.51);
  FrameField2D field;
  field.resize(mesh.num_facets());
  for (int t = 0; t < mesh.num_facets(); ++t) {
    const Vec2 x = mesh.centroid(t), a = x - c1, b = x - c2;
    // Faded out to the constant field (aligned with the square) from 0.25 to 0.4 away,
    // where the dipole's angle is below 0.04 rad: no other singularity.
    const double r = (x - 0.5 * (c1 + c2)).norm(), w = std::clamp((0.4 - r) / 0.15, 0.0, 1.0);
    const double th = w * 0.25 * (std::atan2(a.y(), a.x()) - std::atan2(b.y(), b.x()));
    field.ub[t] = double_angle(Vec2(std::cos(th), std::sin(th)));
    field.vb[t] = double_angle(Vec2(-std::sin(th), std::cos(th)));
  }
  std::vector<int> corner_ids;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Vec2 p = mesh.vertices[v];
    if ((p.x() < 1e-12 || p.x() > 1 - 1e-12) && (p.y() < 1e-12 || p.y() > 1 - 1e-12)) corner_ids.push_back(v);
  }
  ASSERT_EQ(corner_ids.size(), 4u);
  GridMapOptions2D go;
  go.edge_length = H;
  go.corner_vertices = corner_ids;
  go.singularity_merge_distance = 0;
  const GridMap2D kept = integer_grid_map_2d(mesh, topo, field, go);
  EXPECT_EQ(kept.singular_vertices.size(), 2u);  // the field's pair, seen by the map
  EXPECT_EQ(kept.merged_singularity_pairs, 0);
  {
    const QuadExtraction2D ex = extract_quads_2d(mesh, topo, kept, H);
    const QuadQuality2D kq = measure_quads_2d(ex.mesh, mesh, topo, corner_ids, &field);
    std::printf("not merged: quads %d irregular %d sj min %.3f\n", kq.quads, kq.irregular_interior, kq.sj_min);
    EXPECT_GT(kq.irregular_interior, 0);  // the pair rounded apart: a v3 and a v5 at least
  }
  QuadOptions2D qo;
  qo.edge_length = H;
  const QuadResult2D r = quad_mesh_2d(mesh, topo, field, corner_ids, qo);
  std::printf("quads %d irregular %d/%d sj %.3f flipped %d attempts %d non-quad %d split %d parity %d H %.3f stiff %d\n", r.quality.quads,
              r.quality.irregular_interior, r.quality.irregular_boundary, r.quality.sj_min, r.map.flipped_triangles, r.attempts,
              r.extraction.non_quad_faces, r.extraction.split_faces, r.extraction.parity_fixes, r.edge_length, r.map.stiffened_folds);
  EXPECT_EQ(r.map.merged_singularity_pairs, 1);
  EXPECT_TRUE(r.map.singular_vertices.empty());
  EXPECT_TRUE(quad_mesh_is_valid(r, 0.05));
  EXPECT_EQ(r.quality.irregular_interior, 0);
  EXPECT_EQ(r.quality.irregular_boundary, 0);
  EXPECT_NEAR(r.quality.area, 1.0, 1e-9);
}

// The plate swept over mesh sizes and quad edge lengths, with the default field: the
// mesh's irregular interior vertices are exactly the field's interior singularities (all
// -1/4, valence 5) at every combination. Two faults showed only at some of them, each as
// spurious valence 3 / 5 pairs from the extraction's repairs of dangling iso-lines:
//  - a cut whose translation the rounding left at k + 1/2 (at 12.8k triangles, H 0.2: 14
//    such translations); such a map now counts as not clean (GridMap2D::
//    unrounded_variables) and the next size is tried;
//  - a mesh vertex left a few 1e-6 off an integer line (35.5k triangles, H 0.6), whose
//    iso-line's crossings were merged in part; vertex values are now snapped within 1e-4.
// And one without a fold or an unrounded translation: the demo plate (5.9k triangles)
// at H 0.7 had a valence-3 vertex and a seventh valence-5 one that are no cone; a map
// whose mesh has irregular vertices other than its cones now counts as not clean too
// (quad_map_is_clean) and H 0.63 is kept, with exactly the six.
TEST(QuadMesh, PlateIrregularVerticesAreTheSingularitiesAtEverySize) {
  struct Case { double h; std::vector<double> H; };
  for (const Case& c : {Case{0.2, {0.2, 0.3, 0.6}}, Case{0.15, {0.7}}, Case{0.1, {0.2, 0.6}}, Case{0.06, {0.6}}}) {
    FieldOptions2D fo;
    const FieldResult2D f = compute_field_2d(planar_tri_mesh(test::cad_plate(c.h)), fo);
    int interior = 0;
    for (const auto& s : f.singularities) interior += !s.boundary;
    ASSERT_GT(interior, 0);
    for (double H : c.H) {
      QuadOptions2D qo;
      qo.edge_length = H;
      const QuadResult2D q = quad_mesh_2d(f.mesh, f.topo, f.field, f.constraints.corner_vertices, qo);
      const std::string what = "triangles " + std::to_string(f.mesh.num_facets()) + ", H " + std::to_string(H);
      ASSERT_TRUE(quad_mesh_is_valid(q, qo.min_scaled_jacobian)) << what;
      EXPECT_EQ(q.map.unrounded_variables, 0) << what;
      EXPECT_EQ(q.extraction.dangling_ends, 0) << what;
      EXPECT_EQ(q.quality.irregular_interior, interior) << what;
      EXPECT_EQ(q.quality.interior_irregular.count(5) ? q.quality.interior_irregular.at(5) : 0, interior) << what;
      EXPECT_EQ(q.quality.irregular_boundary, 0) << what;
      EXPECT_TRUE(quad_map_is_clean(q)) << what;
      EXPECT_EQ(q.map.flattened_triangles, 0) << what;
    }
  }
}

// A cusp: the quarter circle from (1, 1) to (0, 0) meets the x axis there at angle 0.
// Both curves are iso-lines of the same coordinate through the cusp, so the constraints
// alone squash the sliver between them onto one iso-line: at H 0.1 every size fails, and
// the failure says where and why instead of only counting folds.
TEST(QuadMesh, CuspIsNamedAsFlattenedByTheConstraints) {
  const char* geo = R"(SetFactory("OpenCASCADE");
Point(1) = {0, 0, 0}; Point(2) = {1, 0, 0}; Point(3) = {1, 1, 0}; Point(4) = {0, 1, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Circle(3) = {3, 4, 1};
Curve Loop(1) = {1, 2, 3}; Plane Surface(1) = {1};
)";
  const FieldResult2D f = compute_field_2d(planar_tri_mesh(mesh_geo_source(geo, ReadOptions{0.03, 2, 0}, "cusp.geo")), {});
  QuadOptions2D qo;
  qo.edge_length = 0.1;
  const QuadResult2D q = quad_mesh_2d(f.mesh, f.topo, f.field, f.constraints.corner_vertices, qo);
  EXPECT_FALSE(quad_mesh_is_valid(q, qo.min_scaled_jacobian));
  ASSERT_GT(q.map.flattened_triangles, 0);
  EXPECT_LT(q.map.flattened_at.norm(), 0.1) << "the first flattened triangle is at the cusp";
  const std::string msg = quad_mesh_failure(q, f.topo);
  EXPECT_NE(msg.find("constraints alone flatten " + std::to_string(q.map.flattened_triangles) + " triangles"),
            std::string::npos) << msg;
  EXPECT_NE(msg.find("cusp"), std::string::npos) << msg;
}

// A quarter disk of radius R: three 90 deg corners, so its field has one +1/4 cone.
// Where the disk is under two quad edges across, no vertex is a whole edge length from
// its three sides (the incircle's radius is 0.41 R): the cone is moved to the vertex
// farthest from them instead of staying where the field put it, a third of an edge from
// the arc, where the rounding squashed the strip between them (every size from 0.5 R
// failed). Swept over sizes, and rotated and scaled.
TEST(QuadMesh, QuarterDiskKeepsItsConeClearOfTheSidesAtCoarseSizes) {
  for (const auto& [angle_deg, scale] : {std::pair{0.0, 1.0}, std::pair{37.0, 3.0}}) {
    char geo[400];
    std::snprintf(geo, sizeof geo, R"(SetFactory("OpenCASCADE");
Disk(1) = {0, 0, 0, %g, %g};
Rectangle(2) = {0, 0, 0, %g, %g};
BooleanIntersection{ Surface{1}; Delete; }{ Surface{2}; Delete; }
Rotate {{0, 0, 1}, {0, 0, 0}, %g} { Surface{1}; }
)", scale, scale, 2 * scale, 2 * scale, deg2rad(angle_deg));
    const FieldResult2D f =
        compute_field_2d(planar_tri_mesh(mesh_geo_source(geo, ReadOptions{0.05 * scale, 2, 0}, "quarter_disk.geo")), {});
    for (double h : {0.4, 0.5, 0.6, 0.7, 0.8}) {
      QuadOptions2D qo;
      qo.edge_length = h * scale;
      const QuadResult2D q = quad_mesh_2d(f.mesh, f.topo, f.field, f.constraints.corner_vertices, qo);
      const std::string where = "H " + std::to_string(h) + " R, rotated " + std::to_string(angle_deg);
      EXPECT_TRUE(quad_mesh_is_valid(q, qo.min_scaled_jacobian)) << where << ": " << quad_mesh_failure(q, f.topo);
      EXPECT_EQ(q.map.flattened_triangles, 0) << where;
      EXPECT_GE(q.map.moved_singularities, 1) << where;
      EXPECT_EQ(q.quality.irregular_boundary, 0) << where;
      EXPECT_EQ(q.quality.irregular_interior, 1) << where;
      ASSERT_EQ(q.quality.interior_irregular.count(3), 1u) << where;
      EXPECT_NEAR(q.quality.corners_kept, 3, 0) << where;
    }
  }
}
