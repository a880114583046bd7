// The 3D PolyVector start (field/polyvector_init_3d.h):
//  - on a parallelepiped and on prisms over a rhombus, where the constant skewed frame
//    meets every fixed direction, the start IS that frame in every tet (no fallback),
//    at two mesh sizes and under a rotation and a scaling of the input (the Bombieri
//    norm is rotation-invariant), and its energy is ~0 where the orthogonal start's is not;
//  - on a round part the fixed directions are held exactly and no frame is degenerate
//    except where the orthogonal start's frame was kept (counted);
//  - the pipeline computes it only where fixed directions are skewed, keeps it only
//    where its energy is clearly below the orthogonal start's, and says which ran.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "skewframe/core/threads.h"
#include "skewframe/field/energy_3d.h"
#include "skewframe/field/pipeline_3d.h"
#include "skewframe/field/polyvector_init_3d.h"
#include "skewframe/io/read_mesh.h"
#include "support/tet_domains.h"

using namespace skewframe;

namespace {

struct Problem {
  TetMesh mesh;
  TetTopology topo;
  Constraints3D C;
  std::vector<TetPair> pairs;
  FrameField3D orthogonal;
};

Problem setup(const RawMesh& raw) {
  Problem S;
  S.mesh = build_tet_mesh(raw);
  S.topo = build_tet_topology(S.mesh);
  S.C = boundary_constraints_3d(S.mesh, S.topo, ConstraintOptions3D{});
  S.pairs = facet_pairs_3d(S.mesh, S.topo, PairWeighting::Uniform);
  S.orthogonal = init_field_3d(S.mesh, S.topo, S.pairs, S.C, InitOptions2D{InitKind::Smooth, 1});
  return S;
}

double energy_of(const Problem& S, const FrameField3D& F) {
  SmoothnessEnergy3D E(S.pairs, S.mesh.num_facets(), 1.0);
  return E.evaluate(pack_field_3d(F), nullptr);
}

// Largest angle (rad) between a frame line and the nearest of the expected lines, over
// every tet.
double worst_line_deviation(const FrameField3D& F, const std::array<Vec3, 3>& expected) {
  double worst = 0;
  for (const auto& f : F.dirs)
    for (const Vec3& d : f) {
      double best = kPi;
      for (const Vec3& e : expected) best = std::min(best, line_angle_3d(d, e));
      worst = std::max(worst, best);
    }
  return worst;
}

void expect_constant_start(const RawMesh& raw, const std::array<Vec3, 3>& lines, const std::string& what) {
  const Problem S = setup(raw);
  const PolyVectorStart3D P = polyvector_start_3d(S.mesh.num_facets(), S.pairs, S.C, S.orthogonal);
  EXPECT_EQ(P.fallback_facets, 0) << what;
  EXPECT_LT(worst_line_deviation(P.field, lines), 1e-5) << what;
  const double e_orth = energy_of(S, S.orthogonal), e_pv = energy_of(S, P.field);
  EXPECT_GT(e_orth, 1.0) << what;
  EXPECT_LT(e_pv, 1e-9 * e_orth) << what << ": E " << e_pv << " against the orthogonal start's " << e_orth;
}

std::array<Vec3, 3> rhombus_prism_lines(double angle_deg) {
  // Sides along x and along (cos a, sin a): their normals, and the axis.
  const double a = deg2rad(angle_deg);
  return {Vec3(0, 1, 0), Vec3(std::sin(a), -std::cos(a), 0), Vec3(0, 0, 1)};
}

}  // namespace

TEST(PolyVectorStart3D, IsTheConstantFrameOnRhombusPrisms) {
  for (double angle : {30.0, 60.0})
    for (double h : {0.12, 0.09}) {
      const std::string what = "rhombus prism " + std::to_string(angle) + " deg, h " + std::to_string(h);
      expect_constant_start(test::extruded_rhombus(angle, h, 0.5), rhombus_prism_lines(angle), what);
    }
}

TEST(PolyVectorStart3D, IsTheConstantFrameOnAParallelepipedRotatedAndScaled) {
  // sheared_box: face normals pairwise 60 deg apart (test::parallelepiped_normals).
  const Eigen::Matrix3d N = test::parallelepiped_normals(60);
  const std::array<Vec3, 3> lines = {Vec3(N.row(0)), Vec3(N.row(1)), Vec3(N.row(2))};
  expect_constant_start(test::sheared_box(60, 0.2), lines, "sheared box");
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const double scale = 7.5;
  const std::array<Vec3, 3> turned = {Vec3(R * lines[0]), Vec3(R * lines[1]), Vec3(R * lines[2])};
  expect_constant_start(test::affine(test::sheared_box(60, 0.2), scale * R), turned, "sheared box, rotated and scaled");
}

TEST(PolyVectorStart3D, HoldsEveryFixedDirectionOnARoundPart) {
  const Problem S = setup(test::cylinder(0.5, 1.0, 0.15));
  const PolyVectorStart3D P = polyvector_start_3d(S.mesh.num_facets(), S.pairs, S.C, S.orthogonal);
  ASSERT_EQ(P.field.size(), S.mesh.num_facets());
  EXPECT_GE(P.fallback_facets, 0);
  EXPECT_LE(P.fallback_facets, S.mesh.num_facets());
  int checked = 0;
  for (int k = 0; k < S.mesh.num_facets(); ++k) {
    const FacetConstraint3D& c = S.C.facets[k];
    for (int i = 0; i < c.count; ++i) {
      double best = kPi;
      for (const Vec3& d : P.field.dirs[k]) best = std::min(best, line_angle_3d(d, c.dir[i]));
      EXPECT_LT(best, 1e-9) << "tet " << k;
      ++checked;
    }
    for (const Vec3& d : P.field.dirs[k]) EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  }
  EXPECT_GT(checked, 0);
}

TEST(PolyVectorStart3D, DoesNotDependOnTheThreadCount) {
  // 3,975 tets: above the size from which its loops run on the OpenMP team; the
  // cylinder's fits fail on part of the tets, so the neighbour-started passes run too.
  const Problem S = setup(test::cylinder(0.5, 1.0, 0.1));
  ASSERT_GE(S.mesh.num_facets(), 2000);
  PolyVectorStart3D one, two;
  {
    const ScopedThreads t(1);
    one = polyvector_start_3d(S.mesh.num_facets(), S.pairs, S.C, S.orthogonal);
  }
  {
    const ScopedThreads t(2);
    two = polyvector_start_3d(S.mesh.num_facets(), S.pairs, S.C, S.orthogonal);
  }
  EXPECT_EQ(one.cg_iterations, two.cg_iterations);
  EXPECT_EQ(one.cg_relative_residual, two.cg_relative_residual);
  EXPECT_EQ(one.fallback_facets, two.fallback_facets);
  for (int k = 0; k < S.mesh.num_facets(); ++k)
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(one.field.dirs[k][i] == two.field.dirs[k][i]) << "tet " << k;
}

TEST(PolyVectorStart3D, PipelineKeepsTheLowerStartAndSaysWhich) {
  FieldOptions3D o;
  o.mbo.threads = 1;
  o.mbo.max_iterations = 2;  // only the start is under test
  o.continuation = 0;
  // A rhombus prism (skewed sharp edges: computed, and kept), a 10 deg cylinder sector
  // (skewed: computed, kept or not by the rule) and a cylinder (every sharp edge at
  // 90 deg: not computed).
  const RawMesh sector = mesh_geo_source("SetFactory(\"OpenCASCADE\");\nCylinder(1) = {0, 0, 0, 1, 0, 0, 1, 10 * Pi / 180};\n",
                                        ReadOptions{0.15, 3}, "sector");
  for (const auto& [raw, what] : {std::pair{test::extruded_rhombus(30, 0.12, 0.5), "rhombus prism"},
                                  std::pair{sector, "sector"}, std::pair{test::cylinder(0.5, 1.0, 0.15), "cylinder"}}) {
    const FieldResult3D R = compute_field_3d(build_tet_mesh(raw), o);
    EXPECT_EQ(R.start.requested, InitKind::PolyVector) << what;
    ASSERT_TRUE(std::isfinite(R.start.orthogonal_energy)) << what;
    EXPECT_NEAR(R.mbo.initial_energy, R.start.energy, 1e-9 * (1 + R.start.energy)) << what;
    if (std::string(what) == "cylinder") {
      EXPECT_TRUE(R.start.polyvector_skipped);
      EXPECT_EQ(R.start.cg_iterations, 0);
      EXPECT_TRUE(std::isnan(R.start.polyvector_energy));
      EXPECT_EQ(R.start.used, InitKind::Smooth);
      EXPECT_DOUBLE_EQ(R.start.energy, R.start.orthogonal_energy);
      continue;
    }
    EXPECT_FALSE(R.start.polyvector_skipped) << what;
    EXPECT_GT(R.start.cg_iterations, 0) << what;
    ASSERT_TRUE(std::isfinite(R.start.polyvector_energy)) << what;
    const bool pv = R.start.polyvector_energy < (1 - 1e-3) * R.start.orthogonal_energy;
    EXPECT_EQ(R.start.used, pv ? InitKind::PolyVector : InitKind::Smooth) << what;
    EXPECT_DOUBLE_EQ(R.start.energy, pv ? R.start.polyvector_energy : R.start.orthogonal_energy) << what;
    if (std::string(what) == "rhombus prism") EXPECT_EQ(R.start.used, InitKind::PolyVector);
  }
}
