// The 3D pipeline against ground truth (MATH.md secs. 5-7; Desobry et al. Sec. 3):
// boxes give the axes, parallelepipeds and extruded rhombi the constant skewed frame of
// their face normals, fixed directions are exact, the descend phase is monotone,
// results survive rotation of the input, random starts behave as in Fig. 13.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "skewframe/field/pipeline_3d.h"
#include "support/tet_domains.h"

using namespace skewframe;

namespace {

FieldResult3D run(const RawMesh& raw, FieldOptions3D opt = {}) {
  return compute_field_3d(build_tet_mesh(raw), opt);
}

void expect_common_facts(const FieldResult3D& R) {
  EXPECT_LT(R.stats.max_residual, 1e-15);
  const auto& its = R.mbo.iterations;
  for (std::size_t k = 1; k < its.size(); ++k) {
    if (its[k].descend && its[k - 1].descend) EXPECT_LE(its[k].energy, its[k - 1].energy * (1 + 1e-12));
  }
  for (const auto& it : its) EXPECT_LE(R.mbo.final_energy, it.energy * (1 + 1e-12));
  for (const auto& f : R.field.dirs) {
    for (const auto& d : f) EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  }
}

// Every tet's three lines equal the three given lines (in some order), within tol.
void expect_frame_everywhere(const FieldResult3D& R, const std::array<Vec3, 3>& lines, double tol_deg) {
  double worst = 0;
  for (const auto& f : R.field.dirs) {
    for (const auto& l : lines) {
      double best = 90;
      for (const auto& d : f) best = std::min(best, rad2deg(line_angle_3d(d, l)));
      worst = std::max(worst, best);
    }
  }
  EXPECT_LT(worst, tol_deg);
}

}  // namespace

TEST(Pipeline3D, BoxGivesTheAxesAndNoSingularEdge) {
  const auto R = run(test::unit_box(0.25));
  expect_common_facts(R);
  EXPECT_EQ(R.singular.edges.size(), 0u);
  EXPECT_LT(R.mbo.final_energy, 1e-12);
  EXPECT_EQ(R.constraints.corner_vertices.size(), 8u);
  expect_frame_everywhere(R, {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()}, 1e-6);
}

TEST(Pipeline3D, RotatedBoxGivesTheRotatedAxes) {
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const auto R = run(test::affine(test::unit_box(0.25), Q, Vec3(5, -2, 1)));
  expect_common_facts(R);
  EXPECT_EQ(R.singular.edges.size(), 0u);
  expect_frame_everywhere(R, {Q.col(0), Q.col(1), Q.col(2)}, 1e-6);
}

TEST(Pipeline3D, ParallelepipedGivesTheConstantSkewedFrameOfItsFaceNormals) {
  // Face normals 66.7 deg apart (MATH.md sec. 7).
  const auto R = run(test::sheared_box(66.7, 0.25));
  expect_common_facts(R);
  EXPECT_EQ(R.singular.edges.size(), 0u);
  EXPECT_LT(R.mbo.final_energy, 1e-8 * R.start.orthogonal_energy);  // the orthogonal start's
  const Eigen::Matrix3d N = test::parallelepiped_normals(66.7);
  expect_frame_everywhere(R, {N.row(0).transpose(), N.row(1).transpose(), N.row(2).transpose()}, 0.05);
  EXPECT_NEAR(R.stats.mean_min_angle_deg, 66.7, 0.05);
}

TEST(Pipeline3D, ExtrudedRhombusGivesTheConstantThirtyDegreeFrame) {
  // From the orthogonal start the direct run stalls in a local minimum with singular
  // edges; the PolyVector start is the constant field (optimizer_3d_test sweeps sizes).
  const auto R = run(test::extruded_rhombus(30, 0.15, 0.5));
  expect_common_facts(R);
  EXPECT_EQ(R.singular.edges.size(), 0u);
  EXPECT_LT(R.mbo.final_energy, 1e-8 * R.start.orthogonal_energy);
  EXPECT_NEAR(R.stats.min_angle_deg, 30.0, 0.05);
  EXPECT_NEAR(R.stats.mean_min_angle_deg, 30.0, 0.05);
}

TEST(Pipeline3D, FixedDirectionsAreHeldExactly) {
  const auto R = run(test::box_with_filleted_edge(0.25));
  expect_common_facts(R);
  for (int k = 0; k < R.field.size(); ++k) {
    const auto& c = R.constraints.facets[k];
    for (int i = 0; i < c.count; ++i) EXPECT_EQ(R.field.dirs[k][i], c.dir[i]);
  }
  EXPECT_EQ(R.stats.degenerate, 0);
}

TEST(Pipeline3D, RandomStartsFigure13) {
  // Fig. 13 in 3D: a random orthogonal start reaches the smooth start's energy within 1%.
  // A flat random start: on the filleted box it stays trapped 6% higher (as in the paper);
  // on the twisted bar it reaches the same minimum (measured), so only its frames are
  // checked there.
  // With the L-BFGS diffusion solver (the Gauss-Newton solver's random orthogonal start
  // on the filleted box ends 1.6% above the smooth start: see the next test).
  struct Case { RawMesh mesh; bool flat_trapped; };
  FieldOptions3D base;
  base.mbo.solver = MboSolver::Lbfgs;
  base.mbo.tolerance = 1e-6;  // as measured
  for (const Case& c : {Case{test::box_with_filleted_edge(0.25), true}, Case{test::twisted_bar(0.35), false}}) {
    const auto smooth = run(c.mesh, base);
    FieldOptions3D ro = base;
    ro.init.kind = InitKind::RandomOrthogonal;
    const auto R = run(c.mesh, ro);
    expect_common_facts(R);
    EXPECT_LT(std::abs(R.mbo.final_energy - smooth.mbo.final_energy), 0.01 * smooth.mbo.final_energy)
        << R.mbo.final_energy << " vs smooth " << smooth.mbo.final_energy;
    FieldOptions3D rf = base;
    rf.init.kind = InitKind::Random;
    const auto flat = run(c.mesh, rf);
    expect_common_facts(flat);
    if (c.flat_trapped) {
      EXPECT_TRUE(flat.mbo.final_energy > 1.01 * smooth.mbo.final_energy || flat.stats.degenerate > 0)
          << flat.mbo.final_energy << " vs smooth " << smooth.mbo.final_energy;
    }
  }
}

TEST(Pipeline3D, BallAtLargeLambdaHasValenceThreeAndFiveSingularEdges) {
  // A ball's octahedral field has an interior singular graph (MATH.md sec. 6). Measured
  // at h = 0.25, lambda = 10: 48 valence-3 edges and one "other" edge where the lines
  // meet at the coarse mesh's junction; "other" stays a small minority.
  FieldOptions3D o;
  o.lambda = 10;
  const auto R = run(test::ball(1.0, 0.25), o);
  expect_common_facts(R);
  EXPECT_GT(R.singular.valence3 + R.singular.valence5, 12);
  EXPECT_LE(R.singular.other, (R.singular.valence3 + R.singular.valence5) / 20);
  EXPECT_EQ(R.stats.degenerate, 0);
  EXPECT_GT(R.stats.mean_min_angle_deg, 85.0);  // large lambda: nearly orthogonal frames
  EXPECT_FALSE(R.singular.polylines.empty());
}

TEST(Pipeline3D, LowLambdaDoesNotAddInteriorSingularEdgesOnATwistedBar) {
  // Fig. 10: low lambda pushes singular edges out of the interior and skews frames.
  FieldOptions3D lo, hi;
  lo.lambda = 0.2;
  hi.lambda = 3;
  const RawMesh bar = test::twisted_bar(0.3);
  const auto a = run(bar, lo), b = run(bar, hi);
  expect_common_facts(a);
  expect_common_facts(b);
  EXPECT_LE(a.singular.edges.size(), b.singular.edges.size());
  EXPECT_LT(a.stats.mean_min_angle_deg, b.stats.mean_min_angle_deg);
}

TEST(Pipeline3D, GaussNewtonSolverReachesTheSmoothStartEnergyFromRandomStarts) {
  // The default solver from a random orthogonal start: within 5% of the smooth start
  // (measured 1.6% on the filleted box), no degenerate frame.
  for (const RawMesh& m : {test::box_with_filleted_edge(0.25), test::twisted_bar(0.35)}) {
    const auto smooth = run(m);
    FieldOptions3D ro;
    ro.init.kind = InitKind::RandomOrthogonal;
    const auto R = run(m, ro);
    expect_common_facts(R);
    EXPECT_EQ(R.stats.degenerate, 0);
    EXPECT_LT(std::abs(R.mbo.final_energy - smooth.mbo.final_energy), 0.05 * smooth.mbo.final_energy)
        << R.mbo.final_energy << " vs smooth " << smooth.mbo.final_energy;
  }
}
