// The 2D pipeline against ground truth: Poincare-Hopf on domains of known topology,
// constant skewed optima, exact constraints, monotone MBO, the lambda effect (Fig. 3),
// random starts (Fig. 13) and invariance under rotation, translation and scaling.
#include <algorithm>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "skewframe/field/pipeline_2d.h"
#include "support/test_domains.h"

using namespace skewframe;

namespace {

FieldResult2D run(const RawMesh& raw, FieldOptions2D opt = {}) {
  return compute_field_2d(planar_tri_mesh(raw), opt);
}

FieldOptions2D with_lambda(double lambda) {
  FieldOptions2D o;
  o.lambda = lambda;
  return o;
}

int index_sum_quarters(const FieldResult2D& R) {
  int q = 0;
  for (const auto& s : R.singularities) q += static_cast<int>(std::lround(4 * s.index));
  return q;
}

// Poincare-Hopf for boundary-aligned frames: sum of the indices = chi - sum of the
// corner terms (2 - n) / 4, where a sharp corner is filled by n = 1 quad when convex and
// n = 3 when reflex (its two fixed lines split a reflex wedge in three sectors).
int expected_index_sum_quarters(const FieldResult2D& R) {
  int corners = 0;
  for (int c : R.constraints.corner_vertices) {
    for (const auto& loop : R.topo.boundary_loops) {
      const int n = static_cast<int>(loop.size());
      for (int i = 0; i < n; ++i) {
        if (loop[i] != c) continue;
        const Vec2 a = R.mesh.vertices[loop[(i + n - 1) % n]], b = R.mesh.vertices[c],
                   d = R.mesh.vertices[loop[(i + 1) % n]];
        const Vec2 t1 = b - a, t2 = d - b;
        corners += (t1.x() * t2.y() - t1.y() * t2.x()) > 0 ? 1 : -1;
      }
    }
  }
  return 4 * R.topo.euler_characteristic() - corners;
}

void expect_common_facts(const FieldResult2D& R) {
  EXPECT_EQ(R.stats.max_residual, 0.0);  // fixed directions are held exactly
  // The descend phase never raises the energy; it starts from the best explored field,
  // so the result is at most every energy seen.
  const auto& its = R.mbo.iterations;
  for (std::size_t k = 1; k < its.size(); ++k) {
    if (its[k].descend && its[k - 1].descend) EXPECT_LE(its[k].energy, its[k - 1].energy * (1 + 1e-12));
  }
  EXPECT_LE(R.mbo.final_energy, R.mbo.initial_energy * (1 + 1e-12));
  for (const auto& it : its) EXPECT_LE(R.mbo.final_energy, it.energy * (1 + 1e-12));
  for (int t = 0; t < R.field.size(); ++t) {
    EXPECT_NEAR(R.field.ub[t].norm(), 1.0, 1e-12);
    EXPECT_NEAR(R.field.vb[t].norm(), 1.0, 1e-12);
  }
  EXPECT_EQ(index_sum_quarters(R), expected_index_sum_quarters(R));
  // Poincare-Hopf over every vertex: interior and boundary singularities plus the terms
  // the field gives the sharp corners sum to 4 chi (in quarters).
  int corner_terms = 0;
  for (int c : R.constraints.corner_vertices) corner_terms += boundary_vertex_index_quarters_2d(R.mesh, R.topo, R.field, c);
  EXPECT_EQ(index_sum_quarters(R) + corner_terms, 4 * R.topo.euler_characteristic());
  EXPECT_DOUBLE_EQ(R.corner_terms, corner_terms / 4.0);
}

RawMesh transformed(RawMesh m, double angle, double scale, Vec3 shift, bool tilt = false) {
  Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
  if (tilt) R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 0.5).normalized()).toRotationMatrix() * R;
  for (auto& p : m.points) p = scale * (R * p) + shift;
  return m;
}

}  // namespace

TEST(Pipeline2D, SquareHasNoSingularityAndZeroEnergy) {
  const auto R = run(test::unit_square(0.08));
  expect_common_facts(R);
  EXPECT_TRUE(R.singularities.empty());
  EXPECT_LT(R.mbo.final_energy, 1e-20);
  EXPECT_EQ(R.constraints.corner_vertices.size(), 4u);
  EXPECT_NEAR(R.stats.mean_angle_deg, 90.0, 1e-9);
}

TEST(Pipeline2D, LShapeHasNoInteriorSingularity) {
  const auto R = run(test::l_shape(0.06));
  expect_common_facts(R);
  EXPECT_TRUE(R.singularities.empty());
  EXPECT_EQ(R.constraints.corner_vertices.size(), 6u);
}

TEST(Pipeline2D, DiskAtLargeLambdaHasFourQuarterSingularities) {
  const auto R = run(test::disk(1.0, 0.1), with_lambda(10));
  expect_common_facts(R);
  ASSERT_EQ(R.singularities.size(), 4u);
  for (const auto& s : R.singularities) EXPECT_DOUBLE_EQ(s.index, 0.25);
  EXPECT_TRUE(R.constraints.corner_vertices.empty());
}

TEST(Pipeline2D, AnnulusIndicesSumToZero) {
  const auto R = run(test::annulus(0.5, 1.0, 0.08));
  expect_common_facts(R);
  EXPECT_EQ(R.topo.euler_characteristic(), 0);
  EXPECT_EQ(index_sum_quarters(R), 0);
}

TEST(Pipeline2D, EquilateralTriangleHasOneQuarterSingularity) {
  const auto R = run(test::equilateral_triangle(0.05));
  expect_common_facts(R);
  ASSERT_EQ(R.singularities.size(), 1u);
  EXPECT_DOUBLE_EQ(R.singularities[0].index, 0.25);
}

// E_s of the orthogonal cross-field start (the scale "reaches the constant field" is
// judged against: the default PolyVector start may be exact already).
double cross_start_energy(const FieldResult2D& R, double lambda = 1.5) {
  const auto pairs = facet_pairs_2d(R.mesh, R.topo, PairWeighting::Uniform);
  const SmoothnessEnergy2D energy(pairs, R.mesh.num_facets(), lambda, FourierOptions{});
  InitOptions2D o;
  o.kind = InitKind::Smooth;
  return energy.evaluate(pack_field_2d(init_field_2d(R.mesh.num_facets(), pairs, R.constraints, o)), nullptr);
}

TEST(Pipeline2D, SixtyDegreeParallelogramReachesTheConstantSkewedField) {
  const auto R = run(test::parallelogram(60, 0.07));
  expect_common_facts(R);
  EXPECT_TRUE(R.singularities.empty());
  EXPECT_LT(R.mbo.final_energy, 1e-8 * cross_start_energy(R));
  EXPECT_NEAR(R.stats.min_angle_deg, 60.0, 0.5);
  EXPECT_NEAR(R.stats.mean_angle_deg, 60.0, 0.1);
  EXPECT_NEAR(R.stats.max_angle_deg, 60.0, 0.5);
}

TEST(Pipeline2D, ThirtyDegreeRhombusLeavesThePlateauForTheConstantField) {
  // MATH.md sec. 7: from the cross-field start the field sits on a plateau with two
  // singularity pairs before they annihilate; the stop rule must not mistake the
  // plateau for convergence. (At finer sizes the cross start stays trapped: the default
  // PolyVector start, tested across sizes in optimizer_skewed_2d_test, avoids it.)
  FieldOptions2D o;
  o.init.kind = InitKind::Smooth;
  const auto R = run(test::rhombus(30, 0.07), o);
  expect_common_facts(R);
  EXPECT_TRUE(R.singularities.empty());
  EXPECT_LT(R.mbo.final_energy, 1e-6 * R.mbo.initial_energy);
  EXPECT_NEAR(R.stats.mean_angle_deg, 30.0, 0.1);
}

TEST(Pipeline2D, CadPlateSatisfiesPoincareHopfAndHasNoDegenerateFrame) {
  const auto R = run(test::cad_plate(0.3));
  expect_common_facts(R);
  EXPECT_EQ(R.stats.degenerate, 0);
  EXPECT_EQ(R.topo.euler_characteristic(), 0);
  EXPECT_EQ(R.constraints.corner_vertices.size(), 8u);
  EXPECT_LT(R.mbo.final_energy, R.mbo.initial_energy);
}

TEST(Pipeline2D, DescendOnlyMboNeverRaisesTheEnergy) {
  FieldOptions2D o;
  o.mbo.explore_iterations = 0;
  const auto R = run(test::cad_plate(0.3), o);
  ASSERT_GT(R.mbo.iterations.size(), 5u);
  double prev = R.mbo.initial_energy;
  for (const auto& it : R.mbo.iterations) {
    EXPECT_TRUE(it.descend);
    EXPECT_LE(it.energy, prev * (1 + 1e-12));
    prev = it.energy;
  }
  EXPECT_LT(R.mbo.final_energy, 0.9 * R.mbo.initial_energy);
}

TEST(Pipeline2D, LambdaMovesTheMeanAngleTowardNinetyDegrees) {
  // Fig. 3: low lambda lets frames skew; the mean acute angle grows with lambda.
  const RawMesh plate = test::cad_plate(0.3);
  const double a01 = run(plate, with_lambda(0.1)).stats.mean_angle_deg;
  const double a05 = run(plate, with_lambda(0.5)).stats.mean_angle_deg;
  const double a15 = run(plate, with_lambda(1.5)).stats.mean_angle_deg;
  EXPECT_LT(a01, a05);
  EXPECT_LT(a05, a15);
  EXPECT_LT(a15, 90.0);
}

TEST(Pipeline2D, RandomStartsFigure13) {
  // Fig. 13, with the L-BFGS diffusion solver: an orthogonal start, smooth or random,
  // reaches a minimum as good as the smooth start's. Which local minimum of the
  // singularity placement a random start falls into changes with the last bits of the
  // run (the facet order, say), so the claim is checked over eight seeds: their median
  // within 3% of the smooth start's energy and none more than 10% above it (measured:
  // 472.9 to 548.4 against 509.9, median 512.4). The paper's other claim, that a random
  // start with nearly flat frames gets trapped in a degenerate minimum, does not hold
  // for this solver on this plate: the flat starts of seeds 1 and 2 ended higher than
  // the smooth start, those of seeds 3 to 8 lower (478.7 to 481.9), none with a
  // degenerate frame; only their validity is asserted.
  const RawMesh plate = test::cad_plate(0.3);
  FieldOptions2D base;
  base.init.kind = InitKind::Smooth;  // Fig. 13 compares orthogonal starts
  base.mbo.solver = MboSolver::Lbfgs;
  base.mbo.tolerance = 1e-6;  // as measured
  const auto smooth = run(plate, base);
  std::vector<double> energies;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    FieldOptions2D ro = base;
    ro.init.kind = InitKind::RandomOrthogonal;
    ro.init.seed = seed;
    const auto random_orthogonal = run(plate, ro);
    expect_common_facts(random_orthogonal);
    EXPECT_LE(random_orthogonal.mbo.final_energy, 1.1 * smooth.mbo.final_energy) << "seed " << seed;
    energies.push_back(random_orthogonal.mbo.final_energy);
    FieldOptions2D rf = base;
    rf.init.kind = InitKind::Random;
    rf.init.seed = seed;
    expect_common_facts(run(plate, rf));
  }
  std::sort(energies.begin(), energies.end());
  EXPECT_LE(0.5 * (energies[3] + energies[4]), 1.03 * smooth.mbo.final_energy);
}

TEST(Pipeline2D, GaussNewtonSolverIsNotTrappedByRandomStarts) {
  // The default solver does not share the trap of Fig. 13: from random orthogonal and
  // nearly flat random starts it ends near the smooth start's energy, with no
  // degenerate frame (measured: within 4.3%, the flat start of seed 1 even 4% lower),
  // and below the L-BFGS solver's flat-start minima.
  const RawMesh plate = test::cad_plate(0.3);
  const auto smooth = run(plate);
  for (InitKind kind : {InitKind::RandomOrthogonal, InitKind::Random}) {
    for (std::uint64_t seed : {1, 2}) {
      FieldOptions2D o;
      o.init.kind = kind;
      o.init.seed = seed;
      const auto R = run(plate, o);
      expect_common_facts(R);
      EXPECT_EQ(R.stats.degenerate, 0);
      EXPECT_LT(std::abs(R.mbo.final_energy - smooth.mbo.final_energy), 0.06 * smooth.mbo.final_energy)
          << "seed " << seed << ": E = " << R.mbo.final_energy << ", smooth start E = " << smooth.mbo.final_energy;
    }
  }
}

TEST(Pipeline2D, InvariantUnderRotationTranslationAndScaling) {
  const RawMesh plate = test::cad_plate(0.3);
  const auto ref = run(plate);
  for (const RawMesh& m : {transformed(plate, 0.65, 1000.0, Vec3(-3e3, 7e2, 0)),
                           transformed(plate, -2.1, 1e-3, Vec3(1e-3, 0, 5)),
                           transformed(plate, 0.3, 2.0, Vec3(1, 2, 3), /*tilt=*/true)}) {
    const auto R = run(m);
    EXPECT_NEAR(R.mbo.initial_energy, ref.mbo.initial_energy, 1e-8 * ref.mbo.initial_energy);
    EXPECT_NEAR(R.mbo.final_energy, ref.mbo.final_energy, 1e-4 * ref.mbo.final_energy);
    EXPECT_EQ(R.singularities.size(), ref.singularities.size());
    // The optimizer's path is sensitive to round-off (its CG preconditioner is stored
    // in float): a transformed input can end in a neighbouring minimum, measured 5e-5
    // lower in E and 1.2e-3 deg off in the mean angle, with the same singularities.
    EXPECT_NEAR(R.stats.mean_angle_deg, ref.stats.mean_angle_deg, 2e-3);
  }
}

TEST(Pipeline2D, PaperC4FormIsNotRotationInvariant) {
  // The paper's Eq. 5 c4 depends on the x axis once the diffusion step relaxes |ub|:
  // the same domain rotated ends at another energy.
  const RawMesh plate = test::cad_plate(0.3);
  FieldOptions2D o;
  o.fourier.c4 = C4Form::Paper;
  const auto a = run(plate, o);
  const auto b = run(transformed(plate, 0.65, 1.0, Vec3::Zero()), o);
  EXPECT_NEAR(a.mbo.initial_energy, b.mbo.initial_energy, 1e-8 * a.mbo.initial_energy);  // unit vectors
  EXPECT_GT(std::abs(a.mbo.final_energy - b.mbo.final_energy), 1e-3 * a.mbo.final_energy);
}

TEST(Pipeline2D, SeveralComponentsAreEachSolved) {
  // A square and, beside it, a 60 deg parallelogram: two components, each reaching its
  // own optimum (the square's cross, the parallelogram's constant skewed frame).
  RawMesh a = test::unit_square(0.1);
  const RawMesh b = transformed(test::parallelogram(60, 0.1), 0.0, 1.0, Vec3(3, 0, 0));
  const int offset = static_cast<int>(a.points.size());
  const int square_facets = static_cast<int>(a.triangles.size());
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (auto f : b.triangles) a.triangles.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  for (int v : b.corners) a.corners.push_back(v + offset);  // both components' model points
  const auto R = run(a);
  expect_common_facts(R);
  EXPECT_EQ(R.topo.num_components, 2);
  EXPECT_TRUE(R.singularities.empty());
  EXPECT_LT(R.mbo.final_energy, 1e-8 * cross_start_energy(R));
  for (int t = 0; t < R.field.size(); ++t) {
    const double angle = rad2deg(frame_acute_angle(R.field.ub[t], R.field.vb[t]));
    EXPECT_NEAR(angle, t < square_facets ? 90.0 : 60.0, 0.5) << "facet " << t;
  }
}

TEST(Pipeline2D, DeterministicForTheSameInputAndOptions) {
  const RawMesh plate = test::cad_plate(0.4);
  const auto a = run(plate), b = run(plate);
  ASSERT_EQ(a.field.size(), b.field.size());
  for (int t = 0; t < a.field.size(); ++t) {
    EXPECT_EQ(a.field.ub[t], b.field.ub[t]);
    EXPECT_EQ(a.field.vb[t], b.field.vb[t]);
  }
  EXPECT_EQ(a.mbo.final_energy, b.mbo.final_energy);
  EXPECT_EQ(a.mbo.iterations.size(), b.mbo.iterations.size());
}

TEST(Pipeline2D, SettleMomentumEndsAtOrBelowThePlainSettleSteps) {
  // MboOptions::momentum (the 2D default, 0.5): each settle step starts from the last
  // one extrapolated. It moves the slow modes (a singularity drifting) faster, so the
  // settle phase reaches the same or a lower basin; a momentum step that raises E is
  // retried from X. Swept over three mesh sizes of the plate.
  for (double h : {0.3, 0.15, 0.08}) {
    FieldOptions2D plain;
    plain.mbo.momentum = 0;
    const auto R0 = run(test::cad_plate(h), plain);
    const auto R1 = run(test::cad_plate(h));
    expect_common_facts(R1);
    EXPECT_EQ(R1.stats.degenerate, 0) << "h " << h;
    EXPECT_LE(R1.mbo.final_energy, R0.mbo.final_energy * (1 + 1e-6)) << "h " << h;
  }
}

TEST(Pipeline2D, SettleTauIsNotHalvedAgainOnceAHalvingIsUndone) {
  // The settle phase halves tau after 5 accepted steps; where its steps need the larger
  // tau, the step at the halved tau is rejected and tau doubled straight back. Once that
  // happened, tau stays (mbo.cpp). Without the rule every 5 accepted steps cost 2
  // rejected ones (the momentum step and the plain one at the halved tau): on these
  // plates 43-50% of the settle steps were rejected ones (36 of 72, 19 of 44, 17 of 34);
  // with it 11 of 70, 8 of 59 and 9 of 35, the momentum steps that raised E and the
  // doublings the phase needs. Swept over three mesh sizes of the plate.
  for (double h : {0.3, 0.15, 0.08}) {
    const auto R = run(test::cad_plate(h));
    int settle = 0;
    for (const auto& it : R.mbo.iterations) settle += it.descend && it.tau > 0;
    ASSERT_GE(settle, 20) << "h " << h << ": the settle phase is long enough to tell";
    EXPECT_LT(3 * R.mbo.rejected_steps, settle) << "h " << h;
  }
}
