// Boundary, sharp-feature and user constraints of 3D fields (MATH.md sec. 5): feature
// edges and corners of boxes (orthogonal and sheared), a filleted edge that is not
// sharp, smooth surfaces without features, the constraints file and its errors.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>

#include "skewframe/core/errors.h"
#include "skewframe/field/constraints_3d.h"
#include "skewframe/field/frame_field_3d.h"
#include "skewframe/io/read_mesh.h"
#include "support/test_domains.h"
#include "support/tet_domains.h"

using namespace skewframe;

namespace {

double gap_deg(const Vec3& a, const Vec3& b) { return rad2deg(line_angle_3d(a, b)); }

struct Solid {
  TetMesh mesh;
  TetTopology topo;
  Constraints3D C;
};

Solid make(const RawMesh& raw, double feature_angle = 30) {
  Solid s{build_tet_mesh(raw), {}, {}};
  s.topo = build_tet_topology(s.mesh);
  s.C = boundary_constraints_3d(s.mesh, s.topo, ConstraintOptions3D{feature_angle});
  return s;
}

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

// Number of coordinates of p equal to 0 or 1 (within tol).
int on_unit_faces(const Vec3& p, double tol = 1e-9) {
  int n = 0;
  for (int i = 0; i < 3; ++i) n += std::abs(p[i]) < tol || std::abs(p[i] - 1) < tol;
  return n;
}

// Edge e lies on an edge of the unit cube: both ends share two extreme coordinates.
bool on_cube_edge(const Solid& s, int e) {
  const Vec3 a = s.mesh.vertices[s.topo.edges[e][0]], b = s.mesh.vertices[s.topo.edges[e][1]];
  int shared = 0;
  for (int i = 0; i < 3; ++i) {
    for (double c : {0.0, 1.0}) shared += std::abs(a[i] - c) < 1e-9 && std::abs(b[i] - c) < 1e-9;
  }
  return shared >= 2;
}

// Facts of a cube-like mesh of [0,1]^3 (structured or gmsh).
void check_unit_cube(const Solid& s) {
  // Feature edges: exactly the boundary edges on the cube's 12 edges.
  std::set<int> expected;
  for (std::size_t e = 0; e < s.topo.edges.size(); ++e)
    if (s.topo.edge_boundary[e] && on_cube_edge(s, static_cast<int>(e))) expected.insert(static_cast<int>(e));
  EXPECT_EQ(std::set<int>(s.C.feature_edges.begin(), s.C.feature_edges.end()), expected);
  // Corners: the 8 cube corners.
  ASSERT_EQ(s.C.corner_vertices.size(), 8u);
  for (int v : s.C.corner_vertices) EXPECT_EQ(on_unit_faces(s.mesh.vertices[v]), 3);
  std::vector<std::vector<int>> bfaces(s.mesh.num_facets());
  for (std::size_t j = 0; j < s.topo.boundary_faces.size(); ++j)
    bfaces[s.topo.face_tets[s.topo.boundary_faces[j]][0]].push_back(static_cast<int>(j));
  std::vector<char> at_feature(s.mesh.num_facets(), 0);
  for (int e : s.C.feature_edges)
    for (int k : s.topo.edge_tets[e]) at_feature[k] = 1;
  for (int k = 0; k < s.mesh.num_facets(); ++k) {
    const auto& c = s.C.facets[k];
    const Tet& t = s.mesh.tets[k];
    bool at_corner = false, touches = false;
    for (int v : t) {
      at_corner = at_corner || contains(s.C.corner_vertices, v);
      touches = touches || s.topo.boundary_vertex[v];
    }
    // Every fixed direction is a unit axis direction.
    for (int i = 0; i < c.count; ++i) {
      EXPECT_NEAR(c.dir[i].norm(), 1.0, 1e-12);
      EXPECT_NEAR(c.dir[i].cwiseAbs().maxCoeff(), 1.0, 1e-9);
    }
    if (at_corner) {
      ASSERT_EQ(c.count, 3) << "corner tet " << k;
      EXPECT_EQ(c.source, ConstraintSource::Corner);
      EXPECT_NEAR(std::abs(c.dir[0].dot(c.dir[1].cross(c.dir[2]))), 1.0, 1e-9);
    } else if (at_feature[k]) {
      EXPECT_GE(c.count, 2) << "sharp-edge tet " << k;
      EXPECT_EQ(c.source, ConstraintSource::Corner);
      EXPECT_NEAR(gap_deg(c.dir[0], c.dir[1]), 90, 1e-9);
    } else if (bfaces[k].size() == 1) {
      ASSERT_EQ(c.count, 1) << "flat-face tet " << k;
      EXPECT_EQ(c.source, ConstraintSource::Boundary);
      EXPECT_LT(gap_deg(c.dir[0], s.topo.boundary_normal[bfaces[k][0]]), 1e-9);
    } else if (!touches) {
      EXPECT_EQ(c.count, 0);
      EXPECT_EQ(c.source, ConstraintSource::None);
    }
    // Each own boundary normal is one of the tet's fixed directions.
    for (int j : bfaces[k]) {
      double best = 90;
      for (int i = 0; i < c.count; ++i) best = std::min(best, gap_deg(c.dir[i], s.topo.boundary_normal[j]));
      EXPECT_LT(best, 1e-9) << "tet " << k;
    }
  }
}

}  // namespace

TEST(Constraints3D, StructuredCubeFeaturesAndCorners) {
  const Solid s = make(test::grid_box(3, 3, 3));
  EXPECT_EQ(s.C.feature_edges.size(), 36u);  // 12 cube edges x 3 segments
  check_unit_cube(s);
}

TEST(Constraints3D, GmshCubeFeaturesAndCorners) {
  const Solid s = make(test::unit_box(0.25));
  check_unit_cube(s);
  EXPECT_GE(s.C.feature_edges.size(), 48u);  // at least 4 segments on each cube edge
  int constrained = 0, fixed = 0;
  for (const auto& f : s.C.facets) { constrained += f.count > 0; fixed += f.count; }
  EXPECT_EQ(s.C.constrained_facets(), constrained);
  EXPECT_EQ(s.C.fixed_directions(), fixed);
}

TEST(Constraints3D, InvariantUnderRotationAndScale) {
  const RawMesh raw = test::grid_box(3, 2, 2);
  const Solid ref = make(raw);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Vec3(-1, 2, 0.5).normalized()).toRotationMatrix();
  for (double scale : {1e-6, 1e6}) {
    const Solid s = make(test::affine(raw, scale * R, Vec3(1, 2, 3)));
    EXPECT_EQ(s.C.feature_edges, ref.C.feature_edges);
    EXPECT_EQ(s.C.corner_vertices, ref.C.corner_vertices);
    for (int k = 0; k < s.mesh.num_facets(); ++k) {
      ASSERT_EQ(s.C.facets[k].count, ref.C.facets[k].count);
      for (int i = 0; i < s.C.facets[k].count; ++i)
        EXPECT_LT(gap_deg(s.C.facets[k].dir[i], R * ref.C.facets[k].dir[i]), 1e-6);
    }
  }
}

TEST(Constraints3D, ShearedBoxTakesItsSkewedFaceNormals) {
  // Face normals pairwise 66.7 deg apart: every box edge is sharp (66.7 or 113.3 deg
  // between the outward normals), corner tets take the three face normals.
  const Eigen::Matrix3d N = test::parallelepiped_normals(66.7);
  const Solid s = make(test::sheared_box(66.7, 0.3));
  EXPECT_EQ(s.C.corner_vertices.size(), 8u);
  int corner_tets = 0;
  for (int k = 0; k < s.mesh.num_facets(); ++k) {
    const auto& c = s.C.facets[k];
    for (int i = 0; i < c.count; ++i) {
      double best = 90;
      for (int r = 0; r < 3; ++r) best = std::min(best, gap_deg(c.dir[i], N.row(r).transpose()));
      EXPECT_LT(best, 1e-5);  // gmsh's extruded coordinates carry ~1e-8 relative error
    }
    if (c.count == 3) {
      ++corner_tets;
      EXPECT_NEAR(std::abs(c.dir[0].dot(c.dir[1].cross(c.dir[2]))), std::abs(N.determinant()), 1e-7);
    }
  }
  EXPECT_GE(corner_tets, 8);
  // Feature edges run along the 12 box edges: their boundary normals differ.
  ASSERT_FALSE(s.C.feature_edges.empty());
  for (int e : s.C.feature_edges) {
    const Vec3 d = (s.mesh.vertices[s.topo.edges[e][1]] - s.mesh.vertices[s.topo.edges[e][0]]).normalized();
    // Box edge directions are the columns of N^-1.
    const Eigen::Matrix3d E = N.inverse();
    double best = 90;
    for (int c = 0; c < 3; ++c) best = std::min(best, gap_deg(d, E.col(c)));
    EXPECT_LT(best, 1e-6);
  }
}

TEST(Constraints3D, RhombusCornersTurningExactlyTheFeatureAngleAreSharp) {
  // 30 deg rhombus extruded: the vertical edges at the 150 deg corners have normals
  // exactly 30 deg apart, which counts as sharp.
  const Solid s = make(test::extruded_rhombus(30, 0.25, 0.5));
  EXPECT_EQ(s.C.corner_vertices.size(), 8u);
  int vertical = 0;
  for (int e : s.C.feature_edges) {
    const Vec3 d = s.mesh.vertices[s.topo.edges[e][1]] - s.mesh.vertices[s.topo.edges[e][0]];
    vertical += std::abs(d.normalized().z()) > 1 - 1e-9;
  }
  EXPECT_GE(vertical, 4 * 2);  // four vertical edges, 0.5 long, at least 2 segments each
  for (int k = 0; k < s.mesh.num_facets(); ++k) {
    const auto& c = s.C.facets[k];
    if (c.count == 3) EXPECT_GT(std::abs(c.dir[0].dot(c.dir[1].cross(c.dir[2]))), std::sin(deg2rad(30)) - 1e-9);
  }
}

TEST(Constraints3D, FilletedEdgeIsNotSharp) {
  const double r = 0.3;
  const Solid s = make(test::box_with_filleted_edge(0.1, r));
  // Mesh edges on the rounded surface (away from the end faces z = 0, 1) are not sharp.
  int fillet_edges = 0;
  for (std::size_t e = 0; e < s.topo.edges.size(); ++e) {
    if (!s.topo.edge_boundary[e]) continue;
    const Vec3 a = s.mesh.vertices[s.topo.edges[e][0]], b = s.mesh.vertices[s.topo.edges[e][1]];
    const Vec3 mid = (a + b) / 2;
    const bool on_fillet = mid.x() > 1 - r + 1e-6 && mid.y() > 1 - r + 1e-6 && mid.z() > 1e-6 && mid.z() < 1 - 1e-6;
    if (!on_fillet) continue;
    ++fillet_edges;
    EXPECT_FALSE(contains(s.C.feature_edges, static_cast<int>(e))) << "edge at " << mid.transpose();
  }
  EXPECT_GT(fillet_edges, 20);
  // The other cube edges stay sharp; the two corners at the ends of the rounded edge
  // are gone: 6 corners.
  for (int e : s.C.feature_edges) {
    const Vec3 mid = (s.mesh.vertices[s.topo.edges[e][0]] + s.mesh.vertices[s.topo.edges[e][1]]) / 2;
    EXPECT_TRUE(on_unit_faces(mid, 1e-6) >= 2 || std::abs(mid.z()) < 1e-6 || std::abs(mid.z() - 1) < 1e-6)
        << mid.transpose();
  }
  EXPECT_EQ(s.C.corner_vertices.size(), 6u);
  for (int v : s.C.corner_vertices) EXPECT_EQ(on_unit_faces(s.mesh.vertices[v], 1e-6), 3);
}

TEST(Constraints3D, SmoothBallHasNoFeatures) {
  const Solid s = make(test::ball(1.0, 0.25));
  EXPECT_TRUE(s.C.feature_edges.empty());
  EXPECT_TRUE(s.C.corner_vertices.empty());
  for (int f : s.topo.boundary_faces) EXPECT_GE(s.C.facets[s.topo.face_tets[f][0]].count, 1);
  for (const auto& c : s.C.facets) EXPECT_NE(c.source, ConstraintSource::Corner);
}

TEST(Constraints3D, LargeFeatureAngleMergesPerpendicularFaces) {
  const Solid s = make(test::grid_box(2, 2, 2), 95);
  EXPECT_TRUE(s.C.feature_edges.empty());
  EXPECT_TRUE(s.C.corner_vertices.empty());
  for (const auto& c : s.C.facets) EXPECT_LE(c.count, 1);
}

TEST(Constraints3D, UserConstraintsWinAndAreNormalized) {
  const Solid s0 = make(test::grid_box(2, 2, 2));
  test::TempDir dir;
  const std::string path = test::write_temp_file(dir, "user.txt",
                                                 "# tet directions\n"
                                                 "\n"
                                                 "0 2 0 0   # one direction\n"
                                                 "5 1 1 0  0 0 3\n"
                                                 "7 1 0 0  1 1 0  0 0.5 1\n");
  Constraints3D C = s0.C;
  apply_user_constraints_3d(path, s0.mesh, C);
  EXPECT_EQ(C.facets[0].count, 1);
  EXPECT_EQ(C.facets[0].source, ConstraintSource::User);
  EXPECT_LT((C.facets[0].dir[0] - Vec3(1, 0, 0)).norm(), 1e-15);
  EXPECT_EQ(C.facets[5].count, 2);
  EXPECT_LT((C.facets[5].dir[0] - Vec3(1, 1, 0).normalized()).norm(), 1e-15);
  EXPECT_LT((C.facets[5].dir[1] - Vec3(0, 0, 1)).norm(), 1e-15);
  EXPECT_EQ(C.facets[7].count, 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(C.facets[7].dir[i].norm(), 1.0, 1e-15);
  for (int k : {1, 2, 3}) EXPECT_EQ(C.facets[k].count, s0.C.facets[k].count);
}

TEST(Constraints3D, UserConstraintErrorsNameFileAndLine) {
  const Solid s = make(test::grid_box(3, 3, 3));  // 162 tets
  test::TempDir dir;
  struct Case {
    const char* name;
    std::string text;
    std::vector<std::string> expect;  // substrings of the message
  };
  const std::vector<Case> cases = {
      {"malformed", "0 1 0 0\n1 1 0\n", {"line 2", "3, 6 or 9 numbers", "got 2"}},
      {"wrong_count", "# c\n4 1 0 0 1\n", {"line 2", "3, 6 or 9 numbers", "got 4"}},
      {"not_int", "1.5 1 0 0\n", {"line 1", "facet id '1.5' is not an integer"}},
      {"out_of_range", "\n\n162 1 0 0\n", {"line 3", "out of range", "162 tets"}},
      {"negative_id", "-1 1 0 0\n", {"line 1", "out of range"}},
      {"repeated", "3 1 0 0\n3 0 1 0\n", {"line 2", "tet 3 is constrained twice"}},
      {"not_a_number", "2 1 x 0\n", {"line 1", "'x' is not a number"}},
      {"non_finite", "2 1 0 inf\n", {"line 1", "not finite"}},
      {"nan", "2 nan 0 1\n", {"line 1", "not finite"}},
      {"zero", "12 1 0 0  0 0 0\n", {"line 1", "direction 2 of tet 12 is the zero vector"}},
      {"parallel", "12 1 0 0  -1 0.01 0\n", {"line 1", "tet 12", "linearly dependent", "parallel"}},
      {"coplanar", "12 1 0 0  0 1 0  1 1 0.0005\n", {"line 1", "tet 12", "linearly dependent"}},
  };
  for (const auto& c : cases) {
    const std::string path = test::write_temp_file(dir, std::string(c.name) + ".txt", c.text);
    Constraints3D C = s.C;
    try {
      apply_user_constraints_3d(path, s.mesh, C);
      ADD_FAILURE() << c.name << ": no error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << c.name << ": " << msg;
      for (const auto& sub : c.expect) EXPECT_NE(msg.find(sub), std::string::npos) << c.name << ": " << msg;
    }
  }
  Constraints3D C = s.C;
  const std::string missing = dir.file("missing.txt");
  try {
    apply_user_constraints_3d(missing, s.mesh, C);
    ADD_FAILURE() << "missing file: no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing + ": cannot open"), std::string::npos) << e.what();
  }
}

// Each boundary face of tet k has a fixed direction of k on its normal's line within
// tol_deg (the constraints measured against the faces themselves).
int faces_off_their_tet(const Solid& s, double tol_deg) {
  int off = 0;
  for (std::size_t j = 0; j < s.topo.boundary_faces.size(); ++j) {
    const int k = s.topo.face_tets[s.topo.boundary_faces[j]][0];
    const auto& c = s.C.facets[k];
    double best = 90;
    for (int i = 0; i < c.count; ++i) best = std::min(best, gap_deg(c.dir[i], s.topo.boundary_normal[j]));
    off += best > tol_deg;
  }
  return off;
}

// A wedge narrower than the feature angle: its two side faces turn by 180 deg minus the
// wedge angle as vectors (a sharp edge), while as lines they are only the wedge angle
// apart. Both normals must be kept, on every tet at the edge, down to 10 deg.
TEST(Constraints3D, AcuteWedgesKeepBothFaceNormals) {
  for (double wedge : {10.0, 20.0, 29.0}) {
    for (double h : {0.2, 0.12}) {
      const Solid s = make(test::extruded_rhombus(wedge, h, 0.5));
      const std::string what = "wedge " + std::to_string(wedge) + " h " + std::to_string(h);
      EXPECT_EQ(faces_off_their_tet(s, 1e-6), 0) << what;
      EXPECT_EQ(s.C.dropped.count(), 0) << what;
      // The tets on the acute edges hold two directions the wedge angle apart.
      int acute = 0;
      for (int e : s.C.feature_edges) {
        const Vec3 d = s.mesh.vertices[s.topo.edges[e][1]] - s.mesh.vertices[s.topo.edges[e][0]];
        if (std::abs(d.normalized().z()) < 0.99) continue;  // only the vertical edges
        for (int k : s.topo.edge_tets[e]) {
          const auto& c = s.C.facets[k];
          ASSERT_GE(c.count, 2) << what;
          double smallest = 90;
          for (int a = 0; a < c.count; ++a)
            for (int b = a + 1; b < c.count; ++b) smallest = std::min(smallest, gap_deg(c.dir[a], c.dir[b]));
          if (std::abs(smallest - wedge) < 1e-6) ++acute;
        }
      }
      EXPECT_GT(acute, 0) << what;
      // The same after a rotation and a scaling of the input.
      const Eigen::Matrix3d M = 3.5 * Eigen::AngleAxisd(0.9, Vec3(1, 2, -0.7).normalized()).toRotationMatrix();
      const Solid moved = make(test::affine(test::extruded_rhombus(wedge, h, 0.5), M, Vec3(2, -1, 5)));
      EXPECT_EQ(faces_off_their_tet(moved, 1e-6), 0) << what << " moved";
      EXPECT_EQ(moved.C.dropped.count(), 0) << what << " moved";
      EXPECT_EQ(moved.C.fixed_directions(), s.C.fixed_directions()) << what << " moved";
    }
  }
}

// Corner tets on twisted (ruled) faces: a corner's cluster normal is the mean of all
// the faces of that cluster around the vertex, up to 6 deg off a given tet's own face on
// the transition prism (apex angle 80 to 150 deg along its length). Such a tet holds its
// own face's normal instead, so every boundary face is a frame direction of its tet
// within 1 deg (within 0.5 deg the shared mean is kept), at the file's own size and
// finer, and after a rotation and scaling. Without the substitution 12 of the coarse
// prism's faces were 1.7 to 6.1 deg off.
TEST(Constraints3D, CornerTetsHoldTheirOwnFaceNormals) {
  const std::string geo = test::transition_prism_geo();
  for (double h : {0.0, 0.5, 0.3}) {  // 0: the .geo file's own sizes (139 tets)
    const RawMesh raw = mesh_geo_source(geo, ReadOptions{h, 3, 0}, "transition_prism.geo");
    const std::string what = "h " + std::to_string(h);
    const Solid s = make(raw);
    ASSERT_FALSE(s.C.corner_vertices.empty()) << what;
    EXPECT_EQ(s.C.dropped.count(), 0) << what;
    EXPECT_EQ(faces_off_their_tet(s, 1.0), 0) << what;
    const Eigen::Matrix3d M = 0.3 * Eigen::AngleAxisd(-1.1, Vec3(0.4, 1, 2).normalized()).toRotationMatrix();
    const Solid moved = make(test::affine(raw, M, Vec3(-4, 1, 0.5)));
    EXPECT_EQ(faces_off_their_tet(moved, 1.0), 0) << what << " moved";
    EXPECT_EQ(moved.C.fixed_directions(), s.C.fixed_directions()) << what << " moved";
  }
}

// Below 10 deg the wedge's two normals would make a degenerate frame (a pair under
// 10 deg): the tets at the acute edge hold one of them and count the other as dropped,
// with its reason, and no tet holds two lines closer than 9.5 deg.
TEST(Constraints3D, WedgesThinnerThanAFrameHoldOneNormalAndCountTheOther) {
  for (double wedge : {5.0, 8.0}) {
    const Solid s = make(test::extruded_rhombus(wedge, 0.12, 0.5));
    const std::string what = "wedge " + std::to_string(wedge);
    EXPECT_GT(s.C.dropped.count(), 0) << what;
    EXPECT_EQ(s.C.dropped.by_reason.count("within 9.5 deg of a fixed line (a wedge or slab thinner than that)"), 1u)
        << what;
    for (std::size_t k = 0; k < s.C.facets.size(); ++k) {
      const auto& c = s.C.facets[k];
      for (int a = 0; a < c.count; ++a)
        for (int b = a + 1; b < c.count; ++b) EXPECT_GE(gap_deg(c.dir[a], c.dir[b]), 9.5) << what << " tet " << k;
    }
  }
}

// A tet touching two sharp corners takes the normals of both when they fit, and counts
// the ones that do not (a frame has three directions) instead of dropping them.
TEST(Constraints3D, TetsAtTwoCornersKeepBothOrCountTheDropped) {
  // One unit cube in 6 tets: every tet touches several corners, all with the normals
  // x, y, z; nothing is lost and every face is held.
  const Solid cube = make(test::grid_box(1, 1, 1));
  EXPECT_EQ(cube.C.dropped.count(), 0);
  EXPECT_EQ(faces_off_their_tet(cube, 1e-9), 0);
  // One triangular prism in 3 tets: its corners carry the normals {n1, n2, z} and
  // {n2, n3, z}, four lines in all, so some tet cannot hold a corner's normal.
  RawMesh prism;
  const double r3 = std::sqrt(3.0) / 2;
  prism.points = {{0, 0, 0}, {1, 0, 0}, {0.5, r3, 0}, {0, 0, 1}, {1, 0, 1}, {0.5, r3, 1}};
  prism.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}, {2, 3, 4, 5}};
  const Solid s = make(prism);
  EXPECT_GT(s.C.dropped.count(), 0);
  EXPECT_GE(s.C.dropped.first_facet, 0);
  EXPECT_EQ(s.C.dropped.by_reason.count("more than three distinct normals"), 1u);
  for (const auto& f : s.C.facets) EXPECT_EQ(f.count, 3);
}
