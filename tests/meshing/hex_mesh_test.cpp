// Hex meshes from 3D frame fields without singular edges (3D integer-grid map + lattice
// extraction), on fields given exactly: the chiral octahedral group, combing of frames
// listed in any order and sign, the integer lattice of a box and of a parallelepiped
// (every vertex on the lattice of the face normals), invariance under a rotation, the
// hex corner measures, and the singular edges of a field turning by a quarter about an
// axis (reported, no map).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <set>

#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"
#include "skewframe/meshing/hex_pipeline_3d.h"
#include "support/tet_domains.h"

using namespace skewframe;

namespace {

// The frame `rows` (unit rows) in every tet, each listed in a random order with random signs.
FrameField3D scrambled_constant_field(int tets, const Eigen::Matrix3d& rows, unsigned seed) {
  std::mt19937 rng(seed);
  FrameField3D f;
  f.dirs.resize(tets);
  for (int t = 0; t < tets; ++t) {
    std::array<int, 3> p = {0, 1, 2};
    std::shuffle(p.begin(), p.end(), rng);
    for (int i = 0; i < 3; ++i) {
      const double s = (rng() & 1) ? -1.0 : 1.0;
      f.dirs[t][i] = s * Vec3(rows.row(p[i]).transpose());
    }
  }
  return f;
}

struct HexRun {
  TetMesh mesh;
  TetTopology topo;
  HexResult3D hex;
};

HexRun run(const RawMesh& raw, const Eigen::Matrix3d& rows, double H, unsigned seed = 1) {
  HexRun r{build_tet_mesh(raw), {}, {}};
  r.topo = build_tet_topology(r.mesh);
  HexOptions3D o;
  o.edge_length = H;
  r.hex = hex_mesh_3d(r.mesh, r.topo, scrambled_constant_field(r.mesh.num_facets(), rows, seed), o);
  return r;
}

}  // namespace

TEST(HexMesh, ChiralOctahedralGroupIsTheCubeRotations) {
  const auto& G = chiral_octahedral_group();
  ASSERT_EQ(G.size(), 24u);
  EXPECT_TRUE(G[0].isIdentity());
  for (const auto& P : G) {
    EXPECT_NEAR(P.determinant(), 1.0, 1e-12);
    EXPECT_TRUE((P * P.transpose()).isIdentity(1e-12));
    for (const auto& Q : G) {
      int found = 0;
      for (const auto& S : G) found += (P * Q - S).norm() < 1e-12;
      EXPECT_EQ(found, 1);  // closed under products
    }
  }
  // The matching recovers a permuted, signed copy of a skewed frame.
  const Eigen::Matrix3d A = test::parallelepiped_normals(60).transpose();  // columns: the frame
  for (std::size_t i = 0; i < G.size(); ++i) {
    const Eigen::Matrix3d B = A * G[i].transpose();  // B G[i] = A
    EXPECT_EQ(best_matching_3d(A, B), static_cast<int>(i));
  }
}

TEST(HexMesh, GridBoxGivesTheUnitLattice) {
  // 3 x 3 x 3 cubes of side 1/3, frames the axes in any order and sign; H = 0.25: 4^3 hexes.
  const HexRun r = run(test::grid_box(3, 3, 3), Eigen::Matrix3d::Identity(), 0.25);
  ASSERT_TRUE(r.hex.valid) << r.hex.failure;
  EXPECT_EQ(r.hex.map.unmatched_faces, 0);
  EXPECT_EQ(r.hex.map.patches, 6);
  const auto& q = r.hex.quality;
  EXPECT_EQ(q.hexes, 64);
  EXPECT_EQ(q.vertices, 125);
  EXPECT_EQ(q.boundary_vertices, 125 - 27);
  EXPECT_EQ(q.irregular_interior_edges(), 0);
  EXPECT_NEAR(q.sj_min, 1.0, 1e-9);
  EXPECT_LT(q.volume_error, 1e-12);
  EXPECT_LT(q.boundary_distance, 1e-12);
  EXPECT_EQ(q.non_manifold_faces, 0);
  // Every vertex on the lattice (multiples of 0.25 up to the box's translation).
  const Vec3 o = r.hex.extraction.mesh.vertices[0];
  for (const Vec3& p : r.hex.extraction.mesh.vertices)
    for (int c = 0; c < 3; ++c) {
      const double k = (p[c] - o[c]) / 0.25;
      EXPECT_NEAR(k, std::round(k), 1e-9);
    }
}

TEST(HexMesh, ShearedBoxVerticesLieOnTheNormalLattice) {
  // Face normals 70 deg apart, opposite faces 1 apart; H = 0.25 puts 4 layers between them.
  const Eigen::Matrix3d N = test::parallelepiped_normals(70);
  const HexRun r = run(test::sheared_box(70, 0.25), N, 0.25, 7);
  ASSERT_TRUE(r.hex.valid) << r.hex.failure;
  const auto& q = r.hex.quality;
  EXPECT_EQ(q.hexes, 64);
  EXPECT_EQ(q.irregular_interior_edges(), 0);
  EXPECT_GT(q.sj_min, 0.0);
  EXPECT_LT(q.volume_error, 1e-9);
  EXPECT_LT(q.boundary_distance, 1e-9);
  // n_i . x / H is an integer at every vertex, and all hexes are the same parallelepiped.
  for (const Vec3& p : r.hex.extraction.mesh.vertices) {
    const Vec3 k = N * p / 0.25;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(k[c], std::round(k[c]), 1e-7);
  }
  EXPECT_NEAR(q.sj_min, q.sj_mean, 1e-9);
}

TEST(HexMesh, RotatedInputGivesTheSameMesh) {
  const Eigen::Matrix3d N = test::parallelepiped_normals(75);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const HexRun a = run(test::sheared_box(75, 0.3), N, 0.2, 3);
  const HexRun b = run(test::affine(test::sheared_box(75, 0.3), R, Vec3(0.3, -2, 5)), N * R.transpose(), 0.2, 11);
  ASSERT_TRUE(a.hex.valid) << a.hex.failure;
  ASSERT_TRUE(b.hex.valid) << b.hex.failure;
  EXPECT_EQ(a.hex.quality.hexes, b.hex.quality.hexes);
  EXPECT_EQ(a.hex.quality.vertices, b.hex.quality.vertices);
  EXPECT_NEAR(a.hex.quality.sj_min, b.hex.quality.sj_min, 1e-6);
  EXPECT_NEAR(a.hex.quality.volume, b.hex.quality.volume, 1e-9);
}

TEST(HexMesh, QuarterTurnAboutAnAxisIsSingularAndNotMapped) {
  // Frames turning by 90 deg about the z axis over one turn around it: the axis edges
  // (interior edges of the fan) have the quarter-turn holonomy, no other edge has.
  const RawMesh raw = test::prism_fan(12, 2);
  const TetMesh mesh = build_tet_mesh(raw);
  const TetTopology topo = build_tet_topology(mesh);
  FrameField3D f;
  f.dirs.resize(mesh.num_facets());
  for (int t = 0; t < mesh.num_facets(); ++t) {
    const Vec3 c = mesh.centroid(t);
    double phi = std::atan2(c.y(), c.x());
    if (phi < 0) phi += 2 * kPi;
    const double a = phi / 4;
    f.dirs[t] = {Vec3(std::cos(a), std::sin(a), 0), Vec3(-std::sin(a), std::cos(a), 0), Vec3(0, 0, 1)};
  }
  GridMapOptions3D o;
  o.edge_length = 0.25;
  o.allow_cuts = false;  // the report only
  const GridMap3D m = integer_grid_map_3d(mesh, topo, f, o);
  EXPECT_FALSE(m.ok);
  EXPECT_GT(m.unmatched_faces, 0);
  std::set<int> expected;
  for (std::size_t e = 0; e < topo.edges.size(); ++e) {
    const auto& ed = topo.edges[e];
    const bool axis = mesh.vertices[ed[0]].head<2>().norm() < 1e-12 && mesh.vertices[ed[1]].head<2>().norm() < 1e-12;
    if (axis) expected.insert(static_cast<int>(e));
  }
  EXPECT_EQ(expected.size(), 2u);
  EXPECT_EQ(std::set<int>(m.singular_edges.begin(), m.singular_edges.end()), expected);
  EXPECT_NE(m.failure.find("2 singular edges"), std::string::npos) << m.failure;
}

TEST(HexMesh, CoarseEdgeLengthKeepsOneLayerInsteadOfCollapsing) {
  // H = 3 on the unit box: the far faces round to 0 (a collapse, every tet flipped),
  // so the rounding takes the other neighbouring integer: one hex, the box itself.
  const HexRun r = run(test::grid_box(2, 2, 2), Eigen::Matrix3d::Identity(), 3.0);
  ASSERT_TRUE(r.hex.valid) << r.hex.failure;
  EXPECT_EQ(r.hex.quality.hexes, 1);
  EXPECT_EQ(r.hex.quality.vertices, 8);
  EXPECT_NEAR(r.hex.quality.sj_min, 1.0, 1e-9);
}
