// Sharp features from the CAD model (MATH.md sec. 5): model curves and points are the
// candidates, sharp where the actual dihedral / turning angle reaches the feature angle.
#include <gtest/gtest.h>

#include "skewframe/field/constraints_2d.h"
#include "skewframe/field/constraints_3d.h"
#include "skewframe/io/read_mesh.h"
#include "support/test_domains.h"

using namespace skewframe;

namespace {

const char* kFilletedBox = R"(SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Fillet{1}{7}{0.3}
)";

Constraints3D constraints_of(RawMesh raw) {
  const TetMesh m = build_tet_mesh(raw);
  return boundary_constraints_3d(m, build_tet_topology(m), {});
}

}  // namespace

TEST(CadFeatures, BoxWithOneFilletedEdgeHasExactlyThirteenSharpCurves) {
  // 12 box edges, one replaced by a fillet: 11 straight sharp curves plus the fillet's
  // two end arcs (90 deg); the fillet's two tangent lines are not sharp.
  for (double h : {0.25, 0.12}) {
    ReadOptions ro;
    ro.size = h;
    ro.dim = 3;
    const RawMesh raw = mesh_geo_source(kFilletedBox, ro, "filleted.geo");
    ASSERT_FALSE(raw.lines.empty());
    const Constraints3D C = constraints_of(raw);
    EXPECT_TRUE(C.from_cad);
    EXPECT_EQ(C.feature_curves, 13) << "h = " << h;
    // Without the model's curves, the angle rule alone also finds edges across the
    // fillet where its coarse facets turn by 30 deg or more.
    RawMesh bare = raw;
    bare.lines.clear();
    bare.line_tags.clear();
    bare.corners.clear();
    const Constraints3D A = constraints_of(bare);
    EXPECT_FALSE(A.from_cad);
    EXPECT_GE(A.feature_edges.size(), C.feature_edges.size());
  }
}

TEST(CadFeatures, TangentJunctionsIn2DAreNotCorners) {
  // A stadium: two straight sides and two half circles, tangent where they meet; the
  // model's points there turn by ~0 deg and are not corners, the circle's own
  // subdivision points are not either, whatever the mesh size.
  const char* stadium = R"(h = 0.1;
Point(1) = {0, 0, 0, h}; Point(2) = {2, 0, 0, h}; Point(3) = {2, 1, 0, h}; Point(4) = {0, 1, 0, h};
Point(5) = {2, 0.5, 0, h}; Point(6) = {0, 0.5, 0, h}; Point(7) = {2.5, 0.5, 0, h}; Point(8) = {-0.5, 0.5, 0, h};
Line(1) = {1, 2}; Circle(2) = {2, 5, 7}; Circle(3) = {7, 5, 3}; Line(4) = {3, 4};
Circle(5) = {4, 6, 8}; Circle(6) = {8, 6, 1};
Curve Loop(1) = {1, 2, 3, 4, 5, 6}; Plane Surface(1) = {1};
)";
  for (double h : {0.3, 0.08}) {
    ReadOptions ro;
    ro.size = h;
    const TriMesh2D m = planar_tri_mesh(mesh_geo_source(stadium, ro, "stadium.geo"));
    ASSERT_FALSE(m.corner_hints.empty());
    const Constraints2D C = boundary_constraints_2d(m, build_tri_topology(m), {});
    EXPECT_TRUE(C.from_cad);
    EXPECT_TRUE(C.corner_vertices.empty()) << "h = " << h;
  }
  // The CAD plate: its 8 outline corners, not the hole's arc points.
  const TriMesh2D plate = planar_tri_mesh(test::cad_plate(0.3));
  const Constraints2D P = boundary_constraints_2d(plate, build_tri_topology(plate), {});
  EXPECT_TRUE(P.from_cad);
  EXPECT_EQ(P.corner_vertices.size(), 8u);
}
